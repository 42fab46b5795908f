// File: bin.h (internal to the fast renderer)
//
// Tile binning without sorting instances: the visible splats are radix-sorted by depth once,
// then scattered in that order into per-tile lists (count → prefix sum → fill), so every tile's
// list comes out front to back (splatting.md §4 trick 1). Ties in depth keep input order, as a
// stable sort by (tile, depth) would.
#pragma once

#include <vector>

#include "core/render/internal/splats.h"
#include "core/util/parallel.h"

namespace gaia::render_internal {

// Reusable scratch of BinSplats (sized on first use, then kept).
struct BinScratch {
  std::vector<uint32_t> keys, keys_tmp;
  std::vector<int32_t> order, order_tmp;
  std::vector<std::vector<int64_t>> counts;  // per worker, per tile
};

// Builds lists for a tiles_x × tiles_y grid from the splats with a nonempty tile rectangle.
void BinSplats(const ProjectedSplats& splats, int n, int tiles_x, int tiles_y, ThreadPool& pool,
               BinScratch& scratch, TileLists& lists);

// LSD radix sort of (keys, values) by key, stable; skips digit passes that all keys share.
void RadixSortPairs(std::vector<uint32_t>& keys, std::vector<int32_t>& values,
                    std::vector<uint32_t>& keys_tmp, std::vector<int32_t>& values_tmp);

}  // namespace gaia::render_internal
