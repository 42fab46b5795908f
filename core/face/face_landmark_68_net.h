// File: face_landmark_68_net.h
//
// face-api's 68-point landmark net (faceLandmarkNet/FaceLandmark68Net, faceFeatureExtractor/,
// weights face_landmark_68_model) on a 112×112 face crop normalised as (v − mean_rgb) / 255 with
// mean_rgb = (122.782, 117.001, 104.298):
//   four dense blocks (denseBlock4), each
//     out1 = relu(conv0(x))               conv0: dense0 a 3×3 conv + bias; else a separable conv;
//                                         stride 2 (112 → 56 → 28 → 14 → 7)
//     out2 = conv1(out1)                  conv1..3: separable 3×3 convs + bias, stride 1
//     out3 = conv2(relu(out1 + out2))
//     out4 = conv3(relu(out1 + (out2 + out3)))
//     y    = relu(out1 + (out2 + (out3 + out4)))
//   with 32, 64, 128, 256 channels; then a 7×7 average pool (stride 2, 'valid': 7² → 1²) and a
//   fully connected layer 256 → 136: x0, y0, x1, y1, … of the 68 points, relative to the padded
//   112² input (0..1).
//
//   ASSIGN_OR_RETURN(FaceLandmark68Net net, FaceLandmark68Net::Load(weights));
//   std::vector<float> xy = net.Run(NormaliseLandmarkInput(crop), NetPath::kFast);
#pragma once

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/face/face_layers.h"
#include "core/face/feature_map.h"
#include "core/face/tfjs_weights.h"

namespace gaia {

class FaceLandmark68Net {
 public:
  static constexpr int kInputSize = 112;
  static constexpr int kNumPoints = 68;

  static absl::StatusOr<FaceLandmark68Net> Load(const TfjsWeights& weights);

  // `input`: kInputSize² × 3, normalised (NormaliseLandmarkInput). Returns 2·kNumPoints values.
  std::vector<float> Run(const FeatureMap& input, NetPath path) const;

 private:
  struct DenseBlock {
    std::optional<ConvLayer> conv0_regular;             // dense0
    std::optional<SeparableConvLayer> conv0_separable;  // dense1..3
    SeparableConvLayer conv1, conv2, conv3;
  };
  static FeatureMap RunDenseBlock(const DenseBlock& block, const FeatureMap& x, NetPath path);

  std::vector<DenseBlock> blocks_;
  std::vector<float> fc_weights_, fc_bias_;  // [256][136], [136]
};

// face-api's feature-extractor normalisation, in float32: (v − mean_rgb[c]) / 255, in place.
void NormaliseLandmarkInput(FeatureMap& x);

}  // namespace gaia
