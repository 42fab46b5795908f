// File: render_types.h
//
// Options and outputs shared by the reference and the fast splatting renderers.
#pragma once

#include <vector>

#include "core/util/math.h"

namespace gaia {

struct RenderOptions {
  Vec3f background = Vec3f(1, 1, 1);
  int sh_degree = -1;        // −1: the cloud's degree; else min(this, cloud degree)
  bool antialiased = false;  // gsplat "antialiased": opacity × sqrt(max(0.005², det Σ / det(Σ + 0.3 I)))
  bool depth = false;        // also output Σ_i α_i T_i z_i (accumulated camera-space depth)
};

// Images are row-major, row 0 at the top; rgb is interleaved [H, W, 3].
struct RenderOutput {
  int width = 0, height = 0;
  std::vector<float> rgb;    // [H, W, 3] C + T·background
  std::vector<float> alpha;  // [H, W] 1 − T
  std::vector<float> depth;  // [H, W] when RenderOptions::depth, else empty

  void Resize(int w, int h, bool with_depth) {
    width = w;
    height = h;
    rgb.resize(static_cast<size_t>(w) * h * 3);
    alpha.resize(static_cast<size_t>(w) * h);
    depth.resize(with_depth ? static_cast<size_t>(w) * h : 0);
  }
};

}  // namespace gaia
