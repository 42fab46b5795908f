// File: polar_rotation.h
//
// The rotation factor R of the polar decomposition M = R·S: the rotation nearest to M, which is
// how a blended skinning matrix Σ_j w_j R_j (not itself orthonormal where joints disagree) turns
// a Gaussian's orientation (Eq. 10). Newton's iteration X ← (X + X⁻ᵀ)/2 (Higham 1986) converges
// quadratically from any nonsingular M; blends of rigid transforms need 3–5 steps.
#pragma once

#include "core/util/math.h"

namespace gaia {

// `fallback` is returned when M is (nearly) singular, e.g. a 50/50 blend of opposite rotations.
inline Mat3f PolarRotation(const Mat3f& m, const Mat3f& fallback) {
  if (!(std::abs(m.determinant()) > 1e-6f)) return fallback;
  Mat3f x = m;
  for (int it = 0; it < 12; ++it) {
    const Mat3f next = 0.5f * (x + x.inverse().transpose());
    const float change = (next - x).cwiseAbs().maxCoeff();
    x = next;
    if (change < 1e-7f) break;
  }
  return x;
}

}  // namespace gaia
