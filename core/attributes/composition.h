// File: composition.h
//
// How a frame combines Ā and δA into Gaussians, chosen by the generator (Generator::composition;
// the neural generator reads its weight file's `composition` metadata) and carried out by the
// avatar's compose unit (core/avatar/compose.h):
//
//   kGaiaEq6  GAIA: A = Ā + M ⊙ δA on raw values inside the rig's face mask (Eq. 6), then lift
//             (Eq. 7–9) and skin every Gaussian (Eq. 10)
//   kAgora    AGORA's DGGHEAD (_apply_gaussian_attribute_activation; flame-and-uv-gaussians.md §3),
//             on a = I(Ā), d = I(δA) sampled at every Gaussian (δA is written at every texel):
//               offset = γ_p·tanh(a_p) + 0.1·γ_p·tanh(d_p)
//               s      = S(a_s)·S(d_s)                  (the sum of the two log-scales)
//               q      = normalize(q(a_r) ⊗ q(d_r))     (AGORA quat_mult(q_d, q_a), Hamilton q_a ⊗ q_d)
//               o      = O(a_o + d_o)                   (raw sum, then the opacity activation)
//               SH     = C(a_c)                         (colour residual unused)
//             with Eq. 7–9's S, q, O, C under the weights' constants (AGORA: s_init 3.5, axis-angle
//             cap π, no permutation). Positions lie on the posed mesh, μ = I'(V_posed) + R₀·offset,
//             orientations turn only with the global rotation R₀ (AGORA zeroes the global pose
//             and moves its camera instead, which is this rigid turn of the whole head).
#pragma once

namespace gaia {

enum class Composition { kGaiaEq6, kAgora };

}  // namespace gaia
