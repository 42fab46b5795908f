// File: onednn_conv.h
//
// The fast path of the face nets: one oneDNN (libdnnl 2.6) convolution primitive per layer,
// created once for the layer's fixed input size, with NHWC float32 activations, the weights
// reordered once into the layout oneDNN picks for this CPU (AVX2 / AVX-512 kernels chosen at run
// time), the bias and the activation (ReLU, clip to [0, 6]) fused as post-ops, and TensorFlow's
// 'same' padding given as asymmetric padding. A depthwise convolution is a grouped one with one
// channel per group. Run is const and thread-safe (each call brings its own scratchpad and
// stream). oneDNN threads with OpenMP and fixes a primitive's thread count when it is created:
// the creating thread's OpenMP count (OMP_NUM_THREADS, omp_set_num_threads), whatever the
// count of the thread that runs it later. nn_reference.h is the plain path.
//
//   OneDnnConv conv({.in_height = 512, .in_width = 512, .in_channels = 3, .out_channels = 32,
//                    .kernel = 3, .stride = 2}, filters_hwio, bias, Activation::kRelu6);
//   conv.Run(x.values.data(), y.values.data());   // y: conv.out_height() × conv.out_width() × 32
#pragma once

#include <memory>
#include <span>

namespace gaia {

enum class Activation { kNone, kRelu, kRelu6 };

struct ConvGeometry {
  int in_height = 0, in_width = 0, in_channels = 0, out_channels = 0;
  int kernel = 1;  // square k×k
  int stride = 1;
  bool depthwise = false;  // out_channels == in_channels, filters [k][k][c][1]
};

class OneDnnConv {
 public:
  // filters: HWIO [k][k][in][out] (depthwise [k][k][c][1]); bias: out_channels values, or empty
  // for none.
  OneDnnConv(const ConvGeometry& geometry, std::span<const float> filters, std::span<const float> bias,
             Activation activation);
  ~OneDnnConv();
  OneDnnConv(const OneDnnConv&) = delete;
  OneDnnConv& operator=(const OneDnnConv&) = delete;

  const ConvGeometry& geometry() const { return geometry_; }
  int out_height() const;
  int out_width() const;

  // x: in_height × in_width × in_channels; y: out_height() × out_width() × out_channels.
  void Run(const float* x, float* y) const;

 private:
  struct Impl;
  ConvGeometry geometry_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gaia
