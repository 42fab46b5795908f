// File: ssd_mobilenet_v1.h
//
// face-api's face detector (ssdMobilenetv1/, weights ssd_mobilenetv1_model): a MobileNet v1 body
// and an SSD box predictor on a 512×512 input normalised to [−1, 1] (x / 127.5 − 1).
//   body: conv_0 = 3×3 conv, stride 2, 3 → 32 (+ bias, clip [0, 6]); then 13 pairs of a 3×3
//     depthwise conv + batch norm + clip [0, 6] (stride 2 in pairs 2, 4, 6 and 12) and a 1×1 conv
//     + bias + clip [0, 6], channels 64, 128, 128, 256, 256, 512 ×6, 1024, 1024; conv11 (the 11th
//     pair's output, 32×32×512) is kept. Output 16×16×1024.
//   prediction layer: 8 convs + bias + clip [0, 6] alternating 1×1 and 3×3 stride 2
//     (1024 → 256 → 512 → 128 → 256 → 128 → 256 → 64 → 128; maps 8², 4², 2², 1²), and six box
//     predictors, each a 1×1 box-encoding conv (4 per anchor) and a 1×1 class conv (3 per
//     anchor), both + bias: on conv11 (3 anchors per cell), the body output (6), and prediction
//     convs 1, 3, 5, 7 (6 each): 3072 + 1536 + 384 + 96 + 24 + 6 = 5118 anchors, in that order,
//     each map read in NHWC order.
// The anchors are the weights' Output/extra_dim [1, 5118, 4] (ymin, xmin, ymax, xmax, relative).
//
//   ASSIGN_OR_RETURN(SsdMobilenetV1 net, SsdMobilenetV1::Load(weights));
//   SsdOutputs out = net.Run(NormaliseSsdInput(ToBatchTensor(...)), NetPath::kFast);
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "core/face/face_layers.h"
#include "core/face/feature_map.h"
#include "core/face/tfjs_weights.h"

namespace gaia {

struct SsdOutputs {
  std::vector<float> box_encodings;  // [kNumAnchors][4]: (ty, tx, th, tw)
  std::vector<float> class_logits;   // [kNumAnchors][3]; class 1 is "face"
};

class SsdMobilenetV1 {
 public:
  static constexpr int kInputSize = 512;
  static constexpr int kNumAnchors = 5118;

  static absl::StatusOr<SsdMobilenetV1> Load(const TfjsWeights& weights);

  // `input`: kInputSize² × 3, normalised (NormaliseSsdInput).
  SsdOutputs Run(const FeatureMap& input, NetPath path) const;

  // [kNumAnchors][4]: ymin, xmin, ymax, xmax relative to the 512² input.
  const std::vector<float>& anchors() const { return anchors_; }

 private:
  struct BoxPredictor {
    ConvLayer box_encoding, class_logits;
  };

  ConvLayer conv0_;
  std::vector<DepthwiseBatchNormLayer> depthwise_;  // pairs 1..13
  std::vector<ConvLayer> pointwise_;                // pairs 1..13
  std::vector<ConvLayer> prediction_;               // prediction convs 0..7
  std::vector<BoxPredictor> predictors_;            // 0..5
  std::vector<float> anchors_;
};

// face-api's detector normalisation, in float32: x / 127.5 − 1, in place.
void NormaliseSsdInput(FeatureMap& x);

}  // namespace gaia
