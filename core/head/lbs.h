// File: lbs.h
//
// Linear blend skinning exactly as FLAME defines it (smplx `lbs()`):
//
//   v_shaped = T + Σ_l c_l·S_l                  c = [β | ψ]           (shape + expression)
//   J        = J_regressor · v_shaped                                 (5 rest joints)
//   R_j      = Rodrigues(θ_j), angle = ‖θ_j + 1e-8‖
//   v_posed  = v_shaped + Σ_k feat_k·P_k        feat = (R_1..4 − I), row-major (36)
//   G_0 = [R_0 | J_0],  G_j = G_parent(j)·[R_j | J_j − J_parent(j)]
//   A_j      = G_j·[I | −J_j]
//   T_v      = Σ_j W_vj·A_j,    v = T_v·[v_posed; 1] + eyelids + translation
//
// Two implementations share this contract: PoseHeadReference() (double precision, plain loops,
// for tests) and LbsEngine (float, vectorized, no allocation per frame, caches the identity part
// T + B_S(β) across frames with the same β). GAIA's pre-skinning vertices V_T are `v_posed`;
// Gaussian skinning (Eq. 10) reuses `joint_transforms` (A_j) and blends them with its own weights.
#pragma once

#include <array>
#include <vector>

#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/head/kinematics.h"
#include "core/util/math.h"

namespace gaia {

using Mat34f = Eigen::Matrix<float, 3, 4, Eigen::RowMajor>;

struct PosedHead {
  Points3f v_shaped;                             // [V, 3] T + B_S(β) + B_E(ψ)
  Points3f v_posed;                              // [V, 3] V_T: v_shaped + pose correctives
  Points3f vertices;                             // [V, 3] final: skinned + eyelids + translation
  Eigen::Matrix<float, kNumJoints, 3, Eigen::RowMajor> joints;   // rest joints J of v_shaped
  std::array<Mat4f, kNumJoints> joint_world;     // G_j (posed joint frames, no translation)
  std::array<Mat4f, kNumJoints> joint_transforms;  // A_j = G_j·[I | −J_j]
  std::vector<Mat34f> vertex_transforms;         // [V] T_v = Σ_j W_vj·A_j (top 3 rows)
  Vec3f translation = Vec3f::Zero();             // added after skinning and eyelids
};

// Plain double-precision LBS (slow, obviously correct). `params` must be valid for `model`.
PosedHead PoseHeadReference(const HeadModel& model, const FlameParams& params);

// Fast LBS. Owns its buffers; Pose() allocates nothing once `out` has been sized by a first call.
// Not thread-safe: use one engine per thread. The model must outlive the engine.
class LbsEngine {
 public:
  explicit LbsEngine(const HeadModel& model);

  // `params` must be valid for the model (ValidateFlameParams).
  void Pose(const FlameParams& params, PosedHead& out);
  // T + B_S(β) as Pose computes it (flat [V·3]), valid until the next call.
  const Eigen::VectorXf& IdentityVertices(const std::vector<float>& beta) {
    UpdateIdentity(beta);
    return v_identity_;
  }

 private:
  void UpdateIdentity(const std::vector<float>& beta);

  const HeadModel& model_;
  Eigen::Matrix<double, 15, 1> j_template_;                    // J_regressor · T, flattened 5×3
  Eigen::Matrix<double, Eigen::Dynamic, 15, Eigen::RowMajor> j_dirs_;  // [L, 15] J_regressor · S_l
  std::vector<float> beta_;                                    // β of the cached identity
  bool identity_valid_ = false;
  Eigen::VectorXf v_identity_;                                 // [V*3] T + B_S(β)
  Eigen::Matrix<double, 15, 1> j_identity_;                    // J of T + B_S(β)
};

}  // namespace gaia
