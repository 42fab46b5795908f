#include "core/photo/landmark_model.h"

namespace gaia {
namespace {

// Row `row` of a component-major basis ([components, V*3]) at vertex v, as a 3-vector.
Vec3d BasisAt(const MatXfR& basis, int row, int v) {
  return Vec3d(basis(row, 3 * v), basis(row, 3 * v + 1), basis(row, 3 * v + 2));
}

}  // namespace

LandmarkModel::LandmarkModel(const HeadModel& head, const LandmarkEmbedding& embedding, int n_shape, int n_expr)
    : n_shape_(n_shape), n_expr_(n_expr) {
  const int k_dims = n_shape + n_expr;
  // Component l of c is shapedirs row l (β) or n_shape_head + (l − n_shape) (ψ).
  auto component_row = [&](int l) { return l < n_shape ? l : head.n_shape + (l - n_shape); };
  constexpr int kJawFeature = 9 * (kJawJoint - 1);

  jaw_joint_.dirs.setZero(3, k_dims);
  for (int v = 0; v < head.num_vertices(); ++v) {
    const double r = head.j_regressor(kJawJoint, v);
    if (r == 0.0) continue;
    jaw_joint_.constant += r * head.v_template.row(v).transpose().cast<double>();
    for (int l = 0; l < k_dims; ++l) jaw_joint_.dirs.col(l) += r * BasisAt(head.shapedirs, component_row(l), v);
  }

  for (int i = 0; i < kNumLandmarks; ++i) {
    Point& pt = points_[i];
    pt.p.dirs.setZero(3, k_dims);
    pt.q.dirs.setZero(3, k_dims);
    if (!embedding.defined(i)) continue;
    pt.defined = true;
    for (int corner = 0; corner < 3; ++corner) {
      const int v = head.faces(embedding.face[i], corner);
      const double b = embedding.bary[i][corner];
      const double bw = b * head.weights(v, kJawJoint);
      const Vec3d t = head.v_template.row(v).transpose().cast<double>();
      pt.p.constant += b * t;
      pt.q.constant += bw * t;
      pt.w += bw;
      for (int l = 0; l < k_dims; ++l) {
        const Vec3d s = BasisAt(head.shapedirs, component_row(l), v);
        pt.p.dirs.col(l) += b * s;
        pt.q.dirs.col(l) += bw * s;
      }
      for (int f = 0; f < 9; ++f) {
        const Vec3d pd = BasisAt(head.posedirs, kJawFeature + f, v);
        pt.p.pose.col(f) += b * pd;
        pt.q.pose.col(f) += bw * pd;
      }
      if (head.has_eyelids()) {
        pt.eyelid_left += b * head.l_eyelid.row(v).transpose().cast<double>();
        pt.eyelid_right += b * head.r_eyelid.row(v).transpose().cast<double>();
      }
    }
  }
}

}  // namespace gaia
