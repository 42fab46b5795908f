// File: kinematics.h
//
// The rigid part of FLAME's LBS, in double precision, shared by the reference and fast paths:
// Rodrigues' formula (smplx form), the 36 pose-corrective features, and the kinematic chain that
// turns rest joints J and per-joint rotations into posed frames G_j and skinning transforms
// A_j = G_j·[I | −J_j].
//
//   JointRotations r = JointRotationsFromParams(params);
//   ChainTransforms chain = KinematicChain(J, r, model.parents);
//   // chain.A[j] maps a rest-pose point to its posed position under joint j alone.
#pragma once

#include <array>

#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/util/math.h"

namespace gaia {

using JointRotations = std::array<Mat3d, kNumJoints>;
using RestJoints = Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor>;

struct ChainTransforms {
  std::array<Mat4d, kNumJoints> G;  // posed joint frames
  std::array<Mat4d, kNumJoints> A;  // skinning transforms G_j·[I | −J_j]
};

// Rodrigues' formula as smplx writes it: angle = ‖θ + 1e-8‖ (1e-8 added per component),
// axis = θ / angle, R = I + sin(angle)·K + (1 − cos(angle))·K², K = skew(axis).
Mat3d RodriguesSmplx(const Vec3d& theta);

// R_j for the full pose [rotation, neck_pose, jaw_pose, eyes_pose[0:3], eyes_pose[3:6]].
JointRotations JointRotationsFromParams(const FlameParams& params);

// feat[9·(j−1) + 3·r + c] = (R_j − I)[r][c] for joints j = 1..4.
std::array<double, kNumPoseFeatures> PoseFeatures(const JointRotations& rotations);

// G_0 = [R_0 | J_0], G_j = G_parent(j)·[R_j | J_j − J_parent(j)], A_j = G_j·[I | −J_j].
ChainTransforms KinematicChain(const RestJoints& joints, const JointRotations& rotations,
                               const std::array<int, kNumJoints>& parents);

}  // namespace gaia
