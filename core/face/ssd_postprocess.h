// File: ssd_postprocess.h
//
// face-api's SSD output layer and non-maximum suppression (ssdMobilenetv1/outputLayer.ts,
// nonMaxSuppression.ts), in their arithmetic: box decoding and scores in float32 as the tfjs ops
// compute them, suppression in double as JavaScript does.
//   decode (per anchor a = ymin, xmin, ymax, xmax; encoding t = ty, tx, th, tw):
//     size = (a2 − a0, a3 − a1), centre = a0,1 + size / 2,
//     half = exp(t2,3 / 5) · size / 2,  mid = (t0,1 / 10) · size + centre,
//     box = (mid − half, mid + half) → ymin, xmin, ymax, xmax, relative to the 512² input.
//   score = sigmoid(class logit 1).
//   suppression: candidates with score > min_score, sorted by score (stable, descending); each
//     kept unless its IoU with a kept box exceeds 0.5 (IoU 0 when either area is ≤ 0), at most
//     max_results kept.
//
//   std::vector<float> boxes = DecodeSsdBoxes(out.box_encodings, net.anchors());
//   std::vector<float> scores = SsdScores(out.class_logits);
//   std::vector<int> kept = NonMaxSuppression(boxes, scores, 100, 0.5, 0.5);
#pragma once

#include <span>
#include <vector>

namespace gaia {

// [n][4] relative boxes from [n][4] encodings and [n][4] anchors.
std::vector<float> DecodeSsdBoxes(std::span<const float> encodings, std::span<const float> anchors);

// [n] face scores from [n][3] class logits.
std::vector<float> SsdScores(std::span<const float> class_logits);

// Indices of the kept boxes, best first.
std::vector<int> NonMaxSuppression(std::span<const float> boxes, std::span<const float> scores, int max_results,
                                   double iou_threshold, double min_score);

}  // namespace gaia
