// File: face_layers.h
//
// The three layer kinds the face-api nets are built from, each loaded from tfjs weights and run
// on either path: NetPath::kReference (nn_reference.h, tfjs op by op) or NetPath::kFast (one or
// two oneDNN primitives compiled at load for the layer's fixed input size, onednn_conv.h).
//
//   ConvLayer                face-api's convLayer / pointwiseConvLayer / a dense block's first
//                            conv: tf.conv2d(x, filters, stride, 'same') + bias, then ReLU, clip
//                            [0, 6] or nothing.
//   DepthwiseBatchNormLayer  mobileNetV1's depthwiseConvLayer: tf.depthwiseConv2d 3×3 'same',
//                            tf.batchNorm (ε = 0.0010000000474974513), clip [0, 6]. The fast path
//                            folds the batch norm into the filters: w·s and offset − mean·s with
//                            s = scale / sqrt(variance + ε).
//   SeparableConvLayer       face-api's depthwiseSeparableConv: tf.separableConv2d(x, depthwise
//                            3×3, pointwise 1×1, stride, 'same') + bias.
//
// Run on kFast with an input of another size than the one compiled for runs the reference path.
//
//   ASSIGN_OR_RETURN(ConvLayer fc, ConvLayer::Load(w, "dense0/conv0/filters", "dense0/conv0/bias",
//                                                  {112, 112, 3, 32, 3, 2}, Activation::kRelu));
//   FeatureMap y = fc.Run(x, NetPath::kFast);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/face/feature_map.h"
#include "core/face/onednn_conv.h"
#include "core/face/tfjs_weights.h"

namespace gaia {

enum class NetPath { kReference, kFast };

// tfjs' batch-norm epsilon in face-api's mobileNetV1 (0.001 as float32).
inline constexpr float kMobileNetBatchNormEpsilon = 0.0010000000474974513f;

class ConvLayer {
 public:
  // Reads `filters_name` [k][k][in][out] and `bias_name` [out]; geometry.depthwise must be false.
  static absl::StatusOr<ConvLayer> Load(const TfjsWeights& weights, const std::string& filters_name,
                                        const std::string& bias_name, const ConvGeometry& geometry,
                                        Activation activation);
  FeatureMap Run(const FeatureMap& x, NetPath path) const;

 private:
  ConvGeometry geometry_;
  Activation activation_ = Activation::kNone;
  std::vector<float> filters_, bias_;
  std::shared_ptr<const OneDnnConv> fast_;
};

class DepthwiseBatchNormLayer {
 public:
  // Reads PREFIX/depthwise_weights [3][3][c][1] and PREFIX/BatchNorm/{gamma, beta, moving_mean,
  // moving_variance} [c] (c = geometry.in_channels; 3×3, depthwise).
  static absl::StatusOr<DepthwiseBatchNormLayer> Load(const TfjsWeights& weights, const std::string& prefix,
                                                      const ConvGeometry& geometry);
  FeatureMap Run(const FeatureMap& x, NetPath path) const;

 private:
  ConvGeometry geometry_;
  std::vector<float> filters_, scale_, offset_, mean_, variance_;
  std::shared_ptr<const OneDnnConv> fast_;
};

class SeparableConvLayer {
 public:
  // Reads PREFIX/depthwise_filter [3][3][in][1], PREFIX/pointwise_filter [1][1][in][out] and
  // PREFIX/bias [out]; geometry: in/out channels, stride, input size (kernel 3).
  static absl::StatusOr<SeparableConvLayer> Load(const TfjsWeights& weights, const std::string& prefix,
                                                 const ConvGeometry& geometry);
  FeatureMap Run(const FeatureMap& x, NetPath path) const;

 private:
  ConvGeometry geometry_;
  std::vector<float> depthwise_, pointwise_, bias_;
  std::shared_ptr<const OneDnnConv> fast_depthwise_, fast_pointwise_;
};

// Runs `conv` on x (of the size it was compiled for) into a new map.
FeatureMap RunOneDnn(const OneDnnConv& conv, const FeatureMap& x);

}  // namespace gaia
