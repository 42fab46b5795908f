// The fast renderer's depth sort (render_internal::RadixSort) against std::stable_sort: the same
// keys in the same order, ties in input order, for key widths that need 0–3 digit passes, sizes
// around the slice boundaries, and several task counts.
#include <algorithm>
#include <vector>

#include "core/render/internal/bin.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia::render_internal {
namespace GAIA_TEST_FILE {

std::vector<SortItem> RandomItems(int n, int key_bits, int distinct, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<uint32_t> pool(distinct);  // few distinct keys → many ties
  for (uint32_t& k : pool) k = key_bits == 0 ? 0 : static_cast<uint32_t>(rng.NextU64() >> (64 - key_bits));
  std::vector<SortItem> items(n);
  for (int i = 0; i < n; ++i) {
    items[i].key = pool[rng.NextU64() % distinct];
    items[i].index = i;
    items[i].rect = {static_cast<int16_t>(i % 7), 0, static_cast<int16_t>(i % 7 + 1), 1};
  }
  return items;
}

TEST(RadixSort, MatchesStableSortForEveryKeyWidthSizeAndTaskCount) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    RadixScratch scratch;
    for (int key_bits : {0, 1, 5, 11, 12, 22, 23, 32}) {
      for (int n : {0, 1, 2, 3, 17, 1000, 100003}) {
        for (int distinct : {1, 3, 100000}) {
          std::vector<SortItem> items = RandomItems(n, key_bits, distinct, 977 * n + key_bits + distinct);
          std::vector<SortItem> expected = items;
          std::stable_sort(expected.begin(), expected.end(),
                           [](const SortItem& a, const SortItem& b) { return a.key < b.key; });
          RadixSort(items, key_bits, pool, scratch);
          ASSERT_EQ(items.size(), expected.size());
          for (size_t i = 0; i < items.size(); ++i) {
            ASSERT_EQ(items[i].key, expected[i].key) << "threads " << threads << " bits " << key_bits << " n " << n << " at " << i;
            ASSERT_EQ(items[i].index, expected[i].index) << "threads " << threads << " bits " << key_bits << " n " << n << " at " << i;
            ASSERT_EQ(items[i].rect.x0, expected[i].rect.x0);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace gaia::render_internal
