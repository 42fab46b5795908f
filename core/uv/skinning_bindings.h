// File: skinning_bindings.h
//
// BindSkinning: each Gaussian's skinning data (Eq. 10) from its binding — the blend weights
// W_g = Σ_k b_k·W[v_k], whether W_g is a single joint (to 1e-6), the binding's nearest vertex
// (Table 2's ablation) and the eyelid blendshapes interpolated at it. BuildAvatarRig calls it on
// the server; a RIG client (core/rig) on the bindings it was sent, so both get the same bits.
#pragma once

#include "core/head/head_model.h"
#include "core/uv/avatar_rig.h"

namespace gaia {

// Fills rig.blend_weights, single_joint, nearest_vertex and eyelids from rig.bindings and `head`.
void BindSkinning(const HeadModel& head, AvatarRig& rig);

}  // namespace gaia
