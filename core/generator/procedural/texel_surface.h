// File: texel_surface.h
//
// TexelSurface: the head surface under every bound texel of a UV map, for a given set of vertex
// positions — position, unit normal (interpolated area-weighted vertex normals), the unit
// tangent along +u, and the surface distance between neighbouring texels along u and v
// (|∂p/∂u|/T, |∂p/∂v|/T from the face's UV Jacobian). The procedural painter sizes and orients
// Gaussians from it.
#pragma once

#include <optional>
#include <vector>

#include "core/head/head_model.h"
#include "core/uv/uv_bindings.h"
#include "core/util/math.h"

namespace gaia {

struct TexelSurface {
  std::vector<Vec3f> position, normal, tangent;  // [G]
  std::vector<Vec2f> spacing;                     // [G] (along u, along v), model units
};

// Per-face UV Jacobian ∂p/∂(u, v) (3×2) of the mesh with vertex positions `v`.
Eigen::Matrix<float, 3, 2> FaceUvJacobian(const HeadModel& head, const Points3f& v, int face);

TexelSurface ComputeTexelSurface(const HeadModel& head, const UvBindings& bindings, const Points3f& v);

// One texel's spacing (TexelSurface::spacing) on the mesh with vertex positions `v`.
Vec2f TexelSpacing(const HeadModel& head, const UvBindings& bindings, const Points3f& v, int g);

// (tangent along +u, bitangent, normal ∝ ∂p/∂u × ∂p/∂v) of a triangle with UV Jacobian `j`;
// none where it is degenerate.
std::optional<Mat3f> TriangleFrame(const Eigen::Matrix<float, 3, 2>& j);

// The normal and tangent of the texels `which` [G] replaced by their triangle's own (the normal
// on the side of the interpolated one): where a fold makes the interpolated normals lean, as on
// the folded lid skin (shut_lids.h), its Gaussians still lie in the surface.
void UseTriangleFrames(const HeadModel& head, const UvBindings& bindings, const Points3f& v,
                       const std::vector<bool>& which, TexelSurface& surface);

}  // namespace gaia
