// File: texel_prediction.h
//
// The prediction GAUSSIANS_Q codes its integer fields with (docs/gaussian-buffers.md, "Byte
// layout"). Items (Gaussians, or the dynamic ones among them) sit on texels of the T×T UV grid
// in increasing texel order, so a surface's neighbours are neighbours in the array. A w-bit field
// a[0..n) is coded, modulo 2^w, as two differences:
//
//   vertical    v[k] = a[k] − a[above(k)]      (a[k] where no comparable item sits above)
//   horizontal  e[k] = v[k] − v[k − 1]          (v[−1] = 0)
//
// and e is zigzagged (0, −1, 1, −2, … → 0, 1, 2, 3, …) so that small residuals of either sign
// are small numbers. Where k − 1 is the left neighbour and both have items above, e is the
// plane predictor's residual a − (L + U − UL), which is ~0 on a smooth surface. Decoding is a
// running sum of e, then a[k] = v[k] + a[above(k)] in increasing k (above(k) < k).
//
//   std::vector<int> above = ItemsAbove(texel, resolution);
//   PredictResiduals(a, above, 16, z);      // encoder
//   ReconstructFromResiduals(z, above, 16, a);   // decoder: a again, bit for bit
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace gaia {

// [n] for each item the index of the item on the texel right above it (texel − T, same column),
// or −1. `texel` increasing; only earlier items are ever named (above(k) < k).
std::vector<int> ItemsAbove(std::span<const int> texel, int resolution);

// The zigzagged residuals z[k] of the w-bit values a (w ≤ 16) given `above` (entries −1 or < k).
void PredictResiduals(std::span<const uint16_t> a, std::span<const int> above, int bits, std::span<uint16_t> z);
void PredictResiduals(std::span<const uint8_t> a, std::span<const int> above, std::span<uint8_t> z);

// The inverse: the w-bit values a of the residuals z (entries of z beyond w bits wrap).
void ReconstructFromResiduals(std::span<const uint16_t> z, std::span<const int> above, int bits,
                              std::span<uint16_t> a);
void ReconstructFromResiduals(std::span<const uint8_t> z, std::span<const int> above, std::span<uint8_t> a);

}  // namespace gaia
