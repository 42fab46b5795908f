#include "core/face/face_landmark_68_net.h"

#include <array>

#include "absl/strings/str_cat.h"
#include "core/face/nn_reference.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr std::array<int, 4> kBlockChannels = {32, 64, 128, 256};
constexpr std::array<float, 3> kMeanRgb = {122.782f, 117.001f, 104.298f};

FeatureMap ReluOf(FeatureMap x) {
  Relu(x);
  return x;
}

}  // namespace

void NormaliseLandmarkInput(FeatureMap& x) {
  for (size_t i = 0; i < x.values.size(); ++i) x.values[i] = (x.values[i] - kMeanRgb[i % 3]) / 255.0f;
}

absl::StatusOr<FaceLandmark68Net> FaceLandmark68Net::Load(const TfjsWeights& w) {
  FaceLandmark68Net net;
  int size = kInputSize, channels = 3;
  for (int b = 0; b < 4; ++b) {
    const std::string prefix = absl::StrCat("dense", b, "/");
    const int out = kBlockChannels[b];
    DenseBlock block;
    if (b == 0) {
      ASSIGN_OR_RETURN(block.conv0_regular, ConvLayer::Load(w, prefix + "conv0/filters", prefix + "conv0/bias",
                                                            {size, size, channels, out, 3, 2}, Activation::kRelu));
    } else {
      ASSIGN_OR_RETURN(block.conv0_separable,
                       SeparableConvLayer::Load(w, prefix + "conv0", {size, size, channels, out, 3, 2}));
    }
    size /= 2;
    ASSIGN_OR_RETURN(block.conv1, SeparableConvLayer::Load(w, prefix + "conv1", {size, size, out, out, 3, 1}));
    ASSIGN_OR_RETURN(block.conv2, SeparableConvLayer::Load(w, prefix + "conv2", {size, size, out, out, 3, 1}));
    ASSIGN_OR_RETURN(block.conv3, SeparableConvLayer::Load(w, prefix + "conv3", {size, size, out, out, 3, 1}));
    net.blocks_.push_back(std::move(block));
    channels = out;
  }
  ASSIGN_OR_RETURN(const std::vector<float>* fc_weights, w.Floats("fc/weights", {channels, 2 * kNumPoints}));
  ASSIGN_OR_RETURN(const std::vector<float>* fc_bias, w.Floats("fc/bias", {2 * kNumPoints}));
  net.fc_weights_ = *fc_weights;
  net.fc_bias_ = *fc_bias;
  return net;
}

FeatureMap FaceLandmark68Net::RunDenseBlock(const DenseBlock& block, const FeatureMap& x, NetPath path) {
  const FeatureMap out1 =
      block.conv0_regular ? block.conv0_regular->Run(x, path) : ReluOf(block.conv0_separable->Run(x, path));
  const FeatureMap out2 = block.conv1.Run(out1, path);
  const FeatureMap out3 = block.conv2.Run(ReluOf(Add(out1, out2)), path);
  const FeatureMap out4 = block.conv3.Run(ReluOf(Add(out1, Add(out2, out3))), path);
  return ReluOf(Add(out1, Add(out2, Add(out3, out4))));
}

std::vector<float> FaceLandmark68Net::Run(const FeatureMap& input, NetPath path) const {
  FeatureMap x = input;
  for (const DenseBlock& block : blocks_) x = RunDenseBlock(block, x, path);
  const FeatureMap pooled = AvgPool(x, 7, 2);
  return FullyConnected(pooled.values, fc_weights_, fc_bias_);
}

}  // namespace gaia
