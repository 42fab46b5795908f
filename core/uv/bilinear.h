// File: bilinear.h
//
// I(A, t) of Eq. 7: bilinear sampling of an R×R UV map with torch grid_sample semantics
// (align_corners = False, zero padding): uv = (u, v) lands at texel coordinates
// x = u·R − 0.5 (column), y = v·R − 0.5 (row, row i ↔ v), and reads the four surrounding
// texel centres; taps outside the map contribute zero.
//
// When the map has the bindings' resolution, a binding sits exactly on a texel centre and the
// sample is that texel (one tap of weight 1).
#pragma once

#include <array>
#include <vector>

#include "core/uv/uv_bindings.h"
#include "core/util/math.h"

namespace gaia {

struct BilinearTaps {
  std::array<int, 4> texel{};     // i·R + j; 0 for taps outside the map
  std::array<float, 4> weight{};  // 0 for taps outside the map
};

// Taps at uv for an R×R map. `uv_texels` is uv·R (the texel coordinate before the −0.5 shift),
// given in double so that texel centres of a same-resolution grid stay exact.
BilinearTaps BilinearTapsAt(const Vec2d& uv_texels, int map_resolution);

// Taps of every binding (its texel centre) on an R×R map.
std::vector<BilinearTaps> BindingTaps(const UvBindings& bindings, int map_resolution);

// Reference sampler: channel c of a texel-major [R, R, C] map at uv (in [0, 1]²), plain loops.
float SampleBilinearReference(const std::vector<float>& map, int map_resolution, int channels,
                              int channel, const Vec2d& uv);

}  // namespace gaia
