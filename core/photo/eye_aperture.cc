#include "core/photo/eye_aperture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/util/math.h"

namespace gaia {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kColumnU[3] = {-0.08, 0.0, 0.08};
constexpr double kAbove = 0.3, kBelow = 0.35;                   // the columns' reach, in w
constexpr double kCheekNear = 0.45, kCheekFar = 0.6, kCheekHalfWidth = 0.3;

// Rec. 601 luminance of the pixel nearest p; nullopt outside the image.
std::optional<double> Luminance(const Rgb8Image& image, const Vec2d& p) {
  const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return std::nullopt;
  const uint8_t* c = image.Pixel(x, y);
  return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct EyeFrame {
  Vec2d centre, across, down;
  double width;
};

EyeFrame FrameOf(const Landmarks68& l, int first) {
  EyeFrame f;
  const Vec2d corners = l[first + 3] - l[first];
  f.width = corners.norm();
  f.across = corners / f.width;
  f.down = Vec2d(-f.across.y(), f.across.x());
  if (f.down.y() < 0) f.down = -f.down;
  f.centre = 0.25 * (l[first + 1] + l[first + 2] + l[first + 4] + l[first + 5]);
  return f;
}

std::optional<double> CheekLuminance(const Rgb8Image& image, const EyeFrame& f) {
  std::vector<double> values;
  const int n = std::max(2, static_cast<int>(std::ceil(2 * kCheekHalfWidth * f.width)));
  const int m = std::max(2, static_cast<int>(std::ceil((kCheekFar - kCheekNear) * f.width)));
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= m; ++j) {
      const double u = -kCheekHalfWidth + 2 * kCheekHalfWidth * i / n;
      const double v = kCheekNear + (kCheekFar - kCheekNear) * j / m;
      const std::optional<double> y = Luminance(image, f.centre + f.width * (u * f.across + v * f.down));
      if (!y) return std::nullopt;
      values.push_back(*y);
    }
  }
  return Median(std::move(values));
}

// The span from the first dark pixel to the last along one column, in pixels; 0 where none is
// dark (a shut lid, skin from brow to cheek); none where the column leaves the image.
std::optional<double> DarkSpan(const Rgb8Image& image, const EyeFrame& f, double u, double dark_below) {
  const int steps = static_cast<int>(std::ceil((kAbove + kBelow) * f.width));
  std::optional<int> first, last;
  for (int k = 0; k <= steps; ++k) {
    const double v = -kAbove + (kAbove + kBelow) * k / steps;
    const std::optional<double> y = Luminance(image, f.centre + f.width * (u * f.across + v * f.down));
    if (!y) return std::nullopt;
    if (*y < dark_below) {
      if (!first) first = k;
      last = k;
    }
  }
  if (!first) return 0.0;
  return (*last - *first + 1) * (kAbove + kBelow) * f.width / steps;
}

double Aperture(const Rgb8Image& image, const Landmarks68& l, int first) {
  const EyeFrame f = FrameOf(l, first);
  if (!(f.width > 1) || f.width > image.width + image.height) return kNaN;  // also NaN points
  const std::optional<double> skin = CheekLuminance(image, f);
  if (!skin) return kNaN;
  std::vector<double> spans;
  for (double u : kColumnU) {
    const std::optional<double> s = DarkSpan(image, f, u, kApertureDarkShare * *skin);
    if (!s) return kNaN;
    spans.push_back(*s / f.width);
  }
  return Median(std::move(spans));
}

}  // namespace

std::array<double, 2> MeasureEyeAperture(const Rgb8Image& image, const Landmarks68& landmarks) {
  return {Aperture(image, landmarks, 42), Aperture(image, landmarks, 36)};
}

double EyelidClosureObserved(double aperture, double open_aperture) {
  if (!std::isfinite(aperture) || !std::isfinite(open_aperture) || open_aperture <= 0) return kNaN;
  return Clamp((1 - aperture / open_aperture) / (1 - kClosedApertureShare), 0.0, 1.0);
}

std::array<double, 2> EyelidClosuresObserved(const std::array<double, 2>& aperture, std::array<double, 2>& open_aperture) {
  std::array<double, 2> closure;
  for (int k = 0; k < 2; ++k) {
    if (std::isnan(open_aperture[k]) || aperture[k] > open_aperture[k]) open_aperture[k] = aperture[k];
    closure[k] = EyelidClosureObserved(aperture[k], open_aperture[k]);
  }
  return closure;
}

}  // namespace gaia
