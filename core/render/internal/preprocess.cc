#include "core/render/internal/preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/render/sh.h"

namespace gaia::render_internal {

int EffectiveShDegree(const GaussianCloud& cloud, const RenderOptions& options) {
  return options.sh_degree < 0 ? cloud.sh_degree : std::min(options.sh_degree, cloud.sh_degree);
}

namespace {

void Cull(ProjectedSplats& out, int i) { out.rects[i] = TileRect(); }

// R(q) for a unit quaternion (w, x, y, z).
Eigen::Matrix3f QuaternionToMatrix(const float* q) {
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3f r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

}  // namespace

void PreprocessRange(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
                     int begin, int end, ProjectedSplats& out) {
  const Eigen::Matrix3f view_r = camera.rotation().cast<float>();
  const Eigen::Vector3f view_t = camera.translation().cast<float>();
  const Eigen::Vector3f cam_pos = camera.position().cast<float>();
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float lim_x = 1.3f * static_cast<float>(camera.tan_half_fov_x());
  const float lim_y = 1.3f * static_cast<float>(camera.tan_half_fov_y());
  const int tiles_x = (camera.width + kTileSize - 1) / kTileSize;
  const int tiles_y = (camera.height + kTileSize - 1) / kTileSize;
  const int degree = EffectiveShDegree(cloud, options);
  const int stride = cloud.sh_coefficients() * 3;

  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&cloud.positions[3 * i]);
    const Eigen::Vector3f t = view_r * p + view_t;
    if (t.z() <= 0.2f) {
      Cull(out, i);
      continue;
    }
    // Σ2D = J W Σ Wᵀ Jᵀ with Σ = R S Sᵀ Rᵀ, evaluated as M Mᵀ for M = J W R S (2×3), with the
    // clamp inside J only (EWA, Zwicker et al. 2001).
    const float tx = std::clamp(t.x() / t.z(), -lim_x, lim_x) * t.z();
    const float ty = std::clamp(t.y() / t.z(), -lim_y, lim_y) * t.z();
    Eigen::Matrix<float, 2, 3> j;
    j << fx / t.z(), 0.0f, -(fx * tx) / (t.z() * t.z()), 0.0f, fy / t.z(), -(fy * ty) / (t.z() * t.z());
    const Eigen::Matrix<float, 2, 3> m =
        (j * view_r) * QuaternionToMatrix(&cloud.rotations[4 * i]) *
        Eigen::Vector3f(cloud.scales[3 * i], cloud.scales[3 * i + 1], cloud.scales[3 * i + 2]).asDiagonal();
    const Eigen::Matrix2f cov = m * m.transpose();
    const float a = cov(0, 0) + 0.3f, b = cov(0, 1), c = cov(1, 1) + 0.3f;
    const float det = a * c - b * b;
    if (!(det > 0.0f)) {
      Cull(out, i);
      continue;
    }
    float opacity = cloud.opacities[i];
    if (options.antialiased) {
      const float det0 = cov(0, 0) * cov(1, 1) - b * b;
      opacity *= std::sqrt(std::max(0.005f * 0.005f, det0 / det));
    }
    if (!(opacity >= 1.0f / 255.0f)) {  // α = min(.99, o·e^power) ≤ o < 1/255 everywhere
      Cull(out, i);
      continue;
    }
    const float mid = 0.5f * (a + c);
    const float lambda1 = mid + std::sqrt(std::max(0.1f, mid * mid - det));
    const float radius = std::ceil(3.0f * std::sqrt(lambda1));
    const float u = fx * t.x() / t.z() + cx, v = fy * t.y() / t.z() + cy;
    // Reference tile rectangle (integer-centre pixel space, (int) truncation) ...
    const float uc = u - 0.5f, vc = v - 0.5f;
    int x0 = std::clamp(static_cast<int>((uc - radius) / kTileSize), 0, tiles_x);
    int x1 = std::clamp(static_cast<int>((uc + radius + kTileSize - 1) / kTileSize), 0, tiles_x);
    int y0 = std::clamp(static_cast<int>((vc - radius) / kTileSize), 0, tiles_y);
    int y1 = std::clamp(static_cast<int>((vc + radius + kTileSize - 1) / kTileSize), 0, tiles_y);
    // ... narrowed to the α ≥ 1/255 ellipse's bounding box, half-extents sqrt(L·Σ2D), +1 px.
    const float log_o = std::log(opacity);
    const float level = 2.0f * (log_o - kLogMinAlpha);
    const float ex = std::sqrt(level * a) + 1.0f, ey = std::sqrt(level * c) + 1.0f;
    x0 = std::max(x0, static_cast<int>(std::floor((uc - ex) / kTileSize)));
    x1 = std::min(x1, static_cast<int>(std::floor((uc + ex) / kTileSize)) + 1);
    y0 = std::max(y0, static_cast<int>(std::floor((vc - ey) / kTileSize)));
    y1 = std::min(y1, static_cast<int>(std::floor((vc + ey) / kTileSize)) + 1);
    if (x1 <= x0 || y1 <= y0) {
      Cull(out, i);
      continue;
    }
    out.rects[i] = {static_cast<int16_t>(x0), static_cast<int16_t>(y0), static_cast<int16_t>(x1),
                    static_cast<int16_t>(y1)};
    const Eigen::Vector3f dir = (p - cam_pos).normalized();
    const Eigen::Vector3f rgb = ShColor(cloud.sh.data() + static_cast<size_t>(i) * stride, degree, dir);
    out.records[i] = {u, v, c / det, -b / det, a / det, level, log_o, rgb.x(), rgb.y(), rgb.z(), t.z(), 0.0f};
    std::memcpy(&out.depth_keys[i], &out.records[i].depth, sizeof(float));
  }
}

}  // namespace gaia::render_internal
