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

  // Vertex v's terms, scaled by the barycentric weight b, added to s.
  auto add_vertex = [&](int v, double b, Skinned& s) {
    const double bw = b * head.weights(v, kJawJoint);
    const Vec3d t = head.v_template.row(v).transpose().cast<double>();
    s.p.constant += b * t;
    s.q.constant += bw * t;
    s.w += bw;
    for (int l = 0; l < k_dims; ++l) {
      const Vec3d sd = BasisAt(head.shapedirs, component_row(l), v);
      s.p.dirs.col(l) += b * sd;
      s.q.dirs.col(l) += bw * sd;
    }
    for (int f = 0; f < 9; ++f) {
      const Vec3d pd = BasisAt(head.posedirs, kJawFeature + f, v);
      s.p.pose.col(f) += b * pd;
      s.q.pose.col(f) += bw * pd;
    }
    if (head.has_eyelids()) {
      s.eyelid_left += b * head.l_eyelid.row(v).transpose().cast<double>();
      s.eyelid_right += b * head.r_eyelid.row(v).transpose().cast<double>();
    }
  };
  auto zero = [&] {
    Skinned s;
    s.p.dirs.setZero(3, k_dims);
    s.q.dirs.setZero(3, k_dims);
    return s;
  };

  for (int i = 0; i < kNumLandmarks; ++i) {
    if (!embedding.defined(i)) continue;
    auto vertex = [&](int corner) { return head.faces(embedding.face[i], corner); };
    if (embedding.offset[i].isZero()) {
      Skinned blend = zero();
      for (int corner = 0; corner < 3; ++corner) add_vertex(vertex(corner), embedding.bary[i][corner], blend);
      points_[i] = std::move(blend);
      continue;
    }
    OffSurface off;
    off.bary = embedding.bary[i].cast<double>();
    off.offset = embedding.offset[i].cast<double>();
    for (int corner = 0; corner < 3; ++corner) {
      off.corners[corner] = zero();
      add_vertex(vertex(corner), 1.0, off.corners[corner]);
    }
    points_[i] = std::move(off);
  }
}

}  // namespace gaia
