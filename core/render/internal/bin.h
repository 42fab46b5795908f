// File: bin.h (internal to the fast renderer)
//
// Tile binning without sorting instances: the visible splats are radix-sorted by depth once,
// then scattered in that order into per-tile lists (count → prefix sum → fill), so every tile's
// list comes out front to back (splatting.md §4 trick 1). Ties in depth keep input order, as a
// stable sort by (tile, depth) would.
#pragma once

#include <cstdint>
#include <vector>

#include "core/render/internal/splats.h"
#include "core/util/parallel.h"

namespace gaia::render_internal {

// A visible splat as the sort moves it: depth key, index, and its tile rectangle (carried so the
// binning passes read it sequentially instead of gathering it by index).
struct SortItem {
  uint32_t key;
  int32_t index;
  TileRect rect;
};

// Reusable scratch of RadixSort (sized on first use, then kept).
struct RadixScratch {
  std::vector<SortItem> tmp;
  std::vector<uint32_t> hist[2];  // digit counts per (scattering task, destination slice, digit)
  std::vector<uint64_t> cursor;   // per (slice, digit) write position
};

// Reusable scratch of BinSplats.
struct BinScratch {
  std::vector<SortItem> items;                 // visible splats, sorted front to back
  std::vector<std::vector<int64_t>> counts;    // per task, per tile
  std::vector<int64_t> visible;                // per task: visible splats of its input slice
  std::vector<uint32_t> key_min, key_max;      // per task
  RadixScratch radix;
};

// Builds lists for a tiles_x × tiles_y grid from the splats with a nonempty tile rectangle.
void BinSplats(const ProjectedSplats& splats, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists);

// Stable LSD radix sort by key, for keys below 2^key_bits: ⌈key_bits / 11⌉ passes of 11-bit
// digits. The array is split into one contiguous slice per pool task; each task scatters its
// slice behind the slices before it (stable) and counts the next pass's digits as it writes.
void RadixSort(std::vector<SortItem>& items, int key_bits, ThreadPool& pool, RadixScratch& scratch);

}  // namespace gaia::render_internal
