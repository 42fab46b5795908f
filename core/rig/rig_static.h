// File: rig_static.h
//
// RIG's static part (docs/gaussian-buffers.md, "RIG"): everything a client needs to animate an
// identity itself, sent once per stream. Each RIG frame then carries only the FLAME parameters and
// the expression's change to the lift of the D dynamic Gaussians (rig_frame.h); RigAnimator
// (rig_animator.h) turns the two into the server's Gaussians.
//
//   head      T + B_S(β): the identity's template, which a frame poses (Eq. 2–3) through the
//             streamed ψ bases B_E, the pose correctives P, the joint regressor J, the parents,
//             the LBS weights W and the eyelid blendshapes
//   bindings  each Gaussian's texel on the T×T grid, triangle vertices and barycentrics (Eq. 9, 10)
//   lift      the identity's lifted canonical Gaussians (Ā through Eq. 7–9): offsets, scales,
//             template rotations q_T, opacities, SH of degree 1 in canonical axes
//   dynamic   the D Gaussians whose lift an expression can change (those reading M; all of them
//             under AGORA's composition)
//   camera    the stream's camera and background, so a client can draw what the server would
//
//   std::string s = EncodeRigStatic(source);
//   ASSIGN_OR_RETURN(std::shared_ptr<const RigStatic> part, DecodeRigStatic(s));
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/attributes/composition.h"
#include "core/attributes/lifted_attributes.h"
#include "core/head/head_model.h"
#include "core/render/camera.h"
#include "core/uv/avatar_rig.h"

namespace gaia {

// What the server encodes a stream's static part from.
struct RigSource {
  const HeadModel* head = nullptr;          // the model (with its β bases)
  std::span<const float> beta;              // the identity's β
  const AvatarRig* rig = nullptr;           // bindings (Gaussians on the sample grid)
  const LiftedAttributes* lifted = nullptr; // the identity's lift
  std::span<const int> dynamic_index;       // [D] increasing
  int expr_dim = 0;                         // E: the stream's ψ components (≤ head->n_expr)
  Composition composition = Composition::kGaiaEq6;
  Camera camera;
  Vec3f background = Vec3f::Ones();
};

std::string EncodeRigStatic(const RigSource& source);

// A decoded static part, ready to animate.
struct RigStatic {
  std::shared_ptr<const HeadModel> head;  // v_template = T + B_S(β), n_shape = 0, n_expr = E
  std::shared_ptr<const AvatarRig> rig;   // bindings and skinning data (no maps, masks or taps)
  LiftedAttributes identity;              // [N] the identity's lift
  std::vector<int> dynamic_index;         // [D]
  std::vector<int> dynamic_above;         // [D] ItemsAbove over the dynamic Gaussians' texels
  Composition composition = Composition::kGaiaEq6;
  Camera camera;
  Vec3f background = Vec3f::Ones();

  int size() const { return identity.size(); }
  int expr_dim() const { return head->n_expr; }
};

// INVALID_ARGUMENT "RIG static: <what>" for malformed bytes: a wrong magic or version, sizes that
// disagree with the counts, non-finite values, a bad parent chain, binding vertices ≥ V, texels or
// dynamic indices not increasing, non-unit template rotations, an invalid camera.
absl::StatusOr<std::shared_ptr<const RigStatic>> DecodeRigStatic(std::string_view bytes);

}  // namespace gaia
