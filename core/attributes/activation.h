// File: activation.h
//
// From sampled raw attributes a to template-Gaussian attributes (GAIA Eq. 7–9). Constants are the
// paper's, which are GGHead's (flame-and-uv-gaussians.md §2.5):
//
//   position offset  γ_p·tanh(a_p), γ_p = 0.25                                          (Eq. 9)
//   scale            s = exp(−s_max − softplus(−(a_s − s_init) − s_max)),
//                    s_max = 3, s_init = 5, i.e. exp(−3 − softplus(2 − a_s)) ∈ (0, e⁻³]   (Eq. 8)
//                    (GGHead: max_scale −3, scale_offset −5 — the same function; AGORA uses
//                    s_init = 3.5)
//   rotation         r = 2π·tanh(a_q) (axis-angle), θ = ‖r‖, q = (cos θ/2, r·sin(θ/2)/θ) (w,x,y,z);
//                    optionally GGHead's permutation (w,x,y,z) → (z,w,x,y) for its checkpoints
//   opacity          o = sigmoid(a_o)·(1 + 2·0.001) − 0.001, clamped to [0, 1] for the renderer
//                    (outside [0, 1] it only reaches −0.001, which the α ≥ 1/255 test skips
//                    anyway, or 1.001, which the 0.99 α cap absorbs except on faint tails)
//   colour (all 12)  k = (tanh(a_c)·(1 + 2·0.001) − 0.001)·0.5/C0, so rgb = C0·k0 + 0.5 ∈ [0, 1]
//
// Inverse* give the raw value that activates to a wanted attribute (the procedural generator
// paints in attribute space and stores raw maps).
#pragma once

#include "core/render/sh.h"
#include "core/util/math.h"

namespace gaia {

struct ActivationConstants {
  float position_range = 0.25f;   // γ_p
  float scale_max = 3.0f;         // s_max
  float scale_init = 5.0f;        // s_init
  float rotation_range = static_cast<float>(2.0 * kPi);
  float opacity_overshoot = 0.001f;
  float color_overshoot = 0.001f;
  bool gghead_quaternion_permutation = false;
};


float Softplus(float x);
Vec3f ActivatePositionOffset(const float* a, const ActivationConstants& k);
Vec3f ActivateScale(const float* a, const ActivationConstants& k);
Eigen::Vector4f ActivateRotation(const float* a, const ActivationConstants& k);  // unit (w,x,y,z)
float ActivateOpacity(float a, const ActivationConstants& k);
// Colour channels [first, first + count) of the 12 (a and sh12 both indexed from channel 0).
void ActivateColor(const float* a, float* sh12, int first, int count, const ActivationConstants& k);
inline void ActivateColor(const float* a, float* sh12, const ActivationConstants& k) { ActivateColor(a, sh12, 0, 12, k); }

// Inverses (arguments are clamped into the activation's open range first).
float InversePositionOffset(float offset, const ActivationConstants& k);
float InverseScale(float scale, const ActivationConstants& k);
Vec3f InverseRotation(const Eigen::Quaternionf& q, const ActivationConstants& k);
float InverseOpacity(float opacity, const ActivationConstants& k);
float InverseColorDc(float rgb, const ActivationConstants& k);    // k0 for rgb = C0·k0 + 0.5
float InverseColorCoefficient(float sh, const ActivationConstants& k);

}  // namespace gaia
