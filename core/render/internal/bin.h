// File: bin.h (internal to the fast renderer)
//
// Tile binning without sorting instances: the visible splats are radix-sorted by depth once,
// then scattered in that order into per-tile lists (count → prefix sum → fill), so every tile's
// list comes out front to back (splatting.md §4 trick 1). Ties in depth keep input order, as a
// stable sort by (tile, depth) would.
#pragma once

#include <array>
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

// Reusable scratch of BinSplats (sized on first use, then kept).
struct BinScratch {
  std::vector<SortItem> items, items_tmp;    // visible splats, sorted front to back
  std::vector<std::vector<int64_t>> counts;  // per worker, per tile
  std::vector<std::array<size_t, 256>> digit_counts;  // per worker, per radix digit
};

// Builds lists for a tiles_x × tiles_y grid from the splats with a nonempty tile rectangle.
void BinSplats(const ProjectedSplats& splats, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists);

// LSD radix sort by key, stable, 8-bit digits; skips digit passes that all keys share. Each
// pass is split across the pool: per-worker digit histograms of contiguous slices, then each
// worker scatters its slice behind the slices before it (which keeps the sort stable).
void RadixSort(std::vector<SortItem>& items, std::vector<SortItem>& tmp,
               std::vector<std::array<size_t, 256>>& count, ThreadPool& pool);

}  // namespace gaia::render_internal
