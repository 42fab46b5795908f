// File: lift.h
//
// Lift (Eq. 7–9): a frame's template Gaussians G_T in canonical space, from the composed maps A
// (compose.h) and the pre-skinning vertices V_T (PosedHead::v_posed):
//
//   attributes  a_g = I(A, t_g) through the rig's bilinear taps (Eq. 7); scale (Eq. 8), rotation,
//               opacity and SH colour by the activations of core/attributes/activation.h
//   position    μ_T = I'(V_T) + γ_p·tanh(I(A_p, t_g))                                        (Eq. 9)
//
// Only the Gaussians whose taps read M (AvatarRig::expression_gaussians) are lifted again, and of
// those only the attribute groups δA changed; every other value is the identity's cached lift,
// the same function of the same raw values and so the same bits. Twin: LiftReference.
//
//   TemplateGaussians templ(*identity, rig);
//   Lift(rig, *identity, composed, k, posed.v_posed, skinning, pool, templ, cloud);   // then Skin
#pragma once

#include <cstdint>
#include <vector>

#include "core/attributes/activation.h"
#include "core/attributes/lifted_attributes.h"
#include "core/avatar/compose.h"
#include "core/avatar/identity.h"
#include "core/avatar/skinning_options.h"
#include "core/render/gaussian_cloud.h"
#include "core/uv/avatar_rig.h"
#include "core/util/math.h"
#include "core/util/parallel.h"

namespace gaia {

// One stream's template Gaussians, reused frame after frame.
struct TemplateGaussians {
  TemplateGaussians(const Identity& identity, const AvatarRig& rig);
  // Starting from a lift alone (a RIG client's: no maps to relift from).
  explicit TemplateGaussians(const LiftedAttributes& lift);

  std::vector<float> positions;  // [G, 3] μ_T
  LiftedAttributes lifted;       // [G] offset, s, q_T, o, SH: the identity's lift where A = Ā
  // [expression Gaussians] the groups of each that hold this frame's values rather than the
  // identity's (what the next frame must put back if δA leaves them alone there).
  std::vector<uint8_t> relifted;
};

// Lifts `templ` for this frame. Into `cloud` (the frame's Gaussians, which start with the
// identity's values) go, where they changed, the attributes skinning passes through unchanged:
// s and o, and SH unless `skinning` rotates it.
void Lift(const AvatarRig& rig, const Identity& identity, const ComposedMaps& composed, const ActivationConstants& k,
          const Points3f& v_t, const SkinningOptions& skinning, ThreadPool* pool, TemplateGaussians& templ,
          GaussianCloud& cloud);

// Eq. 9 at every Gaussian: μ_T = I'(V_T) + offset (the lifted γ_p·tanh(I(A_p, t))), into `positions`.
void TemplatePositions(const UvBindings& bindings, const Points3f& v_t, const std::vector<float>& offsets,
                       ThreadPool* pool, std::vector<float>& positions);

}  // namespace gaia
