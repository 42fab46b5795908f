// File: uv_bindings.h
//
// UvBindings: the head's UV layout rasterized at resolution T into texel → (face, barycentric
// weights) bindings. Every valid texel is one template Gaussian (GAIA Sec. 3.3.1), in texel order.
//
// Conventions (GGHead's, flame-and-uv-gaussians.md §2.4):
//   - texel (i, j) of a T×T map has its centre at uv = ((j + 0.5)/T, (i + 0.5)/T): row i ↔ v,
//     with v taken from the model as it is (v up), so a map drawn as an image is upside down;
//   - a texel is valid when its centre lies inside a UV triangle of positive area; the inside
//     test is inclusive (barycentrics ≥ −1e-9, then clamped to ≥ 0 and renormalized), and where
//     triangles overlap the lowest-index triangle wins.
// GGHead additionally resamples a validity map on a separate n×n grid; here the sample grid is
// the map's own texel grid, so bilinear sampling of a T×T map at a binding reads one texel.
//
//   UvBindings b = RasterizeUvBindings(head, 256);   // ~58K Gaussians on the procedural head
//   Vec3f p = InterpolateVertices(b, i, head.v_template);
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "core/head/head_model.h"
#include "core/util/math.h"

namespace gaia {

inline constexpr int kMinUvResolution = 4;
inline constexpr int kMaxUvResolution = 2048;

struct UvBindings {
  int resolution = 0;                       // T
  std::vector<int> texel;                   // [G] i·T + j, increasing
  std::vector<int> face;                    // [G] triangle index into HeadModel::faces
  std::vector<Eigen::Vector3i> vertices;    // [G] the triangle's vertex indices (into v_template)
  std::vector<Vec3f> bary;                  // [G] barycentric weights, ≥ 0, summing to 1
  std::vector<int> gaussian_of_texel;       // [T·T] Gaussian index, −1 for invalid texels

  int size() const { return static_cast<int>(texel.size()); }
  // Centre of Gaussian g's texel in UV space.
  Vec2f uv(int g) const {
    const int i = texel[g] / resolution, j = texel[g] % resolution;
    return Vec2f((j + 0.5f) / resolution, (i + 0.5f) / resolution);
  }
};

// Rasterizes `model.uv`/`model.uv_faces` at T×T (T in [kMinUvResolution, kMaxUvResolution];
// INVALID_ARGUMENT otherwise, or when no texel is covered).
absl::StatusOr<UvBindings> RasterizeUvBindings(const HeadModel& model, int resolution);

// I'(V): vertex positions interpolated at Gaussian g through its barycentric binding (Eq. 9).
inline Vec3f InterpolateVertices(const UvBindings& b, int g, const Points3f& v) {
  const Eigen::Vector3i& f = b.vertices[g];
  const Vec3f& w = b.bary[g];
  return w[0] * v.row(f[0]).transpose() + w[1] * v.row(f[1]).transpose() +
         w[2] * v.row(f[2]).transpose();
}

}  // namespace gaia
