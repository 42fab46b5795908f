// File: delta_channels.h
//
// 8-bit channels of change from a reference value, the way GAUSSIANS_Q's dynamic channels and
// RIG's frames carry what the expression changed (docs/gaussian-buffers.md). One channel holds
// the changes Δ[0..D) of one attribute component over D items; it is coded with a per-frame step
// and a whole zero code, so that an unchanged value comes back exactly:
//
//   levels   lo = min(Δ, 0), hi = max(Δ, 0), step = (hi − lo)/254, zero = ⌈−lo/step⌉ (≤ 254)
//   code     c = round(Δ/step + zero) in 0..255;  Δ = (c − zero)·step
//
// and the codes are predicted over the items' UV neighbourhood (texel_prediction.h) into a byte
// plane of residuals. A channel whose Δ are all zero has step 0 and no plane.
//
//   DeltaLevels l = PutDeltaChannel(delta, above, codes, plane);     // encoder, l.step may be 0
//   GetDeltaChannel(l.step > 0 ? plane : nullptr, above, l, codes);  // decoder
//   const float d = DequantizeDelta(codes[i], l);
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gaia {

struct DeltaLevels {
  float step = 0;
  uint8_t zero = 0;
};

// The levels of changes in [lo, hi] (widened to hold 0); step 0 where both are 0.
DeltaLevels LevelsOf(float lo, float hi);

inline uint8_t QuantizeDelta(float delta, float inverse_step, float zero) {
  return static_cast<uint8_t>(std::min(255.0f, std::max(0.0f, delta * inverse_step + zero + 0.5f)));  // NaN → 0
}
inline float DequantizeDelta(uint8_t code, const DeltaLevels& levels) {
  return (static_cast<float>(code) - static_cast<float>(levels.zero)) * levels.step;
}

// The smallest and largest of v[0..count) with stride `period` (1 or 3) into lo[0..period),
// hi[0..period): lane j of 24 keeps the extremes of the values at j mod 24, so the loop vectorizes.
void PeriodicMinMax(const float* v, size_t count, int period, float* lo, float* hi);

// One channel's changes as codes (`codes`, resized to D, is scratch) predicted over `above` into
// plane[0..D); returns the levels. With step 0 (no change) the plane is not written.
DeltaLevels PutDeltaChannel(std::span<const float> delta, std::span<const int> above, std::vector<uint8_t>& codes,
                            uint8_t* plane);

// The D codes of one channel (`codes` resized to D): from its plane, or all `levels.zero` where
// `plane` is null (a channel with step 0).
void GetDeltaChannel(const uint8_t* plane, std::span<const int> above, const DeltaLevels& levels,
                     std::vector<uint8_t>& codes);

}  // namespace gaia
