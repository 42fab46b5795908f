// File: sh.h
//
// Real spherical harmonics colour up to degree 3 with the 3DGS constants and signs
// (splatting.md §1.2 item 9): c = C0·sh0 − C1·y·sh1 + C1·z·sh2 − C1·x·sh3 + …, then
// max(c + 0.5, 0). `sh` holds (degree + 1)² RGB triples, coefficient-major; `dir` is the unit
// direction from the camera centre to the Gaussian.
#pragma once

#include <algorithm>

#include "core/util/math.h"

namespace gaia {

// C0 = Y₀⁰ = 1/(2√π) in double (format conversions that work in double: .splat colours) and,
// like the other constants, in the renderer's float.
inline constexpr double kShC0Double = 0.28209479177387814;
inline constexpr float kShC0 = 0.28209479177387814f;
inline constexpr float kShC1 = 0.4886025119029199f;
inline constexpr float kShC2[5] = {1.0925484305920792f, -1.0925484305920792f, 0.31539156525252005f,
                                   -1.0925484305920792f, 0.5462742152960396f};
inline constexpr float kShC3[7] = {-0.5900435899266435f, 2.890611442640554f, -0.4570457994644658f,
                                   0.3731763325901154f, -0.4570457994644658f, 1.445305721320277f,
                                   -0.5900435899266435f};

// The (degree + 1)² basis values of direction (x, y, z) with the 3DGS signs, for one direction
// (float) or a lane array of them: c = Σ_k basis[k]·sh_k.
template <typename T>
void ShBasis(const T& x, const T& y, const T& z, int degree, T basis[16]) {
  basis[0] = T(kShC0);
  if (degree < 1) return;
  basis[1] = -kShC1 * y;
  basis[2] = kShC1 * z;
  basis[3] = -kShC1 * x;
  if (degree < 2) return;
  const T xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
  basis[4] = kShC2[0] * xy;
  basis[5] = kShC2[1] * yz;
  basis[6] = kShC2[2] * (2 * zz - xx - yy);
  basis[7] = kShC2[3] * xz;
  basis[8] = kShC2[4] * (xx - yy);
  if (degree < 3) return;
  basis[9] = kShC3[0] * y * (3 * xx - yy);
  basis[10] = kShC3[1] * xy * z;
  basis[11] = kShC3[2] * y * (4 * zz - xx - yy);
  basis[12] = kShC3[3] * z * (2 * zz - 3 * xx - 3 * yy);
  basis[13] = kShC3[4] * x * (4 * zz - xx - yy);
  basis[14] = kShC3[5] * z * (xx - yy);
  basis[15] = kShC3[6] * x * (xx - 3 * yy);
}

inline Eigen::Vector3f ShColor(const float* sh, int degree, const Eigen::Vector3f& dir) {
  float basis[16];
  ShBasis(dir.x(), dir.y(), dir.z(), degree, basis);
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int k = 0; k < (degree + 1) * (degree + 1); ++k) c += basis[k] * Eigen::Map<const Eigen::Vector3f>(sh + 3 * k);
  return (c.array() + 0.5f).max(0.0f).matrix();
}

}  // namespace gaia
