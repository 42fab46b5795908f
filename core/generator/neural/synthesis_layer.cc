#include "core/generator/neural/synthesis_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/generator/neural/upfirdn.h"
#include "core/util/parallel.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

float ConvClamp(float v, const std::optional<float>& c) { return c ? std::clamp(v, -*c, *c) : v; }

absl::Status CheckResampleFilter(const Safetensors& st, const std::string& prefix) {
  const std::string name = prefix + ".resample_filter";
  if (!st.Has(name)) return absl::OkStatus();
  ASSIGN_OR_RETURN(std::vector<float> f, st.ReadFloats(name, {4, 4}));
  if (!IsStandardResampleFilter(f)) {
    return absl::InvalidArgumentError("safetensors: tensor '" + name + "' is not the [1,3,3,1] filter this runtime implements");
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<SynthesisLayer> SynthesisLayer::Load(const Safetensors& st, const std::string& prefix, int cin, int res,
                                                    int up, std::optional<float> conv_clamp, int condition_channels) {
  SynthesisLayer l;
  l.cin_ = cin;
  l.cc_ = condition_channels;
  l.res_ = res;
  l.up_ = up;
  l.conv_clamp_ = conv_clamp;
  ASSIGN_OR_RETURN(l.affine_, LoadFullyConnected(st, prefix + ".affine", -1, cin + condition_channels, 1.0f, false));
  ASSIGN_OR_RETURN(const SafetensorsTensor* w, st.Get(prefix + ".weight"));
  l.cout_ = w->shape.empty() ? 0 : static_cast<int>(w->shape[0]);
  ASSIGN_OR_RETURN(l.weight_, st.ReadFloats(prefix + ".weight", {l.cout_, cin + condition_channels, 3, 3}));
  ASSIGN_OR_RETURN(l.bias_, st.ReadFloats(prefix + ".bias", {l.cout_}));
  if (st.Has(prefix + ".noise_strength")) {
    ASSIGN_OR_RETURN(std::vector<float> strength, st.ReadFloats(prefix + ".noise_strength", {}));
    ASSIGN_OR_RETURN(l.noise_, st.ReadFloats(prefix + ".noise_const", {res, res}));
    for (float& v : l.noise_) v *= strength[0];
  }
  RETURN_IF_ERROR(CheckResampleFilter(st, prefix));
  return l;
}

ConvShape SynthesisLayer::conv_shape() const {
  return {up_ == 1 ? ConvKind::kConv3x3 : ConvKind::kDeconv3x3Stride2, cin_ + cc_, cout_, res_ / up_, res_ / up_};
}

ModulatedLayerState SynthesisLayer::NewState(const ConvBackend& backend) const {
  ModulatedLayerState s;
  s.styles.resize(cin_ + cc_);
  s.weight.resize(weight_.size());
  s.conv = backend.NewExecutor(conv_shape());
  return s;
}

void SynthesisLayer::Modulate(const float* w, ModulatedLayerState& state) const {
  affine_.Apply(w, state.styles.data());
  const size_t per_out = static_cast<size_t>(cin_ + cc_) * 9;
  for (int o = 0; o < cout_; ++o) {
    const float* src = weight_.data() + o * per_out;
    float* dst = state.weight.data() + o * per_out;
    double sum = 0.0;
    for (size_t k = 0; k < per_out; ++k) {
      dst[k] = src[k] * state.styles[k / 9];
      sum += static_cast<double>(dst[k]) * dst[k];
    }
    const float d = 1.0f / std::sqrt(static_cast<float>(sum) + 1e-8f);
    for (size_t k = 0; k < per_out; ++k) dst[k] *= d;
  }
}

void SynthesisLayer::Forward(const float* w, const float* x, ModulatedLayerState& state, float* deconv, float* fir_tmp,
                             float* out, ThreadPool* pool, const float* condition, float* concat) const {
  Modulate(w, state);
  if (cc_ > 0) {  // [x | Ĉ_r] per input texel
    const int n = (res_ / up_) * (res_ / up_);
    const int ct = cin_ + cc_;
    ForChunks(pool, n, 1024, [&](int begin, int end) {
      for (int p = begin; p < end; ++p) {
        std::copy_n(x + static_cast<size_t>(p) * cin_, cin_, concat + static_cast<size_t>(p) * ct);
        std::copy_n(condition + static_cast<size_t>(p) * cc_, cc_, concat + static_cast<size_t>(p) * ct + cin_);
      }
    });
    x = concat;
  }
  if (up_ == 1) {
    state.conv->Run(x, state.weight.data(), out, pool);
  } else {
    state.conv->Run(x, state.weight.data(), deconv, pool);
    FirAfterDeconv(deconv, res_ / 2, res_ / 2, cout_, fir_tmp, out, pool);
  }
  Epilogue(out, pool);
}

void SynthesisLayer::Epilogue(float* y, ThreadPool* pool) const {
  // The clamp bound is hoisted (±inf when unset) so the channel loop vectorizes.
  const float c = conv_clamp_ ? *conv_clamp_ : std::numeric_limits<float>::infinity();
  ForChunks(pool, res_ * res_, 1024, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const float noise = noise_.empty() ? 0.0f : noise_[p];
      float* v = y + static_cast<size_t>(p) * cout_;
      for (int o = 0; o < cout_; ++o) {
        float t = (v[o] + noise) + bias_[o];
        t = (t >= 0.0f ? t : t * kLreluSlope) * kLreluGain;
        v[o] = std::min(std::max(t, -c), c);
      }
    }
  });
}

absl::StatusOr<ToRgbLayer> ToRgbLayer::Load(const Safetensors& st, const std::string& prefix, int cin,
                                            std::optional<float> conv_clamp) {
  ToRgbLayer l;
  l.cin_ = cin;
  l.conv_clamp_ = conv_clamp;
  ASSIGN_OR_RETURN(l.affine_, LoadFullyConnected(st, prefix + ".affine", -1, cin, 1.0f, false));
  ASSIGN_OR_RETURN(const SafetensorsTensor* w, st.Get(prefix + ".weight"));
  l.channels_ = w->shape.empty() ? 0 : static_cast<int>(w->shape[0]);
  ASSIGN_OR_RETURN(l.weight_, st.ReadFloats(prefix + ".weight", {l.channels_, cin, 1, 1}));
  if (l.channels_ < 1 || l.channels_ > kMaxRgbChannels) {
    return absl::InvalidArgumentError(absl::StrCat("safetensors: tensor '", prefix, ".weight' has ", l.channels_,
                                                   " output channels, the limit is ", kMaxRgbChannels));
  }
  ASSIGN_OR_RETURN(l.bias_, st.ReadFloats(prefix + ".bias", {l.channels_}));
  return l;
}

ModulatedLayerState ToRgbLayer::NewState() const {
  ModulatedLayerState s;
  s.styles.resize(cin_);
  s.weight.resize(weight_.size());
  return s;
}

void ToRgbLayer::Forward(const float* w, const float* x, int n, ModulatedLayerState& state, float* out, bool accumulate,
                         ThreadPool* pool) const {
  affine_.Apply(w, state.styles.data());
  const float style_gain = 1.0f / std::sqrt(static_cast<float>(cin_));
  // Transposed modulated weight [Cin, channels], so the inner loop runs over output channels.
  for (int c = 0; c < cin_; ++c) {
    const float s = state.styles[c] * style_gain;
    for (int o = 0; o < channels_; ++o) state.weight[static_cast<size_t>(c) * channels_ + o] = weight_[static_cast<size_t>(o) * cin_ + c] * s;
  }
  ForChunks(pool, n, 256, [&](int begin, int end) {
    float acc[kMaxRgbChannels];
    for (int p = begin; p < end; ++p) {
      const float* px = x + static_cast<size_t>(p) * cin_;
      for (int o = 0; o < channels_; ++o) acc[o] = 0.0f;
      for (int c = 0; c < cin_; ++c) {
        const float* wc = state.weight.data() + static_cast<size_t>(c) * channels_;
        for (int o = 0; o < channels_; ++o) acc[o] += px[c] * wc[o];
      }
      float* dst = out + static_cast<size_t>(p) * channels_;
      for (int o = 0; o < channels_; ++o) {
        const float v = ConvClamp(acc[o] + bias_[o], conv_clamp_);
        dst[o] = accumulate ? dst[o] + v : v;
      }
    }
  });
}

}  // namespace gaia
