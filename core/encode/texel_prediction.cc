#include "core/encode/texel_prediction.h"

namespace gaia {
namespace {

template <typename T>
void Predict(std::span<const T> a, std::span<const int> above, int bits, std::span<T> z) {
  const uint32_t mask = (1u << bits) - 1;
  uint32_t previous = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const uint32_t up = a[AboveIndex(above[k])] & AboveMask(above[k], mask);
    const uint32_t v = (a[k] - up) & mask;
    z[k] = static_cast<T>(ZigZag((v - previous) & mask, bits));
    previous = v;
  }
}

template <typename T>
void Reconstruct(std::span<const T> z, std::span<const int> above, int bits, std::span<T> a) {
  const uint32_t mask = (1u << bits) - 1;
  uint32_t v = 0;
  for (size_t k = 0; k < z.size(); ++k) {
    v = (v + UnZigZag(z[k])) & mask;
    const uint32_t up = a[AboveIndex(above[k])] & AboveMask(above[k], mask);
    a[k] = static_cast<T>((v + up) & mask);
  }
}

}  // namespace

std::vector<int> ItemsAbove(std::span<const int> texel, int resolution) {
  std::vector<int> above(texel.size(), -1);
  size_t p = 0;
  for (size_t k = 0; k < texel.size(); ++k) {
    const int64_t target = static_cast<int64_t>(texel[k]) - resolution;
    if (target < 0) continue;
    while (p < k && texel[p] < target) ++p;
    if (p < k && texel[p] == target) above[k] = static_cast<int>(p);
  }
  return above;
}

std::vector<int> SubsetItemsAbove(std::span<const int> texel, std::span<const int> subset, int resolution) {
  std::vector<int> subset_texel(subset.size());
  for (size_t i = 0; i < subset.size(); ++i) subset_texel[i] = texel[static_cast<size_t>(subset[i])];
  return ItemsAbove(subset_texel, resolution);
}

void PredictResiduals(std::span<const uint16_t> a, std::span<const int> above, int bits, std::span<uint16_t> z) {
  Predict(a, above, bits, z);
}
void PredictResiduals(std::span<const uint8_t> a, std::span<const int> above, std::span<uint8_t> z) {
  Predict(a, above, 8, z);
}
void ReconstructFromResiduals(std::span<const uint16_t> z, std::span<const int> above, int bits,
                              std::span<uint16_t> a) {
  Reconstruct(z, above, bits, a);
}
void ReconstructFromResiduals(std::span<const uint8_t> z, std::span<const int> above, std::span<uint8_t> a) {
  Reconstruct(z, above, 8, a);
}

bool GetEscaped(std::span<const uint8_t> plane, std::span<const uint16_t> escapes, size_t& next,
                std::span<uint16_t> z) {
  for (size_t k = 0; k < plane.size(); ++k) {
    if (plane[k] < 255) {
      z[k] = plane[k];
    } else {
      if (next >= escapes.size()) return false;
      z[k] = static_cast<uint16_t>(255 + escapes[next++]);
    }
  }
  return true;
}

}  // namespace gaia
