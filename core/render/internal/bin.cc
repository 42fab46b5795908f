#include "core/render/internal/bin.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <utility>

namespace gaia::render_internal {
namespace {

constexpr int kDigitBits = 11, kBuckets = 1 << kDigitBits;

// Which task's slice position p of an n-item array is in: ⌊p·m / 2^32⌋ with m = ⌊tasks·2^32/n⌋,
// nondecreasing in p and below `tasks`, so every slice is one contiguous range.
class Slices {
 public:
  Slices(size_t n, int tasks) : n_(n), mult_(n > 0 ? (uint64_t{static_cast<uint32_t>(tasks)} << 32) / n : 0) {}
  int Owner(size_t p) const { return static_cast<int>((p * mult_) >> 32); }
  // First position of slice s (= n when s and the slices after it are empty).
  size_t Begin(int s) const {
    size_t lo = 0, hi = n_;
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      if (Owner(mid) < s) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo;
  }

 private:
  size_t n_;
  uint64_t mult_;
};

uint32_t Digit(uint32_t key, int pass) { return (key >> (kDigitBits * pass)) & (kBuckets - 1); }

}  // namespace

void RadixSort(std::vector<SortItem>& items, int key_bits, ThreadPool& pool, RadixScratch& s) {
  const size_t n = items.size();
  const int tasks = pool.num_threads();
  const int passes = (key_bits + kDigitBits - 1) / kDigitBits;
  if (passes == 0 || n < 2) return;
  const Slices slices(n, tasks);
  auto hist_at = [&](std::vector<uint32_t>& h, int task, int slice, uint32_t digit) -> uint32_t& {
    return h[(static_cast<size_t>(task) * tasks + slice) * kBuckets + digit];
  };
  s.tmp.resize(n);
  s.cursor.resize(static_cast<size_t>(tasks) * kBuckets);
  for (auto& h : s.hist) h.assign(static_cast<size_t>(tasks) * tasks * kBuckets, 0);
  pool.ParallelFor(tasks, [&](int w, int) {  // the first pass's digits, slice by slice
    for (size_t p = slices.Begin(w), end = slices.Begin(w + 1); p < end; ++p) {
      ++hist_at(s.hist[0], w, w, Digit(items[p].key, 0));
    }
  });
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<uint32_t>& hist = s.hist[pass & 1];
    std::vector<uint32_t>& next = s.hist[(pass + 1) & 1];
    const bool counts_next = pass + 1 < passes;
    // Digit d of slice o goes after every smaller digit, then after d of the slices before o.
    uint64_t sum = 0;
    for (int d = 0; d < kBuckets; ++d) {
      for (int o = 0; o < tasks; ++o) {
        s.cursor[static_cast<size_t>(o) * kBuckets + d] = sum;
        for (int src = 0; src < tasks; ++src) sum += hist_at(hist, src, o, d);
      }
    }
    if (counts_next && pass > 0) std::fill(next.begin(), next.end(), 0u);
    pool.ParallelFor(tasks, [&](int o, int) {
      uint64_t* cursor = &s.cursor[static_cast<size_t>(o) * kBuckets];
      for (size_t p = slices.Begin(o), end = slices.Begin(o + 1); p < end; ++p) {
        const SortItem item = items[p];
        const uint64_t q = cursor[Digit(item.key, pass)]++;
        s.tmp[q] = item;
        if (counts_next) ++hist_at(next, o, slices.Owner(q), Digit(item.key, pass + 1));
      }
    });
    items.swap(s.tmp);
  }
}

void BinSplats(const ProjectedSplats& s, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists) {
  const int tasks = pool.num_threads();
  auto input_slice = [&](int w) { return std::pair<int, int>{static_cast<int>(int64_t{n} * w / tasks),
                                                             static_cast<int>(int64_t{n} * (w + 1) / tasks)}; };
  auto visible = [&](int i) { return s.rects[i].x1 > s.rects[i].x0; };
  scratch.visible.resize(tasks);
  scratch.key_min.resize(tasks);
  scratch.key_max.resize(tasks);
  pool.ParallelFor(tasks, [&](int w, int) {  // visible splats and their key range, per slice
    int64_t count = 0;
    uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
    for (auto [i, end] = input_slice(w); i < end; ++i) {
      if (!visible(i)) continue;
      ++count;
      lo = std::min(lo, s.depth_keys[i]);
      hi = std::max(hi, s.depth_keys[i]);
    }
    scratch.visible[w] = count;
    scratch.key_min[w] = lo;
    scratch.key_max[w] = hi;
  });
  int64_t total_visible = 0;
  uint32_t key_min = std::numeric_limits<uint32_t>::max(), key_max = 0;
  for (int w = 0; w < tasks; ++w) {
    total_visible += std::exchange(scratch.visible[w], total_visible);  // becomes the write offset
    key_min = std::min(key_min, scratch.key_min[w]);
    key_max = std::max(key_max, scratch.key_max[w]);
  }
  // Depth keys are float bits of positive depths (order-preserving); relative to the nearest
  // they need only as many bits as the frame's depth range spans.
  const int key_bits = total_visible > 0 ? std::bit_width(key_max - key_min) : 0;
  scratch.items.resize(total_visible);
  pool.ParallelFor(tasks, [&](int w, int) {
    SortItem* out = scratch.items.data() + scratch.visible[w];
    for (auto [i, end] = input_slice(w); i < end; ++i) {
      if (visible(i)) *out++ = {s.depth_keys[i] - key_min, i, s.rects[i]};
    }
  });
  RadixSort(scratch.items, key_bits, pool, scratch.radix);

  const int num_tiles = tiles_x * tiles_y;
  scratch.counts.resize(tasks);
  auto chunk = [&](int w) {  // contiguous, depth-ordered slice of the sorted splats
    return std::pair<int64_t, int64_t>{total_visible * w / tasks, total_visible * (w + 1) / tasks};
  };
  auto for_each_tile = [&](const TileRect& r, auto&& fn) {
    for (int ty = r.y0; ty < r.y1; ++ty) {
      for (int tx = r.x0; tx < r.x1; ++tx) fn(ty * tiles_x + tx);
    }
  };
  pool.ParallelFor(tasks, [&](int w, int) {
    std::vector<int64_t>& count = scratch.counts[w];
    count.assign(num_tiles, 0);
    const auto [begin, end] = chunk(w);
    for (int64_t k = begin; k < end; ++k) for_each_tile(scratch.items[k].rect, [&](int t) { ++count[t]; });
  });
  // Tile t's list: task 0's part, then task 1's, ...: depth order is kept.
  lists.tiles_x = tiles_x;
  lists.tiles_y = tiles_y;
  lists.offsets.resize(num_tiles + 1);
  int64_t total = 0;
  for (int t = 0; t < num_tiles; ++t) {
    lists.offsets[t] = total;
    for (int w = 0; w < tasks; ++w) {
      const int64_t count = scratch.counts[w][t];
      scratch.counts[w][t] = total;  // becomes task w's write cursor in tile t
      total += count;
    }
  }
  lists.offsets[num_tiles] = total;
  lists.entries.resize(total);
  pool.ParallelFor(tasks, [&](int w, int) {
    std::vector<int64_t>& cursor = scratch.counts[w];
    const auto [begin, end] = chunk(w);
    for (int64_t k = begin; k < end; ++k) {
      const SortItem& item = scratch.items[k];
      for_each_tile(item.rect, [&](int t) { lists.entries[cursor[t]++] = item.index; });
    }
  });
}

}  // namespace gaia::render_internal
