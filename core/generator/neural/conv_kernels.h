// File: conv_kernels.h
//
// The two 3×3 convolutions of the modulated layers (stylegan2.md §1.4–1.5), on one sample with
// per-call weights W'' [Cout, Cin, 3, 3] and HWC activations (all channels of a pixel contiguous):
//
//   kConv3x3             y[o,y,x] = Σ_{i,ky,kx} W''[o,i,ky,kx]·x[i, y+ky−1, x+kx−1]   zero padding 1,
//                        output H×W
//   kDeconv3x3Stride2    y[o, 2i+ky, 2j+kx] += Σ_c x[c,i,j]·W''[o,c,ky,kx]              stride-2 transposed
//                        conv, no padding, weight not flipped, output (2H+1)×(2W+1)
//
// A backend makes one executor per layer shape and per workspace (the executor owns whatever
// the backend needs per call, so Run allocates nothing of ours and executors of different
// workspaces run concurrently). Backends: the reference (plain loops, double accumulation,
// obviously correct, slow) and oneDNN (conv_onednn.h).
#pragma once

#include <memory>
#include <string_view>

namespace gaia {

class ThreadPool;

enum class ConvKind { kConv3x3, kDeconv3x3Stride2 };

struct ConvShape {
  ConvKind kind = ConvKind::kConv3x3;
  int cin = 0, cout = 0;
  int h = 0, w = 0;  // input extent
  int out_h() const { return kind == ConvKind::kConv3x3 ? h : 2 * h + 1; }
  int out_w() const { return kind == ConvKind::kConv3x3 ? w : 2 * w + 1; }
};

class ConvExecutor {
 public:
  virtual ~ConvExecutor() = default;
  // x [h, w, cin], weight [cout, cin, 3, 3], y [out_h, out_w, cout].
  virtual void Run(const float* x, const float* weight, float* y, ThreadPool* pool) = 0;
};

class ConvBackend {
 public:
  virtual ~ConvBackend() = default;
  virtual std::string_view name() const = 0;
  virtual std::unique_ptr<ConvExecutor> NewExecutor(const ConvShape& shape) const = 0;
};

std::unique_ptr<ConvBackend> NewReferenceConvBackend();

}  // namespace gaia
