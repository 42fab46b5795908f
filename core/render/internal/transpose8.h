// File: transpose8.h (internal to the fast renderer)
//
// An in-place 8×8 float transpose (AVX): afterwards r[j] holds element j of every input row.
// Used to move 64-byte splat records to and from field-major lanes (preprocess, raster gather).
// In an unnamed namespace on purpose: every translation unit compiles its own copy under its own
// target options (the AVX-512 kernel's pragma), so the linker never shares one between them.
#pragma once

#include <immintrin.h>

namespace gaia::render_internal {
namespace {

inline void Transpose8(__m256 r[8]) {
  __m256 t[8], u[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm256_unpacklo_ps(r[2 * k], r[2 * k + 1]);
    t[2 * k + 1] = _mm256_unpackhi_ps(r[2 * k], r[2 * k + 1]);
  }
  for (int k = 0; k < 2; ++k) {
    u[4 * k] = _mm256_shuffle_ps(t[4 * k], t[4 * k + 2], 0x44);
    u[4 * k + 1] = _mm256_shuffle_ps(t[4 * k], t[4 * k + 2], 0xEE);
    u[4 * k + 2] = _mm256_shuffle_ps(t[4 * k + 1], t[4 * k + 3], 0x44);
    u[4 * k + 3] = _mm256_shuffle_ps(t[4 * k + 1], t[4 * k + 3], 0xEE);
  }
  for (int k = 0; k < 4; ++k) {
    r[k] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x20);
    r[k + 4] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x31);
  }
}

}  // namespace
}  // namespace gaia::render_internal
