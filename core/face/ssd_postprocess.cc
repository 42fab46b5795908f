#include "core/face/ssd_postprocess.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gaia {
namespace {

// IOU of boxes i and j as face-api computes it (min/max of each box's corners first).
double IntersectionOverUnion(std::span<const float> boxes, int i, int j) {
  const float* a = &boxes[4 * static_cast<size_t>(i)];
  const float* b = &boxes[4 * static_cast<size_t>(j)];
  const double ymin_a = std::min(a[0], a[2]), xmin_a = std::min(a[1], a[3]);
  const double ymax_a = std::max(a[0], a[2]), xmax_a = std::max(a[1], a[3]);
  const double ymin_b = std::min(b[0], b[2]), xmin_b = std::min(b[1], b[3]);
  const double ymax_b = std::max(b[0], b[2]), xmax_b = std::max(b[1], b[3]);
  const double area_a = (ymax_a - ymin_a) * (xmax_a - xmin_a);
  const double area_b = (ymax_b - ymin_b) * (xmax_b - xmin_b);
  if (area_a <= 0 || area_b <= 0) return 0.0;
  const double intersection = std::max(std::min(ymax_a, ymax_b) - std::max(ymin_a, ymin_b), 0.0) *
                              std::max(std::min(xmax_a, xmax_b) - std::max(xmin_a, xmin_b), 0.0);
  return intersection / (area_a + area_b - intersection);
}

}  // namespace

std::vector<float> DecodeSsdBoxes(std::span<const float> encodings, std::span<const float> anchors) {
  std::vector<float> boxes(encodings.size());
  for (size_t n = 0; n + 3 < encodings.size(); n += 4) {
    const float* a = &anchors[n];
    const float* t = &encodings[n];
    const float size_y = a[2] - a[0], size_x = a[3] - a[1];
    const float centre_y = a[0] + size_y / 2.0f, centre_x = a[1] + size_x / 2.0f;
    const float half_y = std::exp(t[2] / 5.0f) * size_y / 2.0f;
    const float mid_y = t[0] / 10.0f * size_y + centre_y;
    const float half_x = std::exp(t[3] / 5.0f) * size_x / 2.0f;
    const float mid_x = t[1] / 10.0f * size_x + centre_x;
    boxes[n] = mid_y - half_y;
    boxes[n + 1] = mid_x - half_x;
    boxes[n + 2] = mid_y + half_y;
    boxes[n + 3] = mid_x + half_x;
  }
  return boxes;
}

std::vector<float> SsdScores(std::span<const float> class_logits) {
  std::vector<float> scores(class_logits.size() / 3);
  for (size_t i = 0; i < scores.size(); ++i) scores[i] = 1.0f / (1.0f + std::exp(-class_logits[3 * i + 1]));
  return scores;
}

std::vector<int> NonMaxSuppression(std::span<const float> boxes, std::span<const float> scores, int max_results,
                                   double iou_threshold, double min_score) {
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(scores.size()); ++i) {
    if (scores[i] > min_score) candidates.push_back(i);
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  const size_t limit = std::min<size_t>(std::max(max_results, 0), scores.size());
  std::vector<int> kept;
  for (const int c : candidates) {
    if (kept.size() >= limit) break;
    const bool suppressed = std::any_of(kept.rbegin(), kept.rend(), [&](int k) {
      return IntersectionOverUnion(boxes, c, k) > iou_threshold;
    });
    if (!suppressed) kept.push_back(c);
  }
  return kept;
}

}  // namespace gaia
