// File: render_reference.cc
//
// RenderReference (render_reference.h): the 3DGS forward pass of splatting.md §1 written as
// plainly as possible, so that it can be read against the specification line by line. Written
// from the specification text only (no Inria / OpenSplat code).
//
//   1. per Gaussian: view transform, near cull, 3D covariance, EWA 2D covariance with the
//      1.3·tan(fov) clamp inside J, +0.3 dilation, conic, radius, pixel centre, tile rectangle,
//      SH colour;
//   2. per tile: the Gaussians whose rectangle holds the tile, stable-sorted by view depth;
//   3. per pixel: front-to-back α blending with the 1/255 skip and the 1e-4 stop.
//
// All per-Gaussian and per-pixel arithmetic is scalar float, one operation at a time in the order
// the specification writes it, with std::exp / std::sqrt / std::ceil. Floating-point contraction
// (a·b + c fused into one FMA, which GCC does by default for C++ when -mfma is on) is turned off
// for this file, so every result is the IEEE-rounded value of the written expression and does
// not depend on the compiler's choices.
#include "core/render/render_reference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/render/render_constants.h"
#include "core/render/sh.h"

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace gaia {
namespace {

// What the raster step needs of one Gaussian that survived the preprocess.
struct Splat {
  float u = 0, v = 0;              // centre in pixels, pixel (i, j) centred at (i + .5, j + .5)
  float conic_a = 0, conic_b = 0, conic_c = 0;  // inverse 2D covariance (A, B, C)
  float opacity = 0;               // o, or o·ρ when antialiased
  float depth = 0;                 // p_view.z
  float rgb[3] = {0, 0, 0};
  int rect_min_x = 0, rect_min_y = 0, rect_max_x = 0, rect_max_y = 0;  // tiles, max exclusive
};

// (int)(value) with C truncation toward zero, for a value that is then clamped to [0, n]. The
// clamp to [−1, n + 1] first keeps the conversion defined for huge coordinates (a Gaussian just
// beyond the near plane far off-axis); it cannot change the clamped result.
int TruncThenClamp(float value, int n) {
  const float bounded = std::min(std::max(value, -1.0f), static_cast<float>(n) + 1.0f);
  const int truncated = static_cast<int>(bounded);
  return std::min(std::max(truncated, 0), n);
}

// computeColorFromSH: c = C0·sh0 − C1·y·sh1 + C1·z·sh2 − C1·x·sh3 + …, rgb = max(c + 0.5, 0).
void ShColour(const float* sh, int degree, float x, float y, float z, float rgb[3]) {
  for (int ch = 0; ch < 3; ++ch) {
    auto s = [sh, ch](int k) { return sh[3 * k + ch]; };
    float c = kShC0 * s(0);
    if (degree >= 1) {
      c = c - kShC1 * y * s(1) + kShC1 * z * s(2) - kShC1 * x * s(3);
      if (degree >= 2) {
        const float xx = x * x, yy = y * y, zz = z * z;
        const float xy = x * y, yz = y * z, xz = x * z;
        c = c + kShC2[0] * xy * s(4) + kShC2[1] * yz * s(5) + kShC2[2] * (2.0f * zz - xx - yy) * s(6) +
            kShC2[3] * xz * s(7) + kShC2[4] * (xx - yy) * s(8);
        if (degree >= 3) {
          c = c + kShC3[0] * y * (3.0f * xx - yy) * s(9) + kShC3[1] * xy * z * s(10) +
              kShC3[2] * y * (4.0f * zz - xx - yy) * s(11) +
              kShC3[3] * z * (2.0f * zz - 3.0f * xx - 3.0f * yy) * s(12) +
              kShC3[4] * x * (4.0f * zz - xx - yy) * s(13) + kShC3[5] * z * (xx - yy) * s(14) +
              kShC3[6] * x * (xx - 3.0f * yy) * s(15);
        }
      }
    }
    rgb[ch] = std::max(c + 0.5f, 0.0f);
  }
}

// preprocessCUDA for Gaussian i. Returns false when the Gaussian is culled.
bool Preprocess(const GaussianCloud& cloud, int i, const Camera& camera, const RenderOptions& options,
                int sh_degree, int grid_x, int grid_y, Splat& out) {
  // Camera extrinsics and intrinsics in float.
  float r[3][3], t[3];
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r[row][col] = static_cast<float>(camera.camera_from_world(row, col));
    t[row] = static_cast<float>(camera.camera_from_world(row, 3));
  }
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float tan_fovx = static_cast<float>(camera.tan_half_fov_x());
  const float tan_fovy = static_cast<float>(camera.tan_half_fov_y());

  // 1. Near cull on p_view = R·p + t.
  const float* p = cloud.positions.data() + 3 * static_cast<size_t>(i);
  float pv[3];
  for (int row = 0; row < 3; ++row) pv[row] = r[row][0] * p[0] + r[row][1] * p[1] + r[row][2] * p[2] + t[row];
  if (pv[2] <= kNearCull) return false;

  // 3. Σ = R_q S Sᵀ R_qᵀ, with M = S·R_qᵀ (M[k][j] = s_k·R_q[j][k]) and Σ = Mᵀ M.
  const float* s = cloud.scales.data() + 3 * static_cast<size_t>(i);
  const float* q = cloud.rotations.data() + 4 * static_cast<size_t>(i);
  const float qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  const float rq[3][3] = {
      {1.0f - 2.0f * (qy * qy + qz * qz), 2.0f * (qx * qy - qw * qz), 2.0f * (qx * qz + qw * qy)},
      {2.0f * (qx * qy + qw * qz), 1.0f - 2.0f * (qx * qx + qz * qz), 2.0f * (qy * qz - qw * qx)},
      {2.0f * (qx * qz - qw * qy), 2.0f * (qy * qz + qw * qx), 1.0f - 2.0f * (qx * qx + qy * qy)}};
  float m[3][3];
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) m[k][j] = s[k] * rq[j][k];
  }
  float sigma[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) sigma[a][b] = m[0][a] * m[0][b] + m[1][a] * m[1][b] + m[2][a] * m[2][b];
  }

  // 4. EWA: the clamp of x/z, y/z to ±1.3·tan_fov is used inside J only.
  const float tz = pv[2];
  const float limx = kFovClamp * tan_fovx, limy = kFovClamp * tan_fovy;
  const float txc = std::min(limx, std::max(-limx, pv[0] / tz)) * tz;
  const float tyc = std::min(limy, std::max(-limy, pv[1] / tz)) * tz;
  const float jac[2][3] = {{fx / tz, 0.0f, -(fx * txc) / (tz * tz)},
                           {0.0f, fy / tz, -(fy * tyc) / (tz * tz)}};
  // T = J·W (2×3), W = the camera rotation; Σ2D = T Σ Tᵀ.
  float tm[2][3];
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 3; ++b) tm[a][b] = jac[a][0] * r[0][b] + jac[a][1] * r[1][b] + jac[a][2] * r[2][b];
  }
  float ts[2][3];  // T Σ
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 3; ++b) {
      ts[a][b] = tm[a][0] * sigma[0][b] + tm[a][1] * sigma[1][b] + tm[a][2] * sigma[2][b];
    }
  }
  const float cov00 = ts[0][0] * tm[0][0] + ts[0][1] * tm[0][1] + ts[0][2] * tm[0][2];
  const float cov01 = ts[0][0] * tm[1][0] + ts[0][1] * tm[1][1] + ts[0][2] * tm[1][2];
  const float cov11 = ts[1][0] * tm[1][0] + ts[1][1] * tm[1][1] + ts[1][2] * tm[1][2];
  const float a = cov00 + kDilation;
  const float b = cov01;
  const float c = cov11 + kDilation;

  // 5. Conic. Inria culls det == 0 only; a negative determinant (impossible for a PSD Σ plus
  //    0.3·I except through rounding) is culled too, as gsplat does.
  const float det = a * c - b * b;
  if (!(det > 0.0f)) return false;
  out.conic_a = c / det;
  out.conic_b = -b / det;
  out.conic_c = a / det;

  // 6. Radius in pixels, ceil(3·sqrt(λmax)). Bounded before the int conversion (a radius of
  //    1e9 pixels already covers every tile of the largest valid image).
  const float mid = 0.5f * (a + c);
  const float lambda1 = mid + std::sqrt(std::max(kMinDiscriminant, mid * mid - det));
  const float radius_f = std::min(std::ceil(kRadiusSigmas * std::sqrt(lambda1)), 1e9f);
  const int radius = static_cast<int>(radius_f);

  // 7. Centre in pixels (centres at i + 0.5).
  out.u = fx * pv[0] / tz + cx;
  out.v = fy * pv[1] / tz + cy;

  // 8. Tile rectangle, in Inria's integer-centre pixel space.
  const float uc = out.u - 0.5f, vc = out.v - 0.5f;
  const float rf = static_cast<float>(radius);
  out.rect_min_x = TruncThenClamp((uc - rf) / kTileSize, grid_x);
  out.rect_max_x = TruncThenClamp((uc + rf + (kTileSize - 1)) / kTileSize, grid_x);
  out.rect_min_y = TruncThenClamp((vc - rf) / kTileSize, grid_y);
  out.rect_max_y = TruncThenClamp((vc + rf + (kTileSize - 1)) / kTileSize, grid_y);
  if ((out.rect_max_x - out.rect_min_x) * (out.rect_max_y - out.rect_min_y) == 0) return false;

  // Opacity, with gsplat's antialiasing compensation ρ = sqrt(max(0.005², det Σ2D / det(Σ2D +
  // 0.3·I))). det Σ2D is taken from the undilated entries (mathematically (a−.3)(c−.3) − b²).
  float opacity = cloud.opacities[i];
  if (options.antialiased) {
    const float det0 = cov00 * cov11 - cov01 * cov01;
    const float rho = std::sqrt(std::max(kMinCompensation * kMinCompensation, det0 / det));
    opacity = opacity * rho;
  }
  out.opacity = opacity;
  out.depth = tz;

  // 9. Colour from SH, seen along d = normalize(p − campos).
  const Vec3d campos_d = camera.position();
  const float campos[3] = {static_cast<float>(campos_d.x()), static_cast<float>(campos_d.y()),
                           static_cast<float>(campos_d.z())};
  float dir[3] = {p[0] - campos[0], p[1] - campos[1], p[2] - campos[2]};
  const float len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (float& d : dir) d = d / len;
  ShColour(cloud.sh_of(i), sh_degree, dir[0], dir[1], dir[2], out.rgb);
  return true;
}

}  // namespace

RenderOutput RenderReference(const GaussianCloud& cloud, const Camera& camera,
                             const RenderOptions& options) {
  RenderOutput out;
  const int width = std::max(camera.width, 0), height = std::max(camera.height, 0);
  out.Resize(width, height, options.depth);
  const int grid_x = (width + kTileSize - 1) / kTileSize, grid_y = (height + kTileSize - 1) / kTileSize;
  const int sh_degree =
      options.sh_degree < 0 ? cloud.sh_degree : std::min(options.sh_degree, cloud.sh_degree);

  // Per Gaussian.
  std::vector<Splat> splats;  // in ascending Gaussian index
  for (int i = 0; i < cloud.size(); ++i) {
    Splat splat;
    if (Preprocess(cloud, i, camera, options, sh_degree, grid_x, grid_y, splat)) {
      splats.push_back(splat);
    }
  }

  // Per tile: the splats whose rectangle contains it, front to back. They are appended in
  // ascending Gaussian index and stable-sorted by depth, so equal depths keep index order.
  std::vector<std::vector<int>> tile_lists(static_cast<size_t>(grid_x) * grid_y);
  for (int j = 0; j < static_cast<int>(splats.size()); ++j) {
    const Splat& sp = splats[j];
    for (int ty = sp.rect_min_y; ty < sp.rect_max_y; ++ty) {
      for (int tx = sp.rect_min_x; tx < sp.rect_max_x; ++tx) {
        tile_lists[static_cast<size_t>(ty) * grid_x + tx].push_back(j);
      }
    }
  }
  for (std::vector<int>& list : tile_lists) {
    std::stable_sort(list.begin(), list.end(),
                     [&splats](int l, int r) { return splats[l].depth < splats[r].depth; });
  }

  // Per pixel.
  const Vec3f& bg = options.background;
  for (int ty = 0; ty < grid_y; ++ty) {
    for (int tx = 0; tx < grid_x; ++tx) {
      const std::vector<int>& list = tile_lists[static_cast<size_t>(ty) * grid_x + tx];
      for (int y = ty * kTileSize; y < std::min((ty + 1) * kTileSize, height); ++y) {
        for (int x = tx * kTileSize; x < std::min((tx + 1) * kTileSize, width); ++x) {
          const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
          float T = 1.0f;
          float colour[3] = {0.0f, 0.0f, 0.0f};
          float depth = 0.0f;
          for (int j : list) {
            const Splat& sp = splats[j];
            const float dx = sp.u - px, dy = sp.v - py;
            const float power =
                -0.5f * (sp.conic_a * dx * dx + sp.conic_c * dy * dy) - sp.conic_b * dx * dy;
            if (power > 0.0f) continue;
            const float alpha = std::min(kMaxAlpha, sp.opacity * std::exp(power));
            if (alpha < kMinAlpha) continue;
            const float next_t = T * (1.0f - alpha);
            if (next_t < kMinTransmittance) break;  // this Gaussian is not blended, nor any after it
            for (int ch = 0; ch < 3; ++ch) colour[ch] = colour[ch] + sp.rgb[ch] * alpha * T;
            depth = depth + sp.depth * alpha * T;
            T = next_t;
          }
          const size_t pix = static_cast<size_t>(y) * width + x;
          for (int ch = 0; ch < 3; ++ch) out.rgb[3 * pix + ch] = colour[ch] + T * bg[ch];
          out.alpha[pix] = 1.0f - T;
          if (options.depth) out.depth[pix] = depth;
        }
      }
    }
  }
  return out;
}

}  // namespace gaia
