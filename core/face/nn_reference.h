// File: nn_reference.h
//
// The plain reference path of the face nets: one tfjs op per function, scalar loops over NHWC
// float32 maps, written to be read. Semantics are tfjs' (4.22, wasm backend): 'same' padding is
// TensorFlow's (out = ⌈in / stride⌉, the total padding (out − 1)·stride + k − in split with the
// smaller half before), filters are HWIO ([kh][kw][in][out]; depthwise [kh][kw][c][1]), every
// product and sum is rounded to float32 (this file is compiled with -ffp-contract=off, so no
// fused multiply-add), and each output sums its terms in (ky, kx, c_in) order from 0.
// core/face/onednn_conv.h is the fast path; tests hold the two together.
//
//   FeatureMap y = Conv2d(x, filters, 3, 3, 32, /*stride=*/2);
//   AddBias(y, bias);
//   Relu6(y);
#pragma once

#include <span>
#include <vector>

#include "core/face/feature_map.h"

namespace gaia {

// TensorFlow 'same' padding along one axis: the output size and the padding before the input.
struct SamePadding {
  int out = 0;
  int before = 0;
  int after = 0;
};
SamePadding SamePaddingFor(int in, int kernel, int stride);

// tf.conv2d(x, filters, [stride, stride], 'same'); filters [kh][kw][x.channels][out_channels].
FeatureMap Conv2d(const FeatureMap& x, std::span<const float> filters, int kh, int kw, int out_channels, int stride);

// tf.depthwiseConv2d(x, filters, [stride, stride], 'same') with channel multiplier 1;
// filters [kh][kw][x.channels][1].
FeatureMap DepthwiseConv2d(const FeatureMap& x, std::span<const float> filters, int kh, int kw, int stride);

// tf.conv2d(x, filters, [1, 1], 'valid') with 1×1 filters [1][1][x.channels][out_channels]: the
// pointwise half of tf.separableConv2d.
FeatureMap PointwiseConv2d(const FeatureMap& x, std::span<const float> filters, int out_channels);

// tf.add(x, bias): bias[c] added to every pixel.
void AddBias(FeatureMap& x, std::span<const float> bias);

// tf.batchNorm(x, mean, variance, offset, scale, epsilon) as the wasm kernel evaluates it:
// offset + (x − mean)·scale / sqrt(variance + epsilon).
struct BatchNormParams {
  std::span<const float> mean, variance, offset, scale;
  float epsilon = 0;
};
void BatchNorm(FeatureMap& x, const BatchNormParams& bn);

// tf.relu: max(x, 0).
void Relu(FeatureMap& x);

// tf.clipByValue(x, 0, 6).
void Relu6(FeatureMap& x);

// tf.add(a, b) of two maps of one shape.
FeatureMap Add(const FeatureMap& a, const FeatureMap& b);

// tf.avgPool(x, [k, k], [stride, stride], 'valid'): the mean of each k×k window.
FeatureMap AvgPool(const FeatureMap& x, int k, int stride);

// tf.add(tf.matMul(x, weights), bias) for one row x; weights [x.size()][bias.size()].
std::vector<float> FullyConnected(std::span<const float> x, std::span<const float> weights, std::span<const float> bias);

}  // namespace gaia
