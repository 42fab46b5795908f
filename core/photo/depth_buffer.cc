#include "core/photo/depth_buffer.h"

#include <algorithm>
#include <cmath>

namespace gaia {
namespace {

struct ScreenPoint {
  double x, y, inv_z;
};

void DrawTriangle(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c, DepthBuffer& out) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(out.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(out.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
      const double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
      const double wc = 1.0 - wa - wb;
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const float z = static_cast<float>(1.0 / (wa * a.inv_z + wb * b.inv_z + wc * c.inv_z));
      float& d = out.z[static_cast<size_t>(y) * out.width + x];
      d = std::min(d, z);
    }
  }
}

}  // namespace

DepthBuffer RasterizeDepth(const std::vector<Vec3d>& camera_points, const Faces3i& faces, const Camera& camera,
                           double scale) {
  DepthBuffer out;
  out.scale = scale;
  out.width = std::max(1, static_cast<int>(std::ceil(camera.width * scale)));
  out.height = std::max(1, static_cast<int>(std::ceil(camera.height * scale)));
  out.z.assign(static_cast<size_t>(out.width) * out.height, std::numeric_limits<float>::infinity());
  auto project = [&](const Vec3d& p) {
    return ScreenPoint{(camera.fx * p.x() / p.z() + camera.cx) * scale, (camera.fy * p.y() / p.z() + camera.cy) * scale,
                       1.0 / p.z()};
  };
  for (int t = 0; t < faces.rows(); ++t) {
    const Vec3d& a = camera_points[faces(t, 0)];
    const Vec3d& b = camera_points[faces(t, 1)];
    const Vec3d& c = camera_points[faces(t, 2)];
    if (a.z() <= camera.znear || b.z() <= camera.znear || c.z() <= camera.znear) continue;
    DrawTriangle(project(a), project(b), project(c), out);
  }
  return out;
}

}  // namespace gaia
