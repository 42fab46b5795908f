// File: uv_displacement.h
//
// AGORA's identity condition (flame-and-uv-gaussians.md §3, DGGHEAD get_uv_displacement_map):
// the UV position map of the shaped, expression-free head minus the template's, on the head's
// own UV bindings at the generator's resolution T:
//
//   D(β)[t] = P(T + B_S·β)[t] − P(T)[t],   P(V)[t] = Σ_k b_k(t)·V[v_k(t)]  at bound texels t, 0 elsewhere
//
// in float32 as AGORA computes it (zero pose and expression: its LBS is then the identity). β is
// zero-padded / truncated to the basis' component count. The map is [T, T, 3] HWC, row i ↔ v.
//
//   ASSIGN_OR_RETURN(UvDisplacement d, UvDisplacement::FromHead(head, *rig.map_bindings));
//   std::vector<float> map = d.Compute(beta);
#pragma once

#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/head/head_model.h"
#include "core/uv/uv_bindings.h"
#include "core/util/math.h"

namespace gaia {

class UvDisplacement {
 public:
  // texel [G] (i·T + j), vertices [G] (indices into v_template), bary [G]; shape_basis
  // [n_shape, V·3] (component-major, HeadModel::shapedirs' first rows).
  static absl::StatusOr<UvDisplacement> Create(int resolution, std::vector<int> texel,
                                               std::vector<Eigen::Vector3i> vertices, std::vector<Vec3f> bary,
                                               Points3f v_template, MatXfR shape_basis);
  // The head's β basis (shapedirs rows 0..n_shape−1) on `bindings`.
  static absl::StatusOr<UvDisplacement> FromHead(const HeadModel& head, const UvBindings& bindings);

  int resolution() const { return resolution_; }
  int n_shape() const { return static_cast<int>(shape_basis_.rows()); }
  std::vector<float> Compute(std::span<const float> beta) const;  // D(β), [T, T, 3]

 private:
  int resolution_ = 0;
  std::vector<int> texel_;
  std::vector<Eigen::Vector3i> vertices_;
  std::vector<Vec3f> bary_;
  Points3f v_template_;
  MatXfR shape_basis_;
};

}  // namespace gaia
