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

inline constexpr float kShC0 = 0.28209479177387814f;
inline constexpr float kShC1 = 0.4886025119029199f;
inline constexpr float kShC2[5] = {1.0925484305920792f, -1.0925484305920792f, 0.31539156525252005f,
                                   -1.0925484305920792f, 0.5462742152960396f};
inline constexpr float kShC3[7] = {-0.5900435899266435f, 2.890611442640554f, -0.4570457994644658f,
                                   0.3731763325901154f, -0.4570457994644658f, 1.445305721320277f,
                                   -0.5900435899266435f};

inline Eigen::Vector3f ShColor(const float* sh, int degree, const Eigen::Vector3f& dir) {
  auto coef = [sh](int k) { return Eigen::Map<const Eigen::Vector3f>(sh + 3 * k); };
  Eigen::Vector3f c = kShC0 * coef(0);
  if (degree >= 1) {
    const float x = dir.x(), y = dir.y(), z = dir.z();
    c += -kShC1 * y * coef(1) + kShC1 * z * coef(2) - kShC1 * x * coef(3);
    if (degree >= 2) {
      const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
      c += kShC2[0] * xy * coef(4) + kShC2[1] * yz * coef(5) + kShC2[2] * (2 * zz - xx - yy) * coef(6) +
           kShC2[3] * xz * coef(7) + kShC2[4] * (xx - yy) * coef(8);
      if (degree >= 3) {
        c += kShC3[0] * y * (3 * xx - yy) * coef(9) + kShC3[1] * xy * z * coef(10) +
             kShC3[2] * y * (4 * zz - xx - yy) * coef(11) + kShC3[3] * z * (2 * zz - 3 * xx - 3 * yy) * coef(12) +
             kShC3[4] * x * (4 * zz - xx - yy) * coef(13) + kShC3[5] * z * (xx - yy) * coef(14) +
             kShC3[6] * x * (xx - 3 * yy) * coef(15);
      }
    }
  }
  return (c.array() + 0.5f).max(0.0f).matrix();
}

}  // namespace gaia
