// File: gaussian_cloud.h
//
// GaussianCloud: N 3D Gaussians as structure of arrays, in activated form (linear scales,
// unit quaternions, opacities in [0, 1]) — the renderer's input. SH coefficients are stored
// coefficient-major with RGB triples: sh[(i·K + k)·3 + c], K = (degree + 1)², k = 0 is the DC
// term (colour = max(C0·sh0 + ... + 0.5, 0)).
//
//   GaussianCloud cloud(1, /*sh_degree=*/0);
//   cloud.SetPosition(0, {0, 0, 3});  cloud.SetScale(0, {0.1, 0.1, 0.1});
//   cloud.SetRotation(0, {1, 0, 0, 0});  cloud.opacities[0] = 0.8f;
#pragma once

#include <vector>

#include "absl/status/status.h"
#include "core/util/math.h"

namespace gaia {

inline constexpr int kMaxShDegree = 3;
inline constexpr int ShCoefficients(int degree) { return (degree + 1) * (degree + 1); }

struct GaussianCloud {
  GaussianCloud() = default;
  GaussianCloud(int n, int degree) { Resize(n, degree); }

  int size() const { return static_cast<int>(opacities.size()); }
  int sh_coefficients() const { return ShCoefficients(sh_degree); }

  void Resize(int n, int degree) {
    sh_degree = degree;
    positions.assign(3 * static_cast<size_t>(n), 0.0f);
    scales.assign(3 * static_cast<size_t>(n), 0.0f);
    rotations.assign(4 * static_cast<size_t>(n), 0.0f);
    opacities.assign(n, 0.0f);
    sh.assign(static_cast<size_t>(n) * ShCoefficients(degree) * 3, 0.0f);
  }
  void SetPosition(int i, const Vec3f& p) { for (int k = 0; k < 3; ++k) positions[3 * i + k] = p[k]; }
  void SetScale(int i, const Vec3f& s) { for (int k = 0; k < 3; ++k) scales[3 * i + k] = s[k]; }
  // Normalizes (w, x, y, z); a zero quaternion becomes the identity.
  void SetRotation(int i, const Eigen::Vector4f& wxyz);
  float* sh_of(int i) { return sh.data() + static_cast<size_t>(i) * sh_coefficients() * 3; }
  const float* sh_of(int i) const { return sh.data() + static_cast<size_t>(i) * sh_coefficients() * 3; }

  int sh_degree = 0;
  std::vector<float> positions;   // [N, 3] world
  std::vector<float> scales;      // [N, 3] linear standard deviations
  std::vector<float> rotations;   // [N, 4] unit quaternion (w, x, y, z)
  std::vector<float> opacities;   // [N] in [0, 1]
  std::vector<float> sh;          // [N, K, 3]
};

// Array lengths consistent, degree in [0, 3], every value finite, scales ≥ 0, opacities in
// [0, 1], rotations unit length (±1e-3). INVALID_ARGUMENT naming the field and the index.
absl::Status ValidateGaussianCloud(const GaussianCloud& cloud);

}  // namespace gaia
