#include "core/render/internal/bin.h"

#include <algorithm>
#include <array>
#include <utility>

namespace gaia::render_internal {

void RadixSort(std::vector<SortItem>& items, std::vector<SortItem>& tmp,
               std::vector<std::array<size_t, 256>>& count, ThreadPool& pool) {
  constexpr int kBits = 8, kBuckets = 1 << kBits;
  const size_t n = items.size();
  const int workers = pool.num_threads();
  tmp.resize(n);
  count.resize(workers);
  auto slice = [&](int w) { return std::pair<size_t, size_t>{n * w / workers, n * (w + 1) / workers}; };
  for (int shift = 0; shift < 32; shift += kBits) {
    auto digit = [shift](const SortItem& item) { return (item.key >> shift) & (kBuckets - 1); };
    pool.ParallelFor(workers, [&](int w, int) {
      count[w].fill(0);
      const auto [begin, end] = slice(w);
      for (size_t i = begin; i < end; ++i) ++count[w][digit(items[i])];
    });
    size_t sum = 0;
    bool one_bucket = false;
    for (int d = 0; d < kBuckets; ++d) {
      size_t bucket = 0;
      for (int w = 0; w < workers; ++w) bucket += count[w][d];
      one_bucket = one_bucket || bucket == n;
      for (int w = 0; w < workers; ++w) sum += std::exchange(count[w][d], sum);
    }
    if (one_bucket) continue;  // every key has this digit: the pass would not move anything
    pool.ParallelFor(workers, [&](int w, int) {
      const auto [begin, end] = slice(w);
      for (size_t i = begin; i < end; ++i) tmp[count[w][digit(items[i])]++] = items[i];
    });
    items.swap(tmp);
  }
}

void BinSplats(const ProjectedSplats& s, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists) {
  scratch.items.clear();
  for (int i = 0; i < n; ++i) {
    if (s.rects[i].x1 > s.rects[i].x0) scratch.items.push_back({s.depth_keys[i], i, s.rects[i]});
  }
  RadixSort(scratch.items, scratch.items_tmp, scratch.digit_counts, pool);

  const int num_tiles = tiles_x * tiles_y;
  const int workers = pool.num_threads();
  const int64_t visible = static_cast<int64_t>(scratch.items.size());
  scratch.counts.resize(workers);
  auto chunk = [&](int w) {  // contiguous, depth-ordered slice of the sorted splats
    return std::pair<int64_t, int64_t>{visible * w / workers, visible * (w + 1) / workers};
  };
  auto for_each_tile = [&](const TileRect& r, auto&& fn) {
    for (int ty = r.y0; ty < r.y1; ++ty) {
      for (int tx = r.x0; tx < r.x1; ++tx) fn(ty * tiles_x + tx);
    }
  };
  pool.ParallelFor(workers, [&](int w, int) {
    std::vector<int64_t>& count = scratch.counts[w];
    count.assign(num_tiles, 0);
    const auto [begin, end] = chunk(w);
    for (int64_t k = begin; k < end; ++k) for_each_tile(scratch.items[k].rect, [&](int t) { ++count[t]; });
  });
  // Tile t's list: worker 0's part, then worker 1's, ...: depth order is kept.
  lists.tiles_x = tiles_x;
  lists.tiles_y = tiles_y;
  lists.offsets.resize(num_tiles + 1);
  int64_t total = 0;
  for (int t = 0; t < num_tiles; ++t) {
    lists.offsets[t] = total;
    for (int w = 0; w < workers; ++w) {
      const int64_t count = scratch.counts[w][t];
      scratch.counts[w][t] = total;  // becomes worker w's write cursor in tile t
      total += count;
    }
  }
  lists.offsets[num_tiles] = total;
  lists.entries.resize(total);
  pool.ParallelFor(workers, [&](int w, int) {
    std::vector<int64_t>& cursor = scratch.counts[w];
    const auto [begin, end] = chunk(w);
    for (int64_t k = begin; k < end; ++k) {
      const SortItem& item = scratch.items[k];
      for_each_tile(item.rect, [&](int t) { lists.entries[cursor[t]++] = item.index; });
    }
  });
}

}  // namespace gaia::render_internal
