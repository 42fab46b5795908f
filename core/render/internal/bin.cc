#include "core/render/internal/bin.h"

#include <algorithm>
#include <array>
#include <utility>

namespace gaia::render_internal {

void RadixSortPairs(std::vector<uint32_t>& keys, std::vector<int32_t>& values,
                    std::vector<uint32_t>& keys_tmp, std::vector<int32_t>& values_tmp) {
  constexpr int kBits = 8, kBuckets = 1 << kBits;
  const size_t n = keys.size();
  keys_tmp.resize(n);
  values_tmp.resize(n);
  for (int shift = 0; shift < 32; shift += kBits) {
    std::array<size_t, kBuckets> count{};
    for (uint32_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    if (std::any_of(count.begin(), count.end(), [n](size_t c) { return c == n; })) continue;
    size_t sum = 0;
    for (size_t& c : count) sum += std::exchange(c, sum);
    for (size_t i = 0; i < n; ++i) {
      const size_t dst = count[(keys[i] >> shift) & (kBuckets - 1)]++;
      keys_tmp[dst] = keys[i];
      values_tmp[dst] = values[i];
    }
    keys.swap(keys_tmp);
    values.swap(values_tmp);
  }
}

void BinSplats(const ProjectedSplats& s, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists) {
  scratch.keys.clear();
  scratch.order.clear();
  for (int i = 0; i < n; ++i) {
    if (s.rects[i].x1 > s.rects[i].x0) {
      scratch.keys.push_back(s.depth_keys[i]);
      scratch.order.push_back(i);
    }
  }
  RadixSortPairs(scratch.keys, scratch.order, scratch.keys_tmp, scratch.order_tmp);

  const int num_tiles = tiles_x * tiles_y;
  const int workers = pool.num_threads();
  const int64_t visible = static_cast<int64_t>(scratch.order.size());
  scratch.counts.resize(workers);
  auto chunk = [&](int w) {  // contiguous, depth-ordered slice of the sorted splats
    return std::pair<int64_t, int64_t>{visible * w / workers, visible * (w + 1) / workers};
  };
  auto for_each_tile = [&](int32_t i, auto&& fn) {
    const TileRect r = s.rects[i];
    for (int ty = r.y0; ty < r.y1; ++ty) {
      for (int tx = r.x0; tx < r.x1; ++tx) fn(ty * tiles_x + tx);
    }
  };
  pool.ParallelFor(workers, [&](int w, int) {
    std::vector<int64_t>& count = scratch.counts[w];
    count.assign(num_tiles, 0);
    const auto [begin, end] = chunk(w);
    for (int64_t k = begin; k < end; ++k) for_each_tile(scratch.order[k], [&](int t) { ++count[t]; });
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
      const int32_t i = scratch.order[k];
      for_each_tile(i, [&](int t) { lists.entries[cursor[t]++] = i; });
    }
  });
}

}  // namespace gaia::render_internal
