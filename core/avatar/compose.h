// File: compose.h
//
// Compose: how a frame combines the identity's maps Ā with the expression branch's δA, under
// the generator's rules (core/attributes/composition.h).
//
//   ComposeMaps   GAIA's Eq. 6 on the raw maps, A = Ā + M ⊙ δA, where δA's position and scale
//                 channels count only in the mouth region (Sec. 3.4.1–3.4.2). Only the texels of
//                 M are composed: outside M, A = Ā, which the lift reads from the identity's maps
//                 as they are. Twin: ComposeMapsReference (avatar_reference.h).
//   ComposeAgora  AGORA's rules at every Gaussian: a = I(Ā), d = I(δA) through the rig's taps,
//                 each activated (Eq. 7–9's functions) and then combined (composition.h), so the
//                 result is already lifted — everything of Eq. 7–9 but the vertex term, which
//                 AGORA's skinning (SkinAgora, skin.h) takes on the posed mesh.
//
//   ComposeMaps(identity.generated->maps, delta, rig, pool, composed);   // then Lift (lift.h)
#pragma once

#include <cstdint>
#include <vector>

#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/attributes/lifted_attributes.h"
#include "core/uv/avatar_rig.h"
#include "core/util/parallel.h"

namespace gaia {

// A = Ā + M ⊙ δA on the texels of M, in the order of AvatarRig::mask_texels.
struct ComposedMaps {
  explicit ComposedMaps(const AvatarRig& rig);

  std::vector<float> values;    // [|M|, kAttrChannels], raw
  std::vector<uint8_t> groups;  // [|M|] the attribute groups (lifted_attributes.h) δA changed there
};

// `pool` may be null (single-threaded); `out` was made for `rig`.
void ComposeMaps(const AttributeMaps& mean, const AttributeMaps& delta, const AvatarRig& rig, ThreadPool* pool,
                 ComposedMaps& out);

inline constexpr float kAgoraDeformPositionScale = 0.1f;

// AGORA's rule at one Gaussian: a, d the 22 sampled raw channels of Ā and δA, into slot g of `out`.
void ComposeAgoraGaussian(const float* a, const float* d, const ActivationConstants& k, int g, LiftedAttributes& out);

// ComposeAgoraGaussian at every Gaussian of the rig.
void ComposeAgora(const AttributeMaps& mean, const AttributeMaps& delta, const AvatarRig& rig,
                  const ActivationConstants& k, ThreadPool* pool, LiftedAttributes& out);

}  // namespace gaia
