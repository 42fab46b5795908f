#include "core/uv/uv_bindings.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace gaia {
namespace {

constexpr double kInsideTolerance = 1e-9;

double SignedArea(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Barycentrics of p in triangle (a, b, c) of signed area `area` (nonzero).
Vec3d Barycentric(const Vec2d& a, const Vec2d& b, const Vec2d& c, double area, const Vec2d& p) {
  const double w1 = SignedArea(a, p, c) / area;
  const double w2 = SignedArea(a, b, p) / area;
  return Vec3d(1.0 - w1 - w2, w1, w2);
}

// Clamps tiny negative weights of an inclusive hit and renormalizes.
Vec3f CleanWeights(const Vec3d& w) {
  const Vec3d c = w.cwiseMax(0.0);
  return (c / c.sum()).cast<float>();
}

}  // namespace

absl::StatusOr<UvBindings> RasterizeUvBindings(const HeadModel& model, int resolution) {
  if (resolution < kMinUvResolution || resolution > kMaxUvResolution) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "uv resolution: %d, must be in [%d, %d]", resolution, kMinUvResolution, kMaxUvResolution));
  }
  const int t = resolution;
  std::vector<int> face_of_texel(static_cast<size_t>(t) * t, -1);
  std::vector<Vec3f> bary_of_texel(face_of_texel.size());
  for (int f = 0; f < model.num_faces(); ++f) {
    const Vec2d a = model.uv.row(model.uv_faces(f, 0)).cast<double>().transpose() * t;
    const Vec2d b = model.uv.row(model.uv_faces(f, 1)).cast<double>().transpose() * t;
    const Vec2d c = model.uv.row(model.uv_faces(f, 2)).cast<double>().transpose() * t;
    const double area = SignedArea(a, b, c);
    if (!(std::abs(area) > 1e-20)) continue;  // degenerate in UV: binds nothing
    // Texel centres (j + 0.5, i + 0.5) inside the bounding box, in texel units.
    const int j0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}) - 0.5 - 1e-6)));
    const int j1 = std::min(t - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}) - 0.5 + 1e-6)));
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}) - 0.5 - 1e-6)));
    const int i1 = std::min(t - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}) - 0.5 + 1e-6)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const size_t texel = static_cast<size_t>(i) * t + j;
        if (face_of_texel[texel] >= 0) continue;  // a lower-index triangle won
        const Vec3d w = Barycentric(a, b, c, area, Vec2d(j + 0.5, i + 0.5));
        if (w.minCoeff() < -kInsideTolerance) continue;
        face_of_texel[texel] = f;
        bary_of_texel[texel] = CleanWeights(w);
      }
    }
  }
  UvBindings out;
  out.resolution = t;
  out.gaussian_of_texel.assign(face_of_texel.size(), -1);
  for (size_t texel = 0; texel < face_of_texel.size(); ++texel) {
    const int f = face_of_texel[texel];
    if (f < 0) continue;
    out.gaussian_of_texel[texel] = out.size();
    out.texel.push_back(static_cast<int>(texel));
    out.face.push_back(f);
    out.vertices.push_back(model.faces.row(f).transpose());
    out.bary.push_back(bary_of_texel[texel]);
  }
  if (out.size() == 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("uv: no texel of the %d×%d layout is covered by a triangle", t, t));
  }
  return out;
}

}  // namespace gaia
