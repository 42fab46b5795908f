// File: value_noise.h
//
// Seeded 3D value noise and its fractal sum, portable to the last bit (integer hashing, quintic
// interpolation, no std:: distributions): the procedural generator's source of pores, freckles,
// hair strands and skin variation.
//
//   ValueNoise noise(seed);
//   float n = noise.Fbm(p * 400.0f, 4);   // in [−1, 1], features ~1/400 m
#pragma once

#include <cstdint>

#include "core/util/math.h"

namespace gaia {

class ValueNoise {
 public:
  explicit ValueNoise(uint64_t seed) : seed_(seed) {}

  // Smooth noise in [−1, 1] with unit lattice spacing.
  float At(const Vec3f& p) const;
  // Σ_o 0.5^o·At(2^o·p), normalized to [−1, 1].
  float Fbm(const Vec3f& p, int octaves) const;

 private:
  float Lattice(int x, int y, int z) const;
  uint64_t seed_;
};

}  // namespace gaia
