#include "core/face/ssd_mobilenet_v1.h"

#include <array>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr int kPairs = 13;
// Output channels of body pairs 1..13 and whether their depthwise conv has stride 2.
constexpr std::array<int, kPairs> kPairChannels = {64, 128, 128, 256, 256, 512, 512, 512, 512, 512, 512, 1024, 1024};
constexpr std::array<bool, kPairs> kPairStride2 = {false, true, false, true, false, true, false,
                                                   false, false, false, false, true, false};
// Prediction convs 0..7: kernel and output channels (1×1 stride 1, 3×3 stride 2, alternating).
constexpr std::array<int, 8> kPredictionChannels = {256, 512, 128, 256, 128, 256, 64, 128};
constexpr std::array<int, 6> kAnchorsPerCell = {3, 6, 6, 6, 6, 6};

void Append(std::vector<float>& out, const FeatureMap& x) { out.insert(out.end(), x.values.begin(), x.values.end()); }

}  // namespace

void NormaliseSsdInput(FeatureMap& x) {
  for (float& v : x.values) v = v / 127.5f - 1.0f;
}

absl::StatusOr<SsdMobilenetV1> SsdMobilenetV1::Load(const TfjsWeights& w) {
  SsdMobilenetV1 net;
  int size = kInputSize / 2, channels = 32;
  ASSIGN_OR_RETURN(net.conv0_, ConvLayer::Load(w, "MobilenetV1/Conv2d_0_pointwise/weights",
                                               "MobilenetV1/Conv2d_0_pointwise/convolution_bn_offset",
                                               {kInputSize, kInputSize, 3, 32, 3, 2}, Activation::kRelu6));
  std::vector<ConvGeometry> predictor_inputs(6);
  for (int i = 1; i <= kPairs; ++i) {
    const int stride = kPairStride2[i - 1] ? 2 : 1;
    ASSIGN_OR_RETURN(DepthwiseBatchNormLayer dw,
                     DepthwiseBatchNormLayer::Load(w, absl::StrCat("MobilenetV1/Conv2d_", i, "_depthwise"),
                                                   {size, size, channels, channels, 3, stride, true}));
    net.depthwise_.push_back(std::move(dw));
    size /= stride;
    const std::string pw = absl::StrCat("MobilenetV1/Conv2d_", i, "_pointwise/");
    ASSIGN_OR_RETURN(ConvLayer conv, ConvLayer::Load(w, pw + "weights", pw + "convolution_bn_offset",
                                                     {size, size, channels, kPairChannels[i - 1], 1, 1},
                                                     Activation::kRelu6));
    net.pointwise_.push_back(std::move(conv));
    channels = kPairChannels[i - 1];
    if (i == 11) predictor_inputs[0] = {size, size, channels};
  }
  predictor_inputs[1] = {size, size, channels};
  for (int i = 0; i < 8; ++i) {
    const int kernel = i % 2 == 0 ? 1 : 3, stride = i % 2 == 0 ? 1 : 2;
    const std::string p = absl::StrCat("Prediction/Conv2d_", i, "_pointwise/");
    ASSIGN_OR_RETURN(ConvLayer conv, ConvLayer::Load(w, p + "weights", p + "convolution_bn_offset",
                                                     {size, size, channels, kPredictionChannels[i], kernel, stride},
                                                     Activation::kRelu6));
    net.prediction_.push_back(std::move(conv));
    size = (size + stride - 1) / stride;
    channels = kPredictionChannels[i];
    if (i % 2 == 1) predictor_inputs[2 + i / 2] = {size, size, channels};
  }
  for (int i = 0; i < 6; ++i) {
    const ConvGeometry& in = predictor_inputs[i];
    const std::string p = absl::StrCat("Prediction/BoxPredictor_", i, "/");
    BoxPredictor predictor;
    ASSIGN_OR_RETURN(predictor.box_encoding,
                     ConvLayer::Load(w, p + "BoxEncodingPredictor/weights", p + "BoxEncodingPredictor/biases",
                                     {in.in_height, in.in_width, in.in_channels, 4 * kAnchorsPerCell[i], 1, 1},
                                     Activation::kNone));
    ASSIGN_OR_RETURN(predictor.class_logits,
                     ConvLayer::Load(w, p + "ClassPredictor/weights", p + "ClassPredictor/biases",
                                     {in.in_height, in.in_width, in.in_channels, 3 * kAnchorsPerCell[i], 1, 1},
                                     Activation::kNone));
    net.predictors_.push_back(std::move(predictor));
  }
  ASSIGN_OR_RETURN(const std::vector<float>* anchors, w.Floats("Output/extra_dim", {1, kNumAnchors, 4}));
  net.anchors_ = *anchors;
  return net;
}

SsdOutputs SsdMobilenetV1::Run(const FeatureMap& input, NetPath path) const {
  std::vector<FeatureMap> predictor_inputs;  // conv11, the body output, prediction convs 1, 3, 5, 7
  predictor_inputs.reserve(6);
  FeatureMap x = conv0_.Run(input, path);
  for (int i = 0; i < kPairs; ++i) {
    x = pointwise_[i].Run(depthwise_[i].Run(x, path), path);
    if (i + 1 == 11) predictor_inputs.push_back(x);
  }
  predictor_inputs.push_back(std::move(x));
  FeatureMap p;
  for (int i = 0; i < 8; ++i) {
    p = prediction_[i].Run(i == 0 ? predictor_inputs[1] : p, path);
    if (i % 2 == 1) predictor_inputs.push_back(p);
  }
  SsdOutputs out;
  out.box_encodings.reserve(kNumAnchors * 4);
  out.class_logits.reserve(kNumAnchors * 3);
  for (int i = 0; i < 6; ++i) {
    Append(out.box_encodings, predictors_[i].box_encoding.Run(predictor_inputs[i], path));
    Append(out.class_logits, predictors_[i].class_logits.Run(predictor_inputs[i], path));
  }
  return out;
}

}  // namespace gaia
