// File: raster.h (internal to the fast renderer)
//
// One 16×16 tile of the 3DGS blend (splatting.md §1.4) over its front-to-back list. Per tile
// row, the splats whose α ≥ 1/255 ellipse crosses the row are kept (an exact test: a dropped
// splat has α < 1/255 at every pixel centre of the row, up to a 0.5 px safety margin); the row
// is then blended with SIMD across pixels. Kernels: AVX2 (two 8-pixel halves per row, blended
// together for instruction-level parallelism) and AVX-512 (the 16-pixel row in one vector),
// chosen at run time.
#pragma once

#include <vector>

#include "core/render/internal/splats.h"
#include "core/render/render_types.h"

namespace gaia::render_internal {

struct RasterJob {
  const ProjectedSplats* splats = nullptr;
  const TileLists* lists = nullptr;
  int width = 0, height = 0;
  Vec3f background = Vec3f::Ones();
  RenderOutput* out = nullptr;
};

// Per-worker scratch: the tile's splats gathered contiguously, then one row's survivors.
struct RasterScratch {
  struct Soa {
    std::vector<float> f[15];  // the tile gather has 15 fields; a 4-row band needs 14
    void Reserve(size_t n) {
      for (auto& v : f) {
        if (v.size() < n) v.resize(n);
      }
    }
  };
  Soa tile, row;

  // Room for a tile list of n splats plus the kernels' vector padding.
  void Reserve(size_t n) {
    tile.Reserve(n + 2 * kTileSize);
    row.Reserve(n + 2 * kTileSize);
  }
};

using RasterTileFn = void (*)(const RasterJob& job, int tile, RasterScratch& scratch);

RasterTileFn RasterTileAvx2();
RasterTileFn RasterTileAvx512();  // only call when CpuHasAvx512()
bool CpuHasAvx512();

}  // namespace gaia::render_internal
