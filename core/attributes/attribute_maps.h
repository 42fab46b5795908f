// File: attribute_maps.h
//
// AttributeMaps A_*: the UV maps of Gaussian attributes (GAIA Sec. 3.2.1), one layout shared by
// every generator. It is GGHead's 22-channel order (flame-and-uv-gaussians.md §2.3), so GGHead-
// and AGORA-style networks write it as they are:
//
//   channels  0–2   A_p  position offset, pre-tanh                      (Eq. 9)
//             3–5   A_s  scale, pre-activation                           (Eq. 8)
//             6–8   A_q  rotation, axis-angle, pre-activation
//             9–20  A_c  SH degree-1 colour, coefficient-major [k0 rgb][k1 rgb][k2 rgb][k3 rgb]
//             21    A_o  opacity logit
//
// Storage is texel-major (T×T×22, row i ↔ v as in uv_bindings.h): all channels of a texel are
// contiguous, which is what per-Gaussian sampling reads. Activations: activation.h.
#pragma once

#include <vector>

namespace gaia {

inline constexpr int kAttrPosition = 0;
inline constexpr int kAttrScale = 3;
inline constexpr int kAttrRotation = 6;
inline constexpr int kAttrColor = 9;
inline constexpr int kAttrColorChannels = 12;
inline constexpr int kAttrOpacity = 21;
inline constexpr int kAttrChannels = 22;

struct AttributeMaps {
  AttributeMaps() = default;
  explicit AttributeMaps(int t) : resolution(t), values(static_cast<size_t>(t) * t * kAttrChannels, 0.0f) {}

  float* texel(int index) { return values.data() + static_cast<size_t>(index) * kAttrChannels; }
  const float* texel(int index) const { return values.data() + static_cast<size_t>(index) * kAttrChannels; }

  int resolution = 0;
  std::vector<float> values;  // [T, T, kAttrChannels]
};

}  // namespace gaia
