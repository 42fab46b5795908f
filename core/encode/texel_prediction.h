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
//
// Residuals wider than a byte are stored escaped: min(z, 255) in the field's byte plane and, where
// that is 255, z − 255 as a u16 in the field's escapes (most residuals of a smooth field are
// small, so a plane of high bytes would be nearly all zero). The fast encoders predict several
// fields of an item in one pass with the inline steps below; PredictResiduals is their reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gaia {

// The index of the item above (0 where there is none) and the mask that keeps its value (0 there).
inline size_t AboveIndex(int u) { return static_cast<size_t>(u & ~(u >> 31)); }
inline uint32_t AboveMask(int u, uint32_t mask) { return mask & ~static_cast<uint32_t>(u >> 31); }

// e as a signed w-bit number s → 2s for s ≥ 0, −2s − 1 for s < 0. Branch-free (the residuals'
// signs are random, a branch on them mispredicts half the time).
inline uint32_t ZigZag(uint32_t e, int bits) {
  const int32_t s = static_cast<int32_t>(e << (32 - bits)) >> (32 - bits);  // sign-extended
  return (static_cast<uint32_t>(s) << 1) ^ static_cast<uint32_t>(s >> 31);
}
inline uint32_t UnZigZag(uint32_t z) { return (z >> 1) ^ (0u - (z & 1)); }

// Stores residual z escaped: its plane byte, and z − 255 into `escapes` where the byte is 255.
inline void PutEscaped(uint32_t z, uint8_t& byte, std::vector<uint16_t>& escapes) {
  byte = static_cast<uint8_t>(z < 255 ? z : 255);
  if (z >= 255) escapes.push_back(static_cast<uint16_t>(z - 255));
}

// [n] for each item the index of the item on the texel right above it (texel − T, same column),
// or −1. `texel` increasing; only earlier items are ever named (above(k) < k).
std::vector<int> ItemsAbove(std::span<const int> texel, int resolution);
// ItemsAbove of the sub-list `subset` (increasing indices into `texel`), indices into the subset:
// the table of GAUSSIANS_Q's and RIG's dynamic Gaussians.
std::vector<int> SubsetItemsAbove(std::span<const int> texel, std::span<const int> subset, int resolution);

// The zigzagged residuals z[k] of the w-bit values a (w ≤ 16) given `above` (entries −1 or < k).
void PredictResiduals(std::span<const uint16_t> a, std::span<const int> above, int bits, std::span<uint16_t> z);
void PredictResiduals(std::span<const uint8_t> a, std::span<const int> above, std::span<uint8_t> z);

// The inverse: the w-bit values a of the residuals z (entries of z beyond w bits wrap).
void ReconstructFromResiduals(std::span<const uint16_t> z, std::span<const int> above, int bits,
                              std::span<uint16_t> a);
void ReconstructFromResiduals(std::span<const uint8_t> z, std::span<const int> above, std::span<uint8_t> a);

// The residuals z of one escaped field: its byte plane and escapes[next…], `next` advanced past
// the ones used. False where the plane needs more escapes than are left.
bool GetEscaped(std::span<const uint8_t> plane, std::span<const uint16_t> escapes, size_t& next,
                std::span<uint16_t> z);

}  // namespace gaia
