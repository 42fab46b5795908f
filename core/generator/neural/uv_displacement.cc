#include "core/generator/neural/uv_displacement.h"

#include "absl/strings/str_cat.h"

namespace gaia {

absl::StatusOr<UvDisplacement> UvDisplacement::Create(int resolution, std::vector<int> texel,
                                                      std::vector<Eigen::Vector3i> vertices, std::vector<Vec3f> bary,
                                                      Points3f v_template, MatXfR shape_basis) {
  auto invalid = [](const std::string& what) { return absl::InvalidArgumentError("uv displacement: " + what); };
  if (resolution < kMinUvResolution || resolution > kMaxUvResolution) {
    return invalid(absl::StrCat("resolution ", resolution, " outside [", kMinUvResolution, ", ", kMaxUvResolution, "]"));
  }
  if (vertices.size() != texel.size() || bary.size() != texel.size()) {
    return invalid(absl::StrCat("texel, vertices and bary lengths differ (", texel.size(), ", ", vertices.size(), ", ",
                                bary.size(), ")"));
  }
  const int n_vertices = static_cast<int>(v_template.rows());
  if (shape_basis.cols() != 3 * n_vertices) {
    return invalid(absl::StrCat("shape basis has ", shape_basis.cols(), " columns, 3·V is ", 3 * n_vertices));
  }
  for (size_t g = 0; g < texel.size(); ++g) {
    if (texel[g] < 0 || texel[g] >= resolution * resolution) return invalid(absl::StrCat("texel[", g, "] out of range"));
    for (int k = 0; k < 3; ++k) {
      if (vertices[g][k] < 0 || vertices[g][k] >= n_vertices) {
        return invalid(absl::StrCat("vertices[", g, "] indexes past V = ", n_vertices));
      }
    }
  }
  UvDisplacement d;
  d.resolution_ = resolution;
  d.texel_ = std::move(texel);
  d.vertices_ = std::move(vertices);
  d.bary_ = std::move(bary);
  d.v_template_ = std::move(v_template);
  d.shape_basis_ = std::move(shape_basis);
  return d;
}

absl::StatusOr<UvDisplacement> UvDisplacement::FromHead(const HeadModel& head, const UvBindings& bindings) {
  return Create(bindings.resolution, bindings.texel, bindings.vertices, bindings.bary, head.v_template,
                head.shapedirs.topRows(head.n_shape));
}

std::vector<float> UvDisplacement::Compute(std::span<const float> beta) const {
  const int n = std::min(static_cast<int>(beta.size()), n_shape());
  Points3f shaped = v_template_;
  for (int l = 0; l < n; ++l) {
    if (beta[l] == 0.0f) continue;
    const float* s = shape_basis_.row(l).data();
    for (int v = 0; v < shaped.rows(); ++v) {
      for (int c = 0; c < 3; ++c) shaped(v, c) += beta[l] * s[3 * v + c];
    }
  }
  std::vector<float> map(static_cast<size_t>(resolution_) * resolution_ * 3, 0.0f);
  for (size_t g = 0; g < texel_.size(); ++g) {
    const Eigen::Vector3i& f = vertices_[g];
    const Vec3f& b = bary_[g];
    for (int c = 0; c < 3; ++c) {
      const float p = b[0] * shaped(f[0], c) + b[1] * shaped(f[1], c) + b[2] * shaped(f[2], c);
      const float p0 = b[0] * v_template_(f[0], c) + b[1] * v_template_(f[1], c) + b[2] * v_template_(f[2], c);
      map[static_cast<size_t>(texel_[g]) * 3 + c] = p - p0;
    }
  }
  return map;
}

}  // namespace gaia
