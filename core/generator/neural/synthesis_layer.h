// File: synthesis_layer.h
//
// The modulated layers of StyleGAN2's synthesis network (stylegan2.md §1.4–1.6), HWC maps:
//
//   SynthesisLayer (conv0 / conv1)
//     s = affine(w)                                   style, FC lr 1, linear
//     W'[o,i] = W[o,i]·s[i];  d[o] = rsqrt(Σ_{i,k} W'[o,i,k]² + 1e-8);  W'' = W'·d[o]   (demodulation)
//     up = 1: y = conv3x3(x, W'');  up = 2: y = FIR(deconv3x3_stride2(x, W''))
//     out = clamp(lrelu(y + noise_const·noise_strength + b)·√2, ±conv_clamp)
//     with condition channels (AGORA's use_concat, condition_maps.h) the conv input is
//     [x | Ĉ_r] (Cin + Cc channels, r the input resolution): affine and W take Cin + Cc
//   ToRgbLayer
//     s = affine(w)/√Cin;  out[o] = clamp(Σ_c W[o,c]·s[c]·x[c] + b[o], ±conv_clamp)  (1×1, no demod)
//
// Tensors under `prefix`: affine.{weight [Cin, w_in], bias [Cin]}, weight [Cout, Cin, 3, 3] (ToRGB
// [img, Cin, 1, 1]), bias [Cout], and for conv layers noise_strength [] with noise_const [R, R]
// (both absent: no noise) and resample_filter [4, 4] (when present it must be [1,3,3,1]'s).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/neural/conv_kernels.h"
#include "core/generator/neural/fully_connected.h"
#include "core/io/safetensors.h"

namespace gaia {

// Per-workspace state of one modulated layer: its style and W'' buffers and conv executor.
struct ModulatedLayerState {
  std::vector<float> styles;  // [Cin]
  std::vector<float> weight;  // [Cout, Cin, k, k] modulated
  std::unique_ptr<ConvExecutor> conv;
};

class SynthesisLayer {
 public:
  // res: output resolution; up: 1 or 2; conv_clamp: none when empty; condition_channels: Cc.
  static absl::StatusOr<SynthesisLayer> Load(const Safetensors& st, const std::string& prefix, int cin, int res, int up,
                                             std::optional<float> conv_clamp, int condition_channels = 0);

  int cin() const { return cin_; }
  int condition_channels() const { return cc_; }
  int cout() const { return cout_; }
  int w_in() const { return affine_.in; }
  int res() const { return res_; }
  int up() const { return up_; }
  ConvShape conv_shape() const;
  ModulatedLayerState NewState(const ConvBackend& backend) const;

  // s and W'' (Eq. 1–3 of §1.4) into state.
  void Modulate(const float* w, ModulatedLayerState& state) const;
  // x [res/up, res/up, Cin] → out [res, res, Cout]. up = 2 uses deconv [2h+1, 2h+1, Cout] and
  // fir_tmp [2h, 2h+1, Cout] as scratch. With Cc > 0, `condition` is Ĉ at the input resolution
  // [res/up, res/up, Cc] and `concat` [res/up, res/up, Cin + Cc] holds the conv input.
  void Forward(const float* w, const float* x, ModulatedLayerState& state, float* deconv, float* fir_tmp, float* out,
               ThreadPool* pool, const float* condition = nullptr, float* concat = nullptr) const;
  // noise, bias, lrelu·√2, clamp, in place on y [res, res, Cout].
  void Epilogue(float* y, ThreadPool* pool) const;

 private:
  int cin_ = 0, cc_ = 0, cout_ = 0, res_ = 0, up_ = 1;
  FullyConnected affine_;
  std::vector<float> weight_;  // [Cout, Cin + Cc, 3, 3]
  std::vector<float> bias_;    // [Cout]
  std::vector<float> noise_;   // [res, res] = noise_const·noise_strength, or empty
  std::optional<float> conv_clamp_;
};

inline constexpr int kMaxRgbChannels = 64;

class ToRgbLayer {
 public:
  static absl::StatusOr<ToRgbLayer> Load(const Safetensors& st, const std::string& prefix, int cin,
                                         std::optional<float> conv_clamp);

  int channels() const { return channels_; }
  int w_in() const { return affine_.in; }
  ModulatedLayerState NewState() const;
  // x [n, Cin] → out [n, channels] (out = ToRGB(x); `accumulate` adds it to out instead).
  void Forward(const float* w, const float* x, int n, ModulatedLayerState& state, float* out, bool accumulate,
               ThreadPool* pool) const;

 private:
  int cin_ = 0, channels_ = 0;
  FullyConnected affine_;
  std::vector<float> weight_;  // [channels, Cin]
  std::vector<float> bias_;
  std::optional<float> conv_clamp_;
};

}  // namespace gaia
