#include "core/encode/delta_channels.h"

#include <cmath>

#include "core/encode/texel_prediction.h"

namespace gaia {

DeltaLevels LevelsOf(float lo, float hi) {
  lo = std::min(lo, 0.0f);
  hi = std::max(hi, 0.0f);
  if (!(hi > lo)) return {};
  const float step = (hi - lo) / 254;
  return {step, static_cast<uint8_t>(std::min(254.0f, std::ceil(-lo / step)))};
}

void PeriodicMinMax(const float* v, size_t count, int period, float* lo, float* hi) {
  constexpr size_t kLanes = 24;
  const size_t phases = static_cast<size_t>(period);
  for (size_t a = 0; a < phases; ++a) lo[a] = hi[a] = a < count ? v[a] : 0.0f;
  if (count < kLanes) {
    for (size_t i = 0; i < count; ++i) {
      lo[i % phases] = std::min(lo[i % phases], v[i]);
      hi[i % phases] = std::max(hi[i % phases], v[i]);
    }
    return;
  }
  float lane_lo[kLanes], lane_hi[kLanes];
  for (size_t j = 0; j < kLanes; ++j) lane_lo[j] = lane_hi[j] = v[j];
  const size_t blocks = count / kLanes * kLanes;
  for (size_t i = 0; i < blocks; i += kLanes) {
    for (size_t j = 0; j < kLanes; ++j) {
      lane_lo[j] = v[i + j] < lane_lo[j] ? v[i + j] : lane_lo[j];
      lane_hi[j] = lane_hi[j] < v[i + j] ? v[i + j] : lane_hi[j];
    }
  }
  // The tail as the last whole block (values seen twice change no extreme).
  for (size_t j = 0; j < kLanes; ++j) {
    const float x = v[count - kLanes + j];
    const size_t lane = (count - kLanes + j) % kLanes;
    lane_lo[lane] = std::min(lane_lo[lane], x);
    lane_hi[lane] = std::max(lane_hi[lane], x);
  }
  for (size_t j = 0; j < kLanes; ++j) {
    lo[j % phases] = std::min(lo[j % phases], lane_lo[j]);
    hi[j % phases] = std::max(hi[j % phases], lane_hi[j]);
  }
}

DeltaLevels PutDeltaChannel(std::span<const float> delta, std::span<const int> above, std::vector<uint8_t>& codes,
                            uint8_t* plane) {
  const size_t d = delta.size();
  float lo, hi;
  PeriodicMinMax(delta.data(), d, 1, &lo, &hi);
  const DeltaLevels levels = LevelsOf(lo, hi);
  if (!(levels.step > 0)) return levels;
  codes.resize(d);
  const float inverse_step = 1.0f / levels.step;
  const float zero = levels.zero;
  for (size_t i = 0; i < d; ++i) codes[i] = QuantizeDelta(delta[i], inverse_step, zero);
  PredictResiduals(codes, above, std::span<uint8_t>(plane, d));
  return levels;
}

void GetDeltaChannel(const uint8_t* plane, std::span<const int> above, const DeltaLevels& levels,
                     std::vector<uint8_t>& codes) {
  codes.resize(above.size());
  if (plane == nullptr) {
    std::fill(codes.begin(), codes.end(), levels.zero);
    return;
  }
  ReconstructFromResiduals(std::span<const uint8_t>(plane, above.size()), above, codes);
}

}  // namespace gaia
