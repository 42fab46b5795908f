// File: sh_rotation.h
//
// RotateShBand1: degree-1 SH of a Gaussian turned with the Gaussian. In the 3DGS convention
// (sh.h) band 1 shades direction d as C1·(−sh1·y + sh2·z − sh3·x) per channel, i.e. C1·v·d with
// v = (−sh3, −sh1, sh2); a Gaussian turned by R shades R·d as it shaded d when v' = R·v. The
// avatar's skinning (core/avatar/skin.h) turns band 1 so; GAUSSIANS_Q's decoder
// (core/encode/gaussian_quantized.h) does it on the client.
#pragma once

#include "core/util/math.h"

namespace gaia {

// Band 1 of one Gaussian's SH (`in`, (degree + 1)² RGB triples, coefficient-major) turned by `r`
// into `out` (coefficients 1–3; the others are left alone). `in` and `out` must not overlap.
inline void RotateShBand1(const Mat3f& r, const float* in, float* out) {
  for (int c = 0; c < 3; ++c) {
    const Vec3f rv = r * Vec3f(-in[9 + c], -in[3 + c], in[6 + c]);
    out[3 + c] = -rv.y();
    out[6 + c] = rv.z();
    out[9 + c] = -rv.x();
  }
}

}  // namespace gaia
