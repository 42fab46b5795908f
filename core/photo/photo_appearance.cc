#include "core/photo/photo_appearance.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gaia {
namespace {

using Rgb = std::array<float, 3>;

// Pixel colours, one vector per channel.
struct ColourSamples {
  std::vector<double> channel[3];

  void Add(const Rgb& c) {
    for (int k = 0; k < 3; ++k) channel[k].push_back(c[k]);
  }
};

bool InsidePhoto(const Rgb8Image& photo, const Vec2d& p) {
  return p.x() >= 0 && p.y() >= 0 && p.x() <= photo.width - 1 && p.y() <= photo.height - 1;
}

Rgb ColourAt(const Rgb8Image& photo, const Vec2d& p) {
  const uint8_t* c = photo.Pixel(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
}

// The pixels of `photo` within `radius` of each centre.
ColourSamples PixelsInDisks(const Rgb8Image& photo, std::initializer_list<Vec2d> centres, double radius) {
  ColourSamples out;
  for (const Vec2d& c : centres) {
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - radius)));
    const int x1 = std::min(photo.width - 1, static_cast<int>(std::ceil(c.x() + radius)));
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - radius)));
    const int y1 = std::min(photo.height - 1, static_cast<int>(std::ceil(c.y() + radius)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if ((Vec2d(x, y) - c).squaredNorm() <= radius * radius) out.Add(ColourAt(photo, Vec2d(x, y)));
      }
    }
  }
  return out;
}

Rgb Median(ColourSamples& samples) {
  Rgb m{};
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& v = samples.channel[k];
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    m[k] = static_cast<float>(v[v.size() / 2]);
  }
  return m;
}

double Distance(const Rgb& a, const Rgb& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// The hairline search, in lengths of chin → brows above the brows: it starts clear of the brows,
// gives up at a forehead this high (a bald head), and samples a band this tall above the hairline.
constexpr double kHairSearchStart = 0.1, kHairlineReach = 0.6, kHairBand = 0.15;
constexpr int kHairlineRun = 3;  // pixels unlike the skin in a row that make the hairline

// One column of the hairline search: from `base` up the face (`up`, unit, in pixels) the first
// run of kHairlineRun pixels unlike the skin is the hairline; the band above it adds its pixels
// unlike the skin to `hair`. False where no hairline is found or the band leaves the photo.

bool SampleHairColumn(const Rgb8Image& photo, const Vec2d& base, const Vec2d& up, double length, const Rgb& skin,
                      ColourSamples& hair) {
  const auto unlike_skin = [&](const Rgb& c) { return Distance(c, skin) > kHairSkinContrast; };
  int run = 0;
  double hairline = -1;
  for (double t = kHairSearchStart * length; t <= kHairlineReach * length; t += 1.0) {
    const Vec2d p = base + t * up;
    if (!InsidePhoto(photo, p)) return false;
    run = unlike_skin(ColourAt(photo, p)) ? run + 1 : 0;
    if (run == kHairlineRun) {
      hairline = t - (kHairlineRun - 1);
      break;
    }
  }
  if (hairline < 0 || !InsidePhoto(photo, base + (hairline + kHairBand * length) * up)) return false;
  for (double t = hairline; t <= hairline + kHairBand * length; t += 1.0) {
    const Rgb c = ColourAt(photo, base + t * up);
    if (unlike_skin(c)) hair.Add(c);
  }
  return true;
}

}  // namespace

IdentitySpec::PhotoAppearance MeasurePhotoAppearance(const Rgb8Image& photo, const Landmarks68& l) {
  IdentitySpec::PhotoAppearance out;
  const double eyes = (l[45] - l[36]).norm();
  ColourSamples skin = PixelsInDisks(photo, {0.5 * (l[30] + l[2]), 0.5 * (l[30] + l[14])}, 0.12 * eyes);
  out.skin = Median(skin);

  const Vec2d brows = 0.5 * (l[19] + l[24]);
  const double length = (brows - l[8]).norm();
  if (length < 1) return out;
  const Vec2d up = (brows - l[8]) / length;
  const int columns = std::max(2, static_cast<int>((l[25] - l[18]).norm()));
  ColourSamples hair;
  int found = 0;
  for (int i = 0; i < columns; ++i) {
    const double a = static_cast<double>(i) / (columns - 1);
    found += SampleHairColumn(photo, (1 - a) * l[18] + a * l[25], up, length, out.skin, hair);
  }
  out.hair = Median(hair);
  out.hair_seen = 2 * found >= columns;  // a found hairline adds its own run of pixels to `hair`
  return out;
}

}  // namespace gaia
