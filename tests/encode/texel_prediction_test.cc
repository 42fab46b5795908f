// texel_prediction.h: ItemsAbove names the item on the texel right above (a brute-force search
// of the grid agrees), the residuals decode to the same values bit for bit at 8, 10 and 16 bits
// (wrapping values included), and a plane sampled on a full grid leaves residuals of 0 wherever
// the item has a left neighbour and items above both (the plane predictor).
#include "core/encode/texel_prediction.h"

#include <vector>

#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

// A random increasing subset of a T×T grid.
std::vector<int> RandomTexels(int t, double keep, SplitMix64& rng) {
  std::vector<int> texel;
  for (int i = 0; i < t * t; ++i) {
    if (rng.Uniform() < keep) texel.push_back(i);
  }
  return texel;
}

TEST(TexelPrediction, ItemsAboveNamesTheItemOnTheTexelAbove) {
  SplitMix64 rng(3);
  const int t = 37;
  const std::vector<int> texel = RandomTexels(t, 0.6, rng);
  const std::vector<int> above = ItemsAbove(texel, t);
  std::vector<int> item_of(t * t, -1);
  for (size_t k = 0; k < texel.size(); ++k) item_of[texel[k]] = static_cast<int>(k);
  int found = 0;
  for (size_t k = 0; k < texel.size(); ++k) {
    const int want = texel[k] >= t ? item_of[texel[k] - t] : -1;
    ASSERT_EQ(above[k], want) << k;
    found += want >= 0;
  }
  EXPECT_GT(found, static_cast<int>(texel.size()) / 3);
}

TEST(TexelPrediction, ResidualsDecodeBitForBit) {
  SplitMix64 rng(5);
  const int t = 50;
  const std::vector<int> texel = RandomTexels(t, 0.7, rng);
  const std::vector<int> above = ItemsAbove(texel, t);
  const size_t n = texel.size();
  for (int bits : {10, 16}) {
    std::vector<uint16_t> a(n), z(n), back(n);
    for (uint16_t& v : a) v = static_cast<uint16_t>(rng.NextU64() & ((1u << bits) - 1));
    a[1] = static_cast<uint16_t>((1u << bits) - 1);  // wraps against its neighbours
    a[2] = 0;
    PredictResiduals(a, above, bits, z);
    for (uint16_t v : z) ASSERT_LT(v, 1u << bits);
    ReconstructFromResiduals(z, above, bits, back);
    EXPECT_EQ(back, a) << bits;
  }
  std::vector<uint8_t> a(n), z(n), back(n);
  for (uint8_t& v : a) v = static_cast<uint8_t>(rng.NextU64());
  PredictResiduals(a, above, z);
  ReconstructFromResiduals(z, above, back);
  EXPECT_EQ(back, a);
}

TEST(TexelPrediction, EscapedResidualsComeBackAndMissingEscapesAreCaught) {
  const std::vector<uint16_t> z = {0, 254, 255, 256, 1023, 65535, 7};
  std::vector<uint8_t> plane(z.size());
  std::vector<uint16_t> escapes;
  for (size_t k = 0; k < z.size(); ++k) PutEscaped(z[k], plane[k], escapes);
  EXPECT_EQ(plane, (std::vector<uint8_t>{0, 254, 255, 255, 255, 255, 7}));
  EXPECT_EQ(escapes, (std::vector<uint16_t>{0, 1, 768, 65280}));
  std::vector<uint16_t> back(z.size());
  size_t next = 0;
  ASSERT_TRUE(GetEscaped(plane, escapes, next, back));
  EXPECT_EQ(back, z);
  EXPECT_EQ(next, escapes.size());
  next = 0;
  EXPECT_FALSE(GetEscaped(plane, std::span<const uint16_t>(escapes).first(3), next, back));
}

// The inline steps the fast encoders use are PredictResiduals' own: one pass over an item's
// fields with AboveIndex/AboveMask/ZigZag gives the same residuals.
TEST(TexelPrediction, TheInlineStepsGiveTheReferenceResiduals) {
  SplitMix64 rng(9);
  const int t = 40;
  const std::vector<int> texel = RandomTexels(t, 0.6, rng);
  const std::vector<int> above = ItemsAbove(texel, t);
  std::vector<uint16_t> a(texel.size()), want(texel.size());
  for (uint16_t& v : a) v = static_cast<uint16_t>(rng.NextU64());
  PredictResiduals(a, above, 16, want);
  uint32_t previous = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const uint32_t v = (a[k] - (a[AboveIndex(above[k])] & AboveMask(above[k], 0xFFFF))) & 0xFFFF;
    ASSERT_EQ(ZigZag((v - previous) & 0xFFFF, 16), want[k]) << k;
    ASSERT_EQ(UnZigZag(want[k]) & 0xFFFF, (v - previous) & 0xFFFF) << k;
    previous = v;
  }
}

TEST(TexelPrediction, APlaneLeavesZeroResidualsInside) {
  const int t = 20;
  std::vector<int> texel(t * t);
  for (int i = 0; i < t * t; ++i) texel[i] = i;
  const std::vector<int> above = ItemsAbove(texel, t);
  std::vector<uint16_t> a(t * t), z(t * t);
  for (int i = 0; i < t; ++i) {
    for (int j = 0; j < t; ++j) a[i * t + j] = static_cast<uint16_t>(30000 + 37 * i - 101 * j);
  }
  PredictResiduals(a, above, 16, z);
  for (int i = 1; i < t; ++i) {
    for (int j = 1; j < t; ++j) ASSERT_EQ(z[i * t + j], 0) << i << "," << j;
  }
  // Row 1 starts from row 0, whose v are the raw values (no item above them).
  EXPECT_NE(z[t], 0);
}

}  // namespace
}  // namespace gaia
