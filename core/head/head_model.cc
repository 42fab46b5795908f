#include "core/head/head_model.h"

#include <cmath>
#include <string_view>

#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

template <typename Matrix>
absl::Status CheckShape(std::string_view field, const Matrix& m, int64_t rows, int64_t cols) {
  if (m.rows() != rows || m.cols() != cols) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: expected shape (%d, %d), got (%d, %d)", field, rows, cols, m.rows(), m.cols()));
  }
  return absl::OkStatus();
}

template <typename Matrix>
absl::Status CheckFinite(std::string_view field, const Matrix& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.data()[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: element %d is not finite", field, i));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckIndices(std::string_view field, const Faces3i& faces, int limit) {
  for (Eigen::Index i = 0; i < faces.size(); ++i) {
    const int v = faces.data()[i];
    if (v < 0 || v >= limit) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: index %d at element %d is outside [0, %d)", field, v, i, limit));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckArrays(const HeadModel& m) {
  const int v = m.num_vertices();
  const int l = m.n_shape + m.n_expr;
  RETURN_IF_ERROR(CheckShape("v_template", m.v_template, v, 3));
  RETURN_IF_ERROR(CheckShape("shapedirs", m.shapedirs, l, 3 * int64_t{v}));
  RETURN_IF_ERROR(CheckShape("posedirs", m.posedirs, kNumPoseFeatures, 3 * int64_t{v}));
  RETURN_IF_ERROR(CheckShape("J_regressor", m.j_regressor, kNumJoints, v));
  RETURN_IF_ERROR(CheckShape("weights", m.weights, v, kNumJoints));
  RETURN_IF_ERROR(CheckShape("ft", m.uv_faces, m.num_faces(), 3));
  if (m.has_eyelids() || m.r_eyelid.rows() > 0) {
    RETURN_IF_ERROR(CheckShape("l_eyelid", m.l_eyelid, v, 3));
    RETURN_IF_ERROR(CheckShape("r_eyelid", m.r_eyelid, v, 3));
  }
  RETURN_IF_ERROR(CheckFinite("v_template", m.v_template));
  RETURN_IF_ERROR(CheckFinite("shapedirs", m.shapedirs));
  RETURN_IF_ERROR(CheckFinite("posedirs", m.posedirs));
  RETURN_IF_ERROR(CheckFinite("J_regressor", m.j_regressor));
  RETURN_IF_ERROR(CheckFinite("weights", m.weights));
  RETURN_IF_ERROR(CheckFinite("vt", m.uv));
  RETURN_IF_ERROR(CheckFinite("l_eyelid", m.l_eyelid));
  RETURN_IF_ERROR(CheckFinite("r_eyelid", m.r_eyelid));
  RETURN_IF_ERROR(CheckIndices("f", m.faces, v));
  RETURN_IF_ERROR(CheckIndices("ft", m.uv_faces, static_cast<int>(m.uv.rows())));
  return absl::OkStatus();
}

absl::Status CheckRig(const HeadModel& m) {
  if (m.parents != kFlameParents) {
    return absl::InvalidArgumentError("kintree_table: parents must be [-1, 0, 1, 1, 1]");
  }
  for (int i = 0; i < m.num_vertices(); ++i) {
    const float sum = m.weights.row(i).sum();
    if (std::abs(sum - 1.0f) > 1e-3f) {
      return absl::InvalidArgumentError(
          absl::StrFormat("weights: row %d sums to %g, expected 1 (±1e-3)", i, sum));
    }
  }
  for (const auto& [region, indices] : m.masks) {
    for (int index : indices) {
      if (index < 0 || index >= m.num_vertices()) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "mask_%s: vertex index %d is outside [0, %d)", region, index, m.num_vertices()));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateHeadModel(const HeadModel& model) {
  if (model.num_vertices() == 0) return absl::InvalidArgumentError("v_template: no vertices");
  if (model.n_shape < 0 || model.n_expr < 0) {
    return absl::InvalidArgumentError("n_shape, n_expr: must be non-negative");
  }
  RETURN_IF_ERROR(CheckArrays(model));
  RETURN_IF_ERROR(CheckRig(model));
  return ValidateLandmarkEmbedding(model.landmarks, model.num_faces());
}

}  // namespace gaia
