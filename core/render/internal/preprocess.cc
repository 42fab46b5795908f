#include "core/render/internal/preprocess.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "core/render/internal/transpose8.h"
#include "core/render/render_constants.h"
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
        lim_x(kFovClamp * static_cast<float>(camera.tan_half_fov_x())),
        lim_y(kFovClamp * static_cast<float>(camera.tan_half_fov_y())),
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
inline float Floor(float x) { return std::floor(x); }
inline F8 Floor(const F8& x) { return x.floor(); }
inline float MinS(float x, float s) { return std::min(x, s); }
inline F8 MinS(const F8& x, float s) { return x.min(s); }
inline float Max(float a, float b) { return std::max(a, b); }
inline F8 Max(const F8& a, const F8& b) { return a.max(b); }
inline float Min(float a, float b) { return std::min(a, b); }
inline F8 Min(const F8& a, const F8& b) { return a.min(b); }
// The reference's (int) truncation of a tile coordinate clamped to [0, limit], kept in float:
// clamped to [0, limit], ⌊t⌋ and truncation agree.
inline float TileCoord(float t, int limit) { return MinS(MaxS(Floor(t), 0.0f), static_cast<float>(limit)); }
inline F8 TileCoord(const F8& t, int limit) { return MinS(MaxS(Floor(t), 0.0f), static_cast<float>(limit)); }
// A TileCoord value as an int (NaN, from non-finite input, → 0).
inline int16_t TileIndex(float t) { return t > 0.0f ? static_cast<int16_t>(t) : 0; }

// From the dilated 2D covariance (a, b, c), its determinant and the opacity: the radius, the
// conic, the α ≥ 1/255 level and extents (splatting.md §1.2 steps 5–6, plus the exact culls).
template <typename T>
struct SplatMath {
  T radius, log_o, level, ex, ey, conic_a, conic_b, conic_c, inv_a, det_conic;

  SplatMath() = default;
  SplatMath(const T& a, const T& b, const T& c, const T& det, const T& opacity) {
    const T mid = 0.5f * (a + c);
    radius = Ceil(kRadiusSigmas * Sqrt(mid + Sqrt(MaxS(mid * mid - det, kMinDiscriminant))));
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

// The tile rectangle: the reference one (integer-centre pixel space, (int) truncation), narrowed
// to the α ≥ 1/255 ellipse's bounding box (half-extents sqrt(L·Σ2D), +1 px).
template <typename T>
struct TileBox {
  T x0, y0, x1, y1;  // TileCoord values

  TileBox(const FrameConstants& k, const T& u, const T& v, const SplatMath<T>& m) {
    const T uc = u - 0.5f, vc = v - 0.5f;
    constexpr float kInvTile = 1.0f / kTileSize;
    x0 = Max(TileCoord((uc - m.radius) * kInvTile, k.tiles_x), TileCoord((uc - m.ex - 1.0f) * kInvTile, k.tiles_x));
    x1 = Min(TileCoord((uc + m.radius + (kTileSize - 1)) * kInvTile, k.tiles_x),
             TileCoord(Floor((uc + m.ex + 1.0f) * kInvTile) + 1.0f, k.tiles_x));
    y0 = Max(TileCoord((vc - m.radius) * kInvTile, k.tiles_y), TileCoord((vc - m.ey - 1.0f) * kInvTile, k.tiles_y));
    y1 = Min(TileCoord((vc + m.radius + (kTileSize - 1)) * kInvTile, k.tiles_y),
             TileCoord(Floor((vc + m.ey + 1.0f) * kInvTile) + 1.0f, k.tiles_y));
  }
};

// Writes splat i's rectangle, record (colour rgb, before the max(c + 0.5, 0)) and depth key, or
// culls it: behind the near plane, degenerate, o < 1/255 (α ≤ o everywhere) or no tile.
void Store(int i, bool in_front, float u, float v, float depth, float det,
           float opacity, const SplatMath<float>& m, float x0, float y0, float x1, float y1,
           const float rgb[3], ProjectedSplats& out) {
  if (!in_front || !(det > 0.0f) || !(opacity >= kMinAlpha) || !(x1 > x0) || !(y1 > y0)) {
    Cull(out, i);
    return;
  }
  out.rects[i] = {TileIndex(x0), TileIndex(y0), TileIndex(x1), TileIndex(y1)};
  out.records[i] = {u, v, m.conic_a, m.conic_b, m.conic_c, m.level, m.log_o,
                    std::max(rgb[0] + 0.5f, 0.0f), std::max(rgb[1] + 0.5f, 0.0f), std::max(rgb[2] + 0.5f, 0.0f),
                    depth, m.inv_a, m.det_conic, v - m.ey, v + m.ey, 0.0f};
  std::memcpy(&out.depth_keys[i], &depth, sizeof(float));
}

// One Gaussian, scalar.
void PreprocessOne(const GaussianCloud& cloud, const FrameConstants& k, int i, ProjectedSplats& out) {
  const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&cloud.positions[3 * i]);
  const Eigen::Vector3f t = k.view_r * p + k.view_t;
  if (t.z() <= kNearCull) {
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
  const float a = cov(0, 0) + kDilation, b = cov(0, 1), c = cov(1, 1) + kDilation, det = a * c - b * b;
  float opacity = cloud.opacities[i];
  if (k.antialiased) {
    opacity *= std::sqrt(std::max(kMinCompensation * kMinCompensation, (cov(0, 0) * cov(1, 1) - b * b) / det));
  }
  const float u = k.fx * t.x() * inv_z + k.cx, v = k.fy * t.y() * inv_z + k.cy;
  const SplatMath<float> math(a, b, c, det, opacity);
  const TileBox<float> box(k, u, v, math);
  const Eigen::Vector3f dir = (p - k.cam_pos).normalized();
  float basis[16], rgb[3] = {0.0f, 0.0f, 0.0f};
  ShBasis(dir.x(), dir.y(), dir.z(), k.degree, basis);
  const float* sh = cloud.sh.data() + static_cast<size_t>(i) * k.sh_stride;
  for (int j = 0; j < (k.degree + 1) * (k.degree + 1); ++j) {
    for (int ch = 0; ch < 3; ++ch) rgb[ch] += basis[j] * sh[3 * j + ch];
  }
  Store(i, true, u, v, t.z(), det, opacity, math, box.x0, box.y0, box.x1, box.y1, rgb, out);
}

// The 16 record fields of eight splats (field-major lanes) as eight 64-byte records, by
// streaming stores: whole lines, not read first, and no other core's copy to take back (the
// raster reads them on both cores; with cached stores the 2-thread preprocess ran at 1-thread
// speed: 4.2 vs 2.7 ms at 262K). Culled lanes get records too: only listed splats are read.
void StoreRecords(const F8 fields[16], SplatRecord* records) {
  static_assert(offsetof(SplatRecord, u) == 0 && offsetof(SplatRecord, pad) == 15 * sizeof(float));
  for (int half = 0; half < 2; ++half) {
    __m256 r[8];
    for (int f = 0; f < 8; ++f) r[f] = _mm256_loadu_ps(fields[8 * half + f].data());
    Transpose8(r);
    for (int l = 0; l < 8; ++l) _mm256_stream_ps(reinterpret_cast<float*>(&records[l]) + 8 * half, r[l]);
  }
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
  const F8 a = cov00 + kDilation, c = cov11 + kDilation, det = a * c - cov01 * cov01;
  F8 opacity = Eigen::Map<const F8>(&cloud.opacities[i0]);
  if (k.antialiased) {
    opacity *= ((cov00 * cov11 - cov01 * cov01) / det).max(kMinCompensation * kMinCompensation).sqrt();
  }
  const F8 u = k.fx * tx * inv_z + k.cx, v = k.fy * ty * inv_z + k.cy;
  const F8 dx = px - k.cam_pos.x(), dy = py - k.cam_pos.y(), dz = pz - k.cam_pos.z();
  const F8 inv_len = (dx * dx + dy * dy + dz * dz).rsqrt();
  const SplatMath<F8> math(a, cov01, c, det, opacity);
  const TileBox<F8> box(k, u, v, math);
  F8 basis[16];
  ShBasis<F8>(dx * inv_len, dy * inv_len, dz * inv_len, k.degree, basis);
  const float* sh = cloud.sh.data() + static_cast<size_t>(i0) * k.sh_stride;
  F8 rgb[3] = {F8::Zero(), F8::Zero(), F8::Zero()};
  for (int j = 0; j < (k.degree + 1) * (k.degree + 1); ++j) {
    for (int ch = 0; ch < 3; ++ch) rgb[ch] += basis[j] * Lanes(sh, k.sh_stride, 3 * j + ch);
  }
  const F8 fields[16] = {u, v, math.conic_a, math.conic_b, math.conic_c, math.level, math.log_o,
                         (rgb[0] + 0.5f).max(0.0f), (rgb[1] + 0.5f).max(0.0f), (rgb[2] + 0.5f).max(0.0f),
                         tz, math.inv_a, math.det_conic, v - math.ey, v + math.ey, F8::Zero()};
  StoreRecords(fields, &out.records[i0]);
  std::memcpy(&out.depth_keys[i0], tz.data(), 8 * sizeof(float));
  const auto visible = (tz > kNearCull) && (det > 0.0f) && (opacity >= kMinAlpha) && (box.x1 > box.x0) &&
                       (box.y1 > box.y0);
  for (int l = 0; l < 8; ++l) {
    out.rects[i0 + l] = visible[l] ? TileRect{TileIndex(box.x0[l]), TileIndex(box.y0[l]), TileIndex(box.x1[l]),
                                              TileIndex(box.y1[l])}
                                   : TileRect();
  }
}

}  // namespace

void PreprocessRange(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
                     int begin, int end, ProjectedSplats& out) {
  const FrameConstants k(cloud, camera, options);
  int i = begin;
  for (; i + 8 <= end; i += 8) PreprocessEight(cloud, k, i, out);
  for (; i < end; ++i) PreprocessOne(cloud, k, i, out);
  _mm_sfence();  // the streamed records are visible before the pool's hand-off
}

}  // namespace gaia::render_internal
