#include "core/generator/neural/fully_connected.h"

#include <cmath>

#include "core/util/status_macros.h"

namespace gaia {

void FullyConnected::Apply(const float* x, float* y) const {
  for (int o = 0; o < out; ++o) {
    const float* row = weight.data() + static_cast<size_t>(o) * in;
    float acc = 0.0f;
    for (int i = 0; i < in; ++i) acc += x[i] * (row[i] * weight_gain);
    float v = acc + bias[o] * bias_gain;
    if (lrelu) v = (v >= 0.0f ? v : v * kLreluSlope) * kLreluGain;
    y[o] = v;
  }
}

absl::StatusOr<FullyConnected> LoadFullyConnected(const Safetensors& st, const std::string& prefix, int in, int out,
                                                  float lr_multiplier, bool lrelu) {
  FullyConnected fc;
  ASSIGN_OR_RETURN(const SafetensorsTensor* w, st.Get(prefix + ".weight"));
  if (w->shape.size() != 2) {
    return absl::InvalidArgumentError("safetensors: tensor '" + prefix + ".weight' must be 2-D [out, in]");
  }
  fc.out = out < 0 ? static_cast<int>(w->shape[0]) : out;
  fc.in = in < 0 ? static_cast<int>(w->shape[1]) : in;
  ASSIGN_OR_RETURN(fc.weight, st.ReadFloats(prefix + ".weight", {fc.out, fc.in}));
  ASSIGN_OR_RETURN(fc.bias, st.ReadFloats(prefix + ".bias", {fc.out}));
  fc.weight_gain = lr_multiplier / std::sqrt(static_cast<float>(fc.in));
  fc.bias_gain = lr_multiplier;
  fc.lrelu = lrelu;
  return fc;
}

void Normalize2ndMoment(std::span<float> x) {
  double sum = 0.0;
  for (float v : x) sum += static_cast<double>(v) * v;
  const float scale = 1.0f / std::sqrt(static_cast<float>(sum / x.size()) + 1e-8f);
  for (float& v : x) v *= scale;
}

}  // namespace gaia
