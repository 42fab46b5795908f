// LbsEngine: the fast FLAME LBS. Same math as PoseHeadReference, in float with vectorized
// axpy over the blendshape rows that have a nonzero coefficient (FLAME tracks often drive only
// 50 of 100 expression components and a fixed β), the identity part T + B_S(β) and its joints
// cached across frames, and joints regressed through the precomputed J_regressor·S_l.
#include "core/head/lbs.h"

namespace gaia {
namespace {

using FlatMap = Eigen::Map<Eigen::VectorXf>;

FlatMap Flat(Points3f& points) { return FlatMap(points.data(), points.size()); }

// out += Σ_l coeff[l]·rows.row(first_row + l) over the nonzero coefficients, four rows per
// pass so the accumulator streams through the cache a quarter as often. (Eight rows per pass
// and Eigen's dense GEMV both measured slower; 24 MB of bases at ~68 GB/s is the floor.)
template <typename Coefficients>
void AddBlendshapes(const MatXfR& rows, int first_row, const Coefficients& coeff,
                    Eigen::Ref<Eigen::VectorXf> out) {
  int index[4];
  float c[4];
  int n = 0;
  auto flush = [&] {
    auto row = [&](int k) { return rows.row(first_row + index[k]).transpose(); };
    switch (n) {
      case 4: out.noalias() += c[0] * row(0) + c[1] * row(1) + c[2] * row(2) + c[3] * row(3); break;
      case 3: out.noalias() += c[0] * row(0) + c[1] * row(1) + c[2] * row(2); break;
      case 2: out.noalias() += c[0] * row(0) + c[1] * row(1); break;
      case 1: out.noalias() += c[0] * row(0); break;
    }
    n = 0;
  };
  for (size_t l = 0; l < coeff.size(); ++l) {
    const float value = static_cast<float>(coeff[l]);
    if (value == 0.0f) continue;
    index[n] = static_cast<int>(l);
    c[n++] = value;
    if (n == 4) flush();
  }
  flush();
}

}  // namespace

LbsEngine::LbsEngine(const HeadModel& model) : model_(model) {
  const int nv = model.num_vertices();
  const int nl = model.n_shape + model.n_expr;
  const Eigen::MatrixXd regressor = model.j_regressor.cast<double>();  // [5, V]
  auto regress = [&](const float* flat) {  // J_regressor · (V×3 flat) → 15 (row-major 5×3)
    Eigen::Matrix<double, 15, 1> j;
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> pts(flat, nv, 3);
    Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> jm = regressor * pts.cast<double>();
    std::copy(jm.data(), jm.data() + 15, j.data());
    return j;
  };
  j_template_ = regress(model.v_template.data());
  j_dirs_.resize(nl, 15);
  for (int l = 0; l < nl; ++l) j_dirs_.row(l) = regress(model.shapedirs.row(l).data()).transpose();
  v_identity_.resize(3 * nv);
}

void LbsEngine::UpdateIdentity(const std::vector<float>& beta) {
  if (identity_valid_ && beta == beta_) return;
  v_identity_ = Eigen::Map<const Eigen::VectorXf>(model_.v_template.data(), model_.v_template.size());
  AddBlendshapes(model_.shapedirs, 0, beta, v_identity_);
  j_identity_ = j_template_;
  for (size_t l = 0; l < beta.size(); ++l) j_identity_ += double{beta[l]} * j_dirs_.row(l).transpose();
  beta_ = beta;
  identity_valid_ = true;
}

void LbsEngine::Pose(const FlameParams& p, PosedHead& out) {
  const int nv = model_.num_vertices();
  UpdateIdentity(p.shape);
  out.v_shaped.resize(nv, 3);
  out.v_posed.resize(nv, 3);
  out.vertices.resize(nv, 3);
  out.vertex_transforms.resize(nv);

  // v_shaped = T + B_S(β) + B_E(ψ); J likewise through J_regressor·S_l.
  Flat(out.v_shaped) = v_identity_;
  AddBlendshapes(model_.shapedirs, model_.n_shape, p.expr, Flat(out.v_shaped));
  Eigen::Matrix<double, 15, 1> j_flat = j_identity_;
  for (size_t l = 0; l < p.expr.size(); ++l) {
    j_flat += double{p.expr[l]} * j_dirs_.row(model_.n_shape + static_cast<int>(l)).transpose();
  }
  const RestJoints joints = Eigen::Map<const RestJoints>(j_flat.data());

  // v_posed = v_shaped + Σ_k feat_k P_k.
  const JointRotations rotations = JointRotationsFromParams(p);
  const auto feat = PoseFeatures(rotations);
  Flat(out.v_posed) = Flat(out.v_shaped);
  AddBlendshapes(model_.posedirs, 0, feat, Flat(out.v_posed));

  const ChainTransforms chain = KinematicChain(joints, rotations, model_.parents);
  std::array<Mat34f, kNumJoints> a;
  for (int j = 0; j < kNumJoints; ++j) {
    a[j] = chain.A[j].topRows<3>().cast<float>();
    out.joint_world[j] = chain.G[j].cast<float>();
    out.joint_transforms[j] = chain.A[j].cast<float>();
  }
  out.joints = joints.cast<float>();
  out.translation = Vec3f(p.translation[0], p.translation[1], p.translation[2]);

  // T_v = Σ_j W_vj A_j;  v = T_v·[v_posed; 1] + eyelids + translation.
  const bool eyelids = model_.has_eyelids() && (p.eyelids[0] != 0.0f || p.eyelids[1] != 0.0f);
  for (int v = 0; v < nv; ++v) {
    Mat34f t = model_.weights(v, 0) * a[0];
    for (int j = 1; j < kNumJoints; ++j) t += model_.weights(v, j) * a[j];
    out.vertex_transforms[v] = t;
    Vec3f y = t.leftCols<3>() * out.v_posed.row(v).transpose() + t.col(3) + out.translation;
    if (eyelids) {
      y += p.eyelids[0] * model_.l_eyelid.row(v).transpose() +
           p.eyelids[1] * model_.r_eyelid.row(v).transpose();
    }
    out.vertices.row(v) = y.transpose();
  }
}

}  // namespace gaia
