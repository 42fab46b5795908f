// File: splats.h (internal to the fast renderer)
//
// The per-frame data that flows between the fast renderer's stages: projected splats (one
// record per input Gaussian) and the tile lists built from them.
#pragma once

#include <cstdint>
#include <vector>

#include "core/render/render_constants.h"

namespace gaia::render_internal {

// What the raster reads of one splat: one cache line (the raster gathers records by index, so
// a record split across two lines costs two misses).
struct alignas(64) SplatRecord {
  float u, v;                       // centre in pixels
  float conic_a, conic_b, conic_c;  // inverse 2D covariance (A, B, C)
  float level;                      // L = 2(ln o − ln(1/255)): α ≥ 1/255 ⇔ dᵀ·conic·d ≤ L
  float log_opacity;                // ln o (o with the antialiasing compensation)
  float r, g, b;                    // SH colour, max(c + 0.5, 0)
  float depth;                      // camera-space z
  float inv_a;                      // 1/A
  float det;                        // AC − B² (= 1/det Σ2D)
  float y_lo, y_hi;                 // vertical extent of the α ≥ 1/255 ellipse: v ∓ sqrt(L·Σ2D_yy)
  float pad;
};
static_assert(sizeof(SplatRecord) == 64);

// Tile rectangle [x0, x1) × [y0, y1); empty for a culled splat.
struct TileRect {
  int16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Output of Preprocess, indexed by input Gaussian.
struct ProjectedSplats {
  std::vector<SplatRecord> records;
  std::vector<TileRect> rects;
  std::vector<uint32_t> depth_keys;  // float bits of depth (positive, so order-preserving)

  void Resize(int n) {
    records.resize(n);
    rects.resize(n);
    depth_keys.resize(n);
  }
};

// Per-tile front-to-back lists: tile t holds splat indices entries[offsets[t] .. offsets[t+1]).
struct TileLists {
  int tiles_x = 0, tiles_y = 0;
  std::vector<int64_t> offsets;  // [tiles + 1]
  std::vector<int32_t> entries;  // splat indices
};

}  // namespace gaia::render_internal
