// File: fully_connected.h
//
// StyleGAN2's equalized-learning-rate FullyConnectedLayer (stylegan2.md §1.1) and
// normalize_2nd_moment:
//
//   y = x · (W · m/√in)ᵀ + b · m,   then lrelu(y)·√2 when activated         (m: lr multiplier)
//   normalize_2nd_moment(x) = x · rsqrt(mean(x²) + 1e-8)
//
//   ASSIGN_OR_RETURN(FullyConnected fc, LoadFullyConnected(st, "mapping.fc0", 1024, 512, 0.01f, true));
//   fc.Apply(x, y);   // x [in], y [out]
#pragma once

#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/io/safetensors.h"

namespace gaia {

inline constexpr float kLreluSlope = 0.2f;
inline constexpr float kLreluGain = 1.41421356237309504880f;  // √2

struct FullyConnected {
  int in = 0, out = 0;
  std::vector<float> weight;  // [out, in]
  std::vector<float> bias;    // [out]
  float weight_gain = 1.0f;   // m/√in
  float bias_gain = 1.0f;     // m
  bool lrelu = false;

  void Apply(const float* x, float* y) const;  // x [in], y [out]
};

// Reads `prefix.weight` [out, in] and `prefix.bias` [out]; in < 0 / out < 0 take the stored
// extents. Errors name the tensor.
absl::StatusOr<FullyConnected> LoadFullyConnected(const Safetensors& st, const std::string& prefix, int in, int out,
                                                  float lr_multiplier, bool lrelu);

void Normalize2ndMoment(std::span<float> x);

}  // namespace gaia
