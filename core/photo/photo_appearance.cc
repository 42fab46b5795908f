#include "core/photo/photo_appearance.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gaia {
namespace {

// The pixels of `photo` within `radius` of each centre, per channel; `inside` false where a disk
// leaves the photo.
struct DiskPixels {
  std::vector<double> channel[3];
  bool inside = true;
};

DiskPixels PixelsInDisks(const Rgb8Image& photo, std::initializer_list<Vec2d> centres, double radius) {
  DiskPixels out;
  for (const Vec2d& c : centres) {
    if (c.x() - radius < 0 || c.y() - radius < 0 || c.x() + radius > photo.width - 1 ||
        c.y() + radius > photo.height - 1) {
      out.inside = false;
    }
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - radius)));
    const int x1 = std::min(photo.width - 1, static_cast<int>(std::ceil(c.x() + radius)));
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - radius)));
    const int y1 = std::min(photo.height - 1, static_cast<int>(std::ceil(c.y() + radius)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if ((Vec2d(x, y) - c).squaredNorm() > radius * radius) continue;
        const uint8_t* p = photo.Pixel(x, y);
        for (int k = 0; k < 3; ++k) out.channel[k].push_back(p[k] / 255.0);
      }
    }
  }
  return out;
}

std::array<float, 3> Median(DiskPixels& pixels) {
  std::array<float, 3> m{};
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& v = pixels.channel[k];
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    m[k] = static_cast<float>(v[v.size() / 2]);
  }
  return m;
}

double Distance(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

IdentitySpec::PhotoAppearance MeasurePhotoAppearance(const Rgb8Image& photo, const Landmarks68& l) {
  IdentitySpec::PhotoAppearance out;
  const double eyes = (l[45] - l[36]).norm();
  DiskPixels skin = PixelsInDisks(photo, {0.5 * (l[30] + l[2]), 0.5 * (l[30] + l[14])}, 0.12 * eyes);
  out.skin = Median(skin);
  const Vec2d brows = 0.5 * (l[19] + l[24]);
  const Vec2d up = brows - l[8];
  DiskPixels hair = PixelsInDisks(photo, {brows + 0.75 * up}, 0.15 * up.norm());
  out.hair = Median(hair);
  out.hair_seen = hair.inside && !hair.channel[0].empty() && Distance(out.hair, out.skin) > kHairSkinContrast;
  return out;
}

}  // namespace gaia
