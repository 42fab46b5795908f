// PoseHeadReference: FLAME LBS in double precision with plain loops over the model's arrays.
// Slow on purpose; the fast LbsEngine and the golden tests are checked against it.
#include <vector>

#include "core/head/lbs.h"

namespace gaia {
namespace {

// c = [β | ψ], each zero-padded to the model's dimensions.
std::vector<double> Coefficients(const HeadModel& m, const FlameParams& p) {
  std::vector<double> c(m.n_shape + m.n_expr, 0.0);
  for (size_t i = 0; i < p.shape.size(); ++i) c[i] = p.shape[i];
  for (size_t i = 0; i < p.expr.size(); ++i) c[m.n_shape + i] = p.expr[i];
  return c;
}

Points3f ToFloat(const std::vector<double>& flat) {
  Points3f out(flat.size() / 3, 3);
  for (size_t i = 0; i < flat.size(); ++i) out.data()[i] = static_cast<float>(flat[i]);
  return out;
}

}  // namespace

PosedHead PoseHeadReference(const HeadModel& m, const FlameParams& p) {
  const int nv = m.num_vertices();
  const std::vector<double> c = Coefficients(m, p);

  std::vector<double> v_shaped(3 * nv);  // T + Σ_l c_l S_l
  for (int i = 0; i < 3 * nv; ++i) {
    double acc = m.v_template.data()[i];
    for (size_t l = 0; l < c.size(); ++l) acc += c[l] * m.shapedirs(l, i);
    v_shaped[i] = acc;
  }

  RestJoints joints = RestJoints::Zero();  // J = J_regressor · v_shaped
  for (int j = 0; j < kNumJoints; ++j) {
    for (int v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) joints(j, k) += m.j_regressor(j, v) * v_shaped[3 * v + k];
    }
  }

  const JointRotations rotations = JointRotationsFromParams(p);
  const auto feat = PoseFeatures(rotations);
  std::vector<double> v_posed(v_shaped);  // v_shaped + Σ_k feat_k P_k
  for (int i = 0; i < 3 * nv; ++i) {
    for (int k = 0; k < kNumPoseFeatures; ++k) v_posed[i] += feat[k] * m.posedirs(k, i);
  }

  const ChainTransforms chain = KinematicChain(joints, rotations, m.parents);
  PosedHead out;
  out.translation = Vec3f(p.translation[0], p.translation[1], p.translation[2]);
  out.vertex_transforms.resize(nv);
  std::vector<double> vertices(3 * nv);
  for (int v = 0; v < nv; ++v) {
    Eigen::Matrix<double, 3, 4> t = Eigen::Matrix<double, 3, 4>::Zero();  // Σ_j W_vj A_j
    for (int j = 0; j < kNumJoints; ++j) t += m.weights(v, j) * chain.A[j].topRows<3>();
    out.vertex_transforms[v] = t.cast<float>();
    const Vec3d x(v_posed[3 * v], v_posed[3 * v + 1], v_posed[3 * v + 2]);
    Vec3d y = t.leftCols<3>() * x + t.col(3);
    if (m.has_eyelids()) {
      y += m.l_eyelid.row(v).cast<double>().transpose() * double{p.eyelids[0]} +
           m.r_eyelid.row(v).cast<double>().transpose() * double{p.eyelids[1]};
    }
    y += out.translation.cast<double>();
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = y[k];
  }

  out.v_shaped = ToFloat(v_shaped);
  out.v_posed = ToFloat(v_posed);
  out.vertices = ToFloat(vertices);
  out.joints = joints.cast<float>();
  for (int j = 0; j < kNumJoints; ++j) {
    out.joint_world[j] = chain.G[j].cast<float>();
    out.joint_transforms[j] = chain.A[j].cast<float>();
  }
  return out;
}

}  // namespace gaia
