// File: avatar_reference.h
//
// The plain reference path of one avatar frame (slow, double precision where it matters, no
// caches), for tests of the fast Avatar:
//
//   ComposeMapsReference   A = Ā + M ⊙ δA, position/scale channels of δA only in the mouth (Eq. 6)
//   LiftReference          template Gaussians G_T from A and V_T (Eq. 7–9), canonical space
//   SkinReference          G = S(G_T, J, θ, W_g) (Eq. 10): W_g = Σ_k b_k W[v_k] (or the nearest
//                          vertex's), T_g = Σ_j W_gj A_j; μ = T_g·[μ_T; 1] + eyelids + t;
//                          q = polar(T_g[:3,:3]) ⊗ q_T; s unchanged; SH band 1 rotated (option)
#pragma once

#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/avatar/skinning_options.h"
#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "core/uv/uv_bindings.h"
#include "core/uv/uv_masks.h"

namespace gaia {

AttributeMaps ComposeMapsReference(const AttributeMaps& mean, const AttributeMaps& delta,
                                   const UvMasks& masks);

// Samples `maps` at each binding's texel centre (SampleBilinearReference), SH degree 1.
GaussianCloud LiftReference(const AttributeMaps& maps, const UvBindings& bindings,
                            const Points3f& v_t, const ActivationConstants& k);

GaussianCloud SkinReference(const GaussianCloud& templ, const HeadModel& head,
                            const UvBindings& bindings, const PosedHead& posed,
                            const FlameParams& params, const SkinningOptions& options);

// The rotation factor R of the polar decomposition M = R·S (nearest rotation), by SVD.
Mat3d PolarRotationReference(const Mat3d& m);

}  // namespace gaia
