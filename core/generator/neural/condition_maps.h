// File: condition_maps.h
//
// AGORA's identity condition as each synthesis conv sees it (flame-and-uv-gaussians.md §3;
// AGORA SynthesisLayer with use_concat): the C-channel UV displacement map D [S, S, C] (HWC) is,
// for every conv input resolution r,
//
//   D_r = bilinear(D, r×r)          torch interpolate, align_corners False, no antialias:
//                                   src = (dst + ½)·S/r − ½ clamped at 0, taps ⌊src⌋, ⌊src⌋+1
//                                   (the last clamped to S − 1)
//   Ĉ_r = D_r / √(mean((D_r − mean D_r)²) + 1e-8)     (mean over all r·r·C values; not centred)
//
// and Ĉ_r is concatenated after the layer's features ([x | Ĉ_r], HWC). Computed once per
// identity for r = 4, 8, …, S.
//
//   ConditionMaps c = MakeConditionMaps(d.data(), 256, 3);
//   const float* c16 = c.at(16);    // [16, 16, 3]
#pragma once

#include <vector>

namespace gaia {

struct ConditionMaps {
  int channels = 0;
  std::vector<int> resolutions;            // 4, 8, …, S
  std::vector<std::vector<float>> maps;    // Ĉ_r, [r, r, channels] each
  const float* at(int resolution) const;   // null when absent
};

// torch's bilinear resize (align_corners False, no antialias) of src [s, s, c] to out [r, r, c].
void ResizeBilinear(const float* src, int s, int c, int r, float* out);

// d [s, s, c] with s a power of two ≥ 4.
ConditionMaps MakeConditionMaps(const float* d, int s, int c);

}  // namespace gaia
