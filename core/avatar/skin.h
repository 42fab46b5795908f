// File: skin.h
//
// Skin (Eq. 10): the generalized skinning function S(G_T, J, θ, W_g) moves every template
// Gaussian (lift.h) with the blended transform of its binding:
//
//   T_g = Σ_k b_k·T_v[v_k]   (= Σ_j W_gj·A_j with W_g = Σ_k b_k·W[v_k], by linearity; the binding's
//                            nearest vertex's T_v for Table 2's ablation)
//   μ   = T_g·[μ_T; 1] + e_l·I'(l_eyelid) + e_r·I'(r_eyelid) + t   (eyelids and translation after
//                            skinning, as the head model does)
//   q   = polar(T_g[:3,:3]) ⊗ q_T   (R_j itself where W_g is one joint); s unchanged
//   SH  band 1 turned by the same rotation (SkinningOptions::rotate_sh)
//
// SkinAgora is AGORA's variant (composition.h, kAgora) for Gaussians composed by ComposeAgora:
// μ = I'(V_posed) + R₀·offset and q = q(R₀) ⊗ q, R₀ the global rotation. Twin: SkinReference.
//
//   Skin(rig, templ, posed, frame, options, pool, cloud);
#pragma once

#include "core/attributes/lifted_attributes.h"
#include "core/avatar/lift.h"
#include "core/avatar/skinning_options.h"
#include "core/head/flame_params.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "core/uv/avatar_rig.h"
#include "core/util/parallel.h"

namespace gaia {

// Writes μ, q and, with options.rotate_sh, SH of every Gaussian of `cloud` (s and o come from the
// lift). `frame` gives the eyelids and the translation.
void Skin(const AvatarRig& rig, const TemplateGaussians& templ, const PosedHead& posed, const FlameParams& frame,
          const SkinningOptions& options, ThreadPool* pool, GaussianCloud& cloud);

// Writes every attribute of every Gaussian of `cloud` from the composed `lifted`.
void SkinAgora(const AvatarRig& rig, const LiftedAttributes& lifted, const PosedHead& posed,
               const SkinningOptions& options, ThreadPool* pool, GaussianCloud& cloud);

}  // namespace gaia
