#include "core/generator/procedural/shaped_vertices.h"

namespace gaia {

Points3f ShapedVertices(const HeadModel& head, const std::vector<float>& beta) {
  Points3f v = head.v_template;
  Eigen::Map<Eigen::VectorXf> flat(v.data(), v.size());
  for (size_t l = 0; l < beta.size() && static_cast<int>(l) < head.n_shape; ++l) {
    if (beta[l] != 0.0f) flat += beta[l] * head.shapedirs.row(static_cast<int>(l)).transpose();
  }
  return v;
}

}  // namespace gaia
