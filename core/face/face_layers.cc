#include "core/face/face_layers.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/face/nn_reference.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

bool Accepts(const std::shared_ptr<const OneDnnConv>& conv, const FeatureMap& x) {
  if (conv == nullptr) return false;
  const ConvGeometry& g = conv->geometry();
  return x.height == g.in_height && x.width == g.in_width && x.channels == g.in_channels;
}

void Activate(FeatureMap& x, Activation activation) {
  if (activation == Activation::kRelu) Relu(x);
  if (activation == Activation::kRelu6) Relu6(x);
}

absl::StatusOr<std::vector<float>> Read(const TfjsWeights& weights, const std::string& name,
                                        const std::vector<int64_t>& shape) {
  ASSIGN_OR_RETURN(const std::vector<float>* values, weights.Floats(name, shape));
  return *values;
}

}  // namespace

FeatureMap RunOneDnn(const OneDnnConv& conv, const FeatureMap& x) {
  FeatureMap y = FeatureMap::Uninitialized(conv.out_height(), conv.out_width(), conv.geometry().out_channels);
  conv.Run(x.values.data(), y.values.data());
  return y;
}

absl::StatusOr<ConvLayer> ConvLayer::Load(const TfjsWeights& weights, const std::string& filters_name,
                                          const std::string& bias_name, const ConvGeometry& geometry,
                                          Activation activation) {
  ConvLayer layer;
  layer.geometry_ = geometry;
  layer.activation_ = activation;
  const int k = geometry.kernel;
  ASSIGN_OR_RETURN(layer.filters_, Read(weights, filters_name, {k, k, geometry.in_channels, geometry.out_channels}));
  ASSIGN_OR_RETURN(layer.bias_, Read(weights, bias_name, {geometry.out_channels}));
  layer.fast_ = std::make_shared<const OneDnnConv>(geometry, layer.filters_, layer.bias_, activation);
  return layer;
}

FeatureMap ConvLayer::Run(const FeatureMap& x, NetPath path) const {
  if (path == NetPath::kFast && Accepts(fast_, x)) return RunOneDnn(*fast_, x);
  FeatureMap y = Conv2d(x, filters_, geometry_.kernel, geometry_.kernel, geometry_.out_channels, geometry_.stride);
  AddBias(y, bias_);
  Activate(y, activation_);
  return y;
}

absl::StatusOr<DepthwiseBatchNormLayer> DepthwiseBatchNormLayer::Load(const TfjsWeights& weights,
                                                                      const std::string& prefix,
                                                                      const ConvGeometry& geometry) {
  DepthwiseBatchNormLayer layer;
  layer.geometry_ = geometry;
  layer.geometry_.kernel = 3;
  layer.geometry_.depthwise = true;
  layer.geometry_.out_channels = geometry.in_channels;
  const int c = geometry.in_channels;
  ASSIGN_OR_RETURN(layer.filters_, Read(weights, absl::StrCat(prefix, "/depthwise_weights"), {3, 3, c, 1}));
  ASSIGN_OR_RETURN(layer.scale_, Read(weights, absl::StrCat(prefix, "/BatchNorm/gamma"), {c}));
  ASSIGN_OR_RETURN(layer.offset_, Read(weights, absl::StrCat(prefix, "/BatchNorm/beta"), {c}));
  ASSIGN_OR_RETURN(layer.mean_, Read(weights, absl::StrCat(prefix, "/BatchNorm/moving_mean"), {c}));
  ASSIGN_OR_RETURN(layer.variance_, Read(weights, absl::StrCat(prefix, "/BatchNorm/moving_variance"), {c}));
  // Folded batch norm: w·s and offset − mean·s, s = scale / sqrt(variance + ε).
  std::vector<float> folded(layer.filters_.size()), bias(c);
  for (int ch = 0; ch < c; ++ch) {
    const float s = layer.scale_[ch] / std::sqrt(layer.variance_[ch] + kMobileNetBatchNormEpsilon);
    for (int tap = 0; tap < 9; ++tap) folded[tap * c + ch] = layer.filters_[tap * c + ch] * s;
    bias[ch] = layer.offset_[ch] - layer.mean_[ch] * s;
  }
  layer.fast_ = std::make_shared<const OneDnnConv>(layer.geometry_, folded, bias, Activation::kRelu6);
  return layer;
}

FeatureMap DepthwiseBatchNormLayer::Run(const FeatureMap& x, NetPath path) const {
  if (path == NetPath::kFast && Accepts(fast_, x)) return RunOneDnn(*fast_, x);
  FeatureMap y = DepthwiseConv2d(x, filters_, 3, 3, geometry_.stride);
  BatchNorm(y, {mean_, variance_, offset_, scale_, kMobileNetBatchNormEpsilon});
  Relu6(y);
  return y;
}

absl::StatusOr<SeparableConvLayer> SeparableConvLayer::Load(const TfjsWeights& weights, const std::string& prefix,
                                                            const ConvGeometry& geometry) {
  SeparableConvLayer layer;
  layer.geometry_ = geometry;
  layer.geometry_.kernel = 3;
  const int in = geometry.in_channels, out = geometry.out_channels;
  ASSIGN_OR_RETURN(layer.depthwise_, Read(weights, absl::StrCat(prefix, "/depthwise_filter"), {3, 3, in, 1}));
  ASSIGN_OR_RETURN(layer.pointwise_, Read(weights, absl::StrCat(prefix, "/pointwise_filter"), {1, 1, in, out}));
  ASSIGN_OR_RETURN(layer.bias_, Read(weights, absl::StrCat(prefix, "/bias"), {out}));
  const ConvGeometry depthwise{geometry.in_height, geometry.in_width, in, in, 3, geometry.stride, true};
  layer.fast_depthwise_ = std::make_shared<const OneDnnConv>(depthwise, layer.depthwise_, std::span<const float>(),
                                                             Activation::kNone);
  const ConvGeometry pointwise{layer.fast_depthwise_->out_height(), layer.fast_depthwise_->out_width(), in, out, 1, 1,
                               false};
  layer.fast_pointwise_ = std::make_shared<const OneDnnConv>(pointwise, layer.pointwise_, layer.bias_, Activation::kNone);
  return layer;
}

FeatureMap SeparableConvLayer::Run(const FeatureMap& x, NetPath path) const {
  if (path == NetPath::kFast && Accepts(fast_depthwise_, x)) {
    return RunOneDnn(*fast_pointwise_, RunOneDnn(*fast_depthwise_, x));
  }
  FeatureMap y = PointwiseConv2d(DepthwiseConv2d(x, depthwise_, 3, 3, geometry_.stride), pointwise_,
                                 geometry_.out_channels);
  AddBias(y, bias_);
  return y;
}

}  // namespace gaia
