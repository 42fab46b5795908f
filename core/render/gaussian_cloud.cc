// File: gaussian_cloud.cc
//
// GaussianCloud::SetRotation and ValidateGaussianCloud (gaussian_cloud.h): the invariants the
// renderers rely on, checked once at the edge (file readers, tools) instead of per frame.
//
//   GaussianCloud cloud(2, /*sh_degree=*/1);
//   cloud.SetRotation(0, {2, 0, 0, 0});              // stored as (1, 0, 0, 0)
//   RETURN_IF_ERROR(ValidateGaussianCloud(cloud));  // e.g. "scales[4] (Gaussian 1, axis 1) ..."
#include "core/render/gaussian_cloud.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr double kUnitTolerance = 1e-3;

absl::Status CheckLength(const char* field, size_t actual, size_t expected) {
  if (actual == expected) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("gaussian cloud: %s has %d floats, expected %d", field, actual, expected));
}

// Every entry of `values` finite; `per` floats per Gaussian, for naming the index.
absl::Status CheckFinite(const char* field, const std::vector<float>& values, size_t per) {
  for (size_t j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("gaussian cloud: %s[%d] (Gaussian %d, component %d) = %g is not finite",
                          field, j, j / per, j % per, values[j]));
    }
  }
  return absl::OkStatus();
}

}  // namespace

void GaussianCloud::SetRotation(int i, const Eigen::Vector4f& wxyz) {
  // Normalize in double so that near-unit inputs stay within float rounding of unit length.
  const Eigen::Vector4d q = wxyz.cast<double>();
  const double norm = q.norm();
  float* dst = rotations.data() + 4 * static_cast<size_t>(i);
  if (!(norm > 0) || !std::isfinite(norm)) {
    dst[0] = 1.0f;
    dst[1] = dst[2] = dst[3] = 0.0f;
    return;
  }
  for (int k = 0; k < 4; ++k) dst[k] = static_cast<float>(q[k] / norm);
}

absl::Status ValidateGaussianCloud(const GaussianCloud& cloud) {
  if (cloud.sh_degree < 0 || cloud.sh_degree > kMaxShDegree) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "gaussian cloud: sh_degree %d is outside [0, %d]", cloud.sh_degree, kMaxShDegree));
  }
  const size_t n = cloud.opacities.size();
  if (n > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    return absl::InvalidArgumentError(absl::StrFormat("gaussian cloud: %d Gaussians, at most %d", n,
                                                      std::numeric_limits<int32_t>::max()));
  }
  const size_t k = static_cast<size_t>(ShCoefficients(cloud.sh_degree));
  RETURN_IF_ERROR(CheckLength("positions", cloud.positions.size(), 3 * n));
  RETURN_IF_ERROR(CheckLength("scales", cloud.scales.size(), 3 * n));
  RETURN_IF_ERROR(CheckLength("rotations", cloud.rotations.size(), 4 * n));
  RETURN_IF_ERROR(CheckLength("sh", cloud.sh.size(), 3 * k * n));
  RETURN_IF_ERROR(CheckFinite("positions", cloud.positions, 3));
  RETURN_IF_ERROR(CheckFinite("scales", cloud.scales, 3));
  RETURN_IF_ERROR(CheckFinite("rotations", cloud.rotations, 4));
  RETURN_IF_ERROR(CheckFinite("opacities", cloud.opacities, 1));
  RETURN_IF_ERROR(CheckFinite("sh", cloud.sh, 3 * k));
  for (size_t j = 0; j < cloud.scales.size(); ++j) {
    if (cloud.scales[j] < 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("gaussian cloud: scales[%d] (Gaussian %d, axis %d) = %g is negative", j,
                          j / 3, j % 3, cloud.scales[j]));
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const float o = cloud.opacities[i];
    if (o < 0 || o > 1) {
      return absl::InvalidArgumentError(
          absl::StrFormat("gaussian cloud: opacities[%d] = %g is outside [0, 1]", i, o));
    }
    const float* q = cloud.rotations.data() + 4 * i;
    const double norm =
        std::sqrt(static_cast<double>(q[0]) * q[0] + static_cast<double>(q[1]) * q[1] +
                  static_cast<double>(q[2]) * q[2] + static_cast<double>(q[3]) * q[3]);
    if (std::abs(norm - 1.0) > kUnitTolerance) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "gaussian cloud: rotations[%d] (w, x, y, z) = (%g, %g, %g, %g) has length %g, must be "
          "1 within %g",
          i, q[0], q[1], q[2], q[3], norm, kUnitTolerance));
    }
  }
  return absl::OkStatus();
}

}  // namespace gaia
