// File: render_constants.h
//
// The constants of the 3DGS forward pass (splatting.md §1, Inria's forward.cu; gsplat's for the
// antialiased mode), in one place for both renderers: the plain reference (render_reference.cc)
// and the fast one (internal/), so that the two cannot drift apart.
#pragma once

namespace gaia {

inline constexpr int kTileSize = 16;               // BLOCK_X = BLOCK_Y, pixels
inline constexpr float kNearCull = 0.2f;           // p_view.z ≤ 0.2 is culled
inline constexpr float kFovClamp = 1.3f;           // x/z, y/z clamped to ±1.3·tan(fov/2), inside J only
inline constexpr float kDilation = 0.3f;           // low-pass filter added to the diagonal of Σ2D
inline constexpr float kRadiusSigmas = 3.0f;       // radius = ⌈3·sqrt(λ_max)⌉
inline constexpr float kMinDiscriminant = 0.1f;    // λ_max = mid + sqrt(max(0.1, mid² − det))
inline constexpr float kMinCompensation = 0.005f;  // gsplat MIN_COMPENSATION (antialiased mode)
inline constexpr float kMaxAlpha = 0.99f;          // α = min(0.99, o·e^power)
inline constexpr float kMinAlpha = 1.0f / 255.0f;  // α below this is skipped
// ln(1/255): α = exp(power + ln o) ≥ 1/255 ⇔ power + ln o ≥ kLogMinAlpha.
inline constexpr float kLogMinAlpha = -5.541263545158426f;
inline constexpr float kMinTransmittance = 1e-4f;  // stop before the Gaussian that takes T below it

}  // namespace gaia
