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

// R(q) for a unit quaternion (w, x, y, z), for one Gaussian (float) or eight (F8 lanes).
template <typename T>
void QuaternionToMatrix(const T& w, const T& x, const T& y, const T& z, T r[3][3]) {
  r[0][0] = 1 - 2 * (y * y + z * z), r[0][1] = 2 * (x * y - w * z), r[0][2] = 2 * (x * z + w * y);
  r[1][0] = 2 * (x * y + w * z), r[1][1] = 1 - 2 * (x * x + z * z), r[1][2] = 2 * (y * z - w * x);
  r[2][0] = 2 * (x * z - w * y), r[2][1] = 2 * (y * z + w * x), r[2][2] = 1 - 2 * (x * x + y * y);
}

// Camera constants of a frame, in float.
struct FrameConstants {
  Eigen::Matrix3f view_r;
  Eigen::Vector3f view_t, cam_pos;
  float fx, fy, cx, cy, lim_x, lim_y;
  int tiles_x, tiles_y, degree, sh_stride;
  bool antialiased;

  FrameConstants(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options)
      : view_r(camera.rotation().cast<float>()),
        view_t(camera.translation().cast<float>()),
        cam_pos(camera.position().cast<float>()),
        fx(static_cast<float>(camera.fx)),
        fy(static_cast<float>(camera.fy)),
        cx(static_cast<float>(camera.cx)),
        cy(static_cast<float>(camera.cy)),
        lim_x(1.3f * static_cast<float>(camera.tan_half_fov_x())),
        lim_y(1.3f * static_cast<float>(camera.tan_half_fov_y())),
        tiles_x((camera.width + kTileSize - 1) / kTileSize),
        tiles_y((camera.height + kTileSize - 1) / kTileSize),
        degree(EffectiveShDegree(cloud, options)),
        sh_stride(cloud.sh_coefficients() * 3),
        antialiased(options.antialiased) {}
};

// Elementwise helpers so the splat math below is written once for float and for 8 lanes.
using F8 = Eigen::Array<float, 8, 1>;
inline float Sqrt(float x) { return std::sqrt(x); }
inline F8 Sqrt(const F8& x) { return x.sqrt(); }
inline float Log(float x) { return std::log(x); }
inline F8 Log(const F8& x) { return x.log(); }
inline float Ceil(float x) { return std::ceil(x); }
inline F8 Ceil(const F8& x) { return x.ceil(); }
inline float MaxS(float x, float s) { return std::max(x, s); }
inline F8 MaxS(const F8& x, float s) { return x.max(s); }

// From the dilated 2D covariance (a, b, c), its determinant and the opacity: the radius, the
// conic, the α ≥ 1/255 level and extents (splatting.md §1.2 steps 5–6, plus the exact culls).
template <typename T>
struct SplatMath {
  T radius, log_o, level, ex, ey, conic_a, conic_b, conic_c, inv_a, det_conic;

  SplatMath(const T& a, const T& b, const T& c, const T& det, const T& opacity) {
    const T mid = 0.5f * (a + c);
    radius = Ceil(3.0f * Sqrt(mid + Sqrt(MaxS(mid * mid - det, 0.1f))));
    log_o = Log(opacity);
    level = 2.0f * (log_o - kLogMinAlpha);
    ex = Sqrt(level * a);
    ey = Sqrt(level * c);
    conic_a = c / det;
    conic_b = -b / det;
    conic_c = a / det;
    inv_a = det / c;
    det_conic = conic_a * conic_c - conic_b * conic_b;
  }
};

// Lane l of the 8-lane math, as floats.
SplatMath<float> Lane(const SplatMath<F8>& m, int l) {
  SplatMath<float> out(1, 0, 1, 1, 1);
  for (auto [dst, src] : {std::pair{&out.radius, &m.radius}, {&out.log_o, &m.log_o}, {&out.level, &m.level},
                          {&out.ex, &m.ex}, {&out.ey, &m.ey}, {&out.conic_a, &m.conic_a},
                          {&out.conic_b, &m.conic_b}, {&out.conic_c, &m.conic_c}, {&out.inv_a, &m.inv_a},
                          {&out.det_conic, &m.det_conic}}) {
    *dst = (*src)[l];
  }
  return out;
}

// Culls splat i or writes its tile rectangle, record and depth key.
void Store(const GaussianCloud& cloud, const FrameConstants& k, int i, float u, float v, float depth,
           float det, float opacity, const SplatMath<float>& m, const Eigen::Vector3f& dir,
           ProjectedSplats& out) {
  if (!(det > 0.0f) || !(opacity >= 1.0f / 255.0f)) {  // α ≤ o < 1/255 everywhere
    Cull(out, i);
    return;
  }
  // Reference tile rectangle (integer-centre pixel space, (int) truncation) ...
  const float uc = u - 0.5f, vc = v - 0.5f;
  // (int) truncation of a tile coordinate, clamped to [0, limit] (bounded first: no UB on huge u).
  auto tile = [](float t, int limit) {
    return std::clamp(static_cast<int>(std::clamp(t, -1.0f, limit + 1.0f)), 0, limit);
  };
  int x0 = tile((uc - m.radius) / kTileSize, k.tiles_x);
  int x1 = tile((uc + m.radius + kTileSize - 1) / kTileSize, k.tiles_x);
  int y0 = tile((vc - m.radius) / kTileSize, k.tiles_y);
  int y1 = tile((vc + m.radius + kTileSize - 1) / kTileSize, k.tiles_y);
  // ... narrowed to the α ≥ 1/255 ellipse's bounding box, half-extents sqrt(L·Σ2D), +1 px.
  x0 = std::max(x0, tile(std::floor((uc - m.ex - 1.0f) / kTileSize), k.tiles_x));
  x1 = std::min(x1, tile(std::floor((uc + m.ex + 1.0f) / kTileSize) + 1, k.tiles_x));
  y0 = std::max(y0, tile(std::floor((vc - m.ey - 1.0f) / kTileSize), k.tiles_y));
  y1 = std::min(y1, tile(std::floor((vc + m.ey + 1.0f) / kTileSize) + 1, k.tiles_y));
  if (x1 <= x0 || y1 <= y0) {
    Cull(out, i);
    return;
  }
  out.rects[i] = {static_cast<int16_t>(x0), static_cast<int16_t>(y0), static_cast<int16_t>(x1),
                  static_cast<int16_t>(y1)};
  const Eigen::Vector3f rgb = ShColor(cloud.sh.data() + static_cast<size_t>(i) * k.sh_stride, k.degree, dir);
  out.records[i] = {u, v, m.conic_a, m.conic_b, m.conic_c, m.level, m.log_o, rgb.x(), rgb.y(), rgb.z(),
                    depth, m.inv_a, m.det_conic, v - m.ey, v + m.ey, 0.0f};
  std::memcpy(&out.depth_keys[i], &depth, sizeof(float));
}

// One Gaussian, scalar.
void PreprocessOne(const GaussianCloud& cloud, const FrameConstants& k, int i, ProjectedSplats& out) {
  const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&cloud.positions[3 * i]);
  const Eigen::Vector3f t = k.view_r * p + k.view_t;
  if (t.z() <= 0.2f) {
    Cull(out, i);
    return;
  }
  // Σ2D = J W Σ Wᵀ Jᵀ with Σ = R S Sᵀ Rᵀ, evaluated as M Mᵀ for M = J W R S (2×3), with the
  // clamp inside J only (EWA, Zwicker et al. 2001).
  const float inv_z = 1.0f / t.z();
  const float tx = std::clamp(t.x() * inv_z, -k.lim_x, k.lim_x) * t.z();
  const float ty = std::clamp(t.y() * inv_z, -k.lim_y, k.lim_y) * t.z();
  Eigen::Matrix<float, 2, 3> j;
  j << k.fx * inv_z, 0.0f, -k.fx * tx * inv_z * inv_z, 0.0f, k.fy * inv_z, -k.fy * ty * inv_z * inv_z;
  const float* qi = &cloud.rotations[4 * i];
  float rq[3][3];
  QuaternionToMatrix(qi[0], qi[1], qi[2], qi[3], rq);
  const Eigen::Matrix<float, 2, 3> m =
      (j * k.view_r) * Eigen::Map<const Eigen::Matrix<float, 3, 3, Eigen::RowMajor>>(&rq[0][0]) *
      Eigen::Vector3f(cloud.scales[3 * i], cloud.scales[3 * i + 1], cloud.scales[3 * i + 2]).asDiagonal();
  const Eigen::Matrix2f cov = m * m.transpose();
  const float a = cov(0, 0) + 0.3f, b = cov(0, 1), c = cov(1, 1) + 0.3f, det = a * c - b * b;
  float opacity = cloud.opacities[i];
  if (k.antialiased) opacity *= std::sqrt(std::max(0.005f * 0.005f, (cov(0, 0) * cov(1, 1) - b * b) / det));
  Store(cloud, k, i, k.fx * t.x() * inv_z + k.cx, k.fy * t.y() * inv_z + k.cy, t.z(), det, opacity,
        SplatMath<float>(a, b, c, det, opacity), (p - k.cam_pos).normalized(), out);
}

// Lane l of a strided array: base[l·stride + component].
F8 Lanes(const float* base, int stride, int component) {
  F8 r;
  for (int l = 0; l < 8; ++l) r[l] = base[l * stride + component];
  return r;
}

// Eight Gaussians i0 .. i0+7: the projection and covariance math vectorized across them, then
// the per-lane culls, tile rectangle and SH colour as in the scalar path.
void PreprocessEight(const GaussianCloud& cloud, const FrameConstants& k, int i0, ProjectedSplats& out) {
  const float* pos = &cloud.positions[3 * i0];
  const F8 px = Lanes(pos, 3, 0), py = Lanes(pos, 3, 1), pz = Lanes(pos, 3, 2);
  const auto& r = k.view_r;
  const F8 tx = r(0, 0) * px + r(0, 1) * py + r(0, 2) * pz + k.view_t.x();
  const F8 ty = r(1, 0) * px + r(1, 1) * py + r(1, 2) * pz + k.view_t.y();
  const F8 tz = r(2, 0) * px + r(2, 1) * py + r(2, 2) * pz + k.view_t.z();
  const F8 inv_z = tz.inverse();
  const F8 txc = (tx * inv_z).max(-k.lim_x).min(k.lim_x) * tz;
  const F8 tyc = (ty * inv_z).max(-k.lim_y).min(k.lim_y) * tz;
  const F8 j00 = k.fx * inv_z, j02 = -k.fx * txc * inv_z * inv_z;
  const F8 j11 = k.fy * inv_z, j12 = -k.fy * tyc * inv_z * inv_z;
  // JW (2×3): J has zeros at (0,1) and (1,0).
  F8 jw[2][3];
  for (int c = 0; c < 3; ++c) {
    jw[0][c] = j00 * r(0, c) + j02 * r(2, c);
    jw[1][c] = j11 * r(1, c) + j12 * r(2, c);
  }
  const float* q = &cloud.rotations[4 * i0];
  const F8 w = Lanes(q, 4, 0), x = Lanes(q, 4, 1), y = Lanes(q, 4, 2), z = Lanes(q, 4, 3);
  F8 rq[3][3];
  QuaternionToMatrix(w, x, y, z, rq);
  const float* sc = &cloud.scales[3 * i0];
  const F8 s[3] = {Lanes(sc, 3, 0), Lanes(sc, 3, 1), Lanes(sc, 3, 2)};
  F8 m[2][3];  // M = JW·R(q)·S
  for (int row = 0; row < 2; ++row) {
    for (int c = 0; c < 3; ++c) {
      m[row][c] = (jw[row][0] * rq[0][c] + jw[row][1] * rq[1][c] + jw[row][2] * rq[2][c]) * s[c];
    }
  }
  const F8 cov00 = m[0][0] * m[0][0] + m[0][1] * m[0][1] + m[0][2] * m[0][2];
  const F8 cov01 = m[0][0] * m[1][0] + m[0][1] * m[1][1] + m[0][2] * m[1][2];
  const F8 cov11 = m[1][0] * m[1][0] + m[1][1] * m[1][1] + m[1][2] * m[1][2];
  const F8 a = cov00 + 0.3f, c = cov11 + 0.3f, det = a * c - cov01 * cov01;
  F8 opacity = Eigen::Map<const F8>(&cloud.opacities[i0]);
  if (k.antialiased) {
    opacity *= ((cov00 * cov11 - cov01 * cov01) / det).max(0.005f * 0.005f).sqrt();
  }
  const F8 u = k.fx * tx * inv_z + k.cx, v = k.fy * ty * inv_z + k.cy;
  const F8 dx = px - k.cam_pos.x(), dy = py - k.cam_pos.y(), dz = pz - k.cam_pos.z();
  const F8 inv_len = (dx * dx + dy * dy + dz * dz).rsqrt();
  const SplatMath<F8> math(a, cov01, c, det, opacity);
  for (int l = 0; l < 8; ++l) {
    if (tz[l] <= 0.2f) {
      Cull(out, i0 + l);
      continue;
    }
    Store(cloud, k, i0 + l, u[l], v[l], tz[l], det[l], opacity[l], Lane(math, l),
          Eigen::Vector3f(dx[l], dy[l], dz[l]) * inv_len[l], out);
  }
}

}  // namespace

void PreprocessRange(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
                     int begin, int end, ProjectedSplats& out) {
  const FrameConstants k(cloud, camera, options);
  int i = begin;
  for (; i + 8 <= end; i += 8) PreprocessEight(cloud, k, i, out);
  for (; i < end; ++i) PreprocessOne(cloud, k, i, out);
}

}  // namespace gaia::render_internal
