#include "core/head/kinematics.h"

#include <cmath>

namespace gaia {

Mat3d RodriguesSmplx(const Vec3d& theta) {
  const double angle = (theta + Vec3d::Constant(1e-8)).norm();
  const Vec3d axis = theta / angle;
  Mat3d k;
  k << 0, -axis.z(), axis.y(),  //
      axis.z(), 0, -axis.x(),   //
      -axis.y(), axis.x(), 0;
  return Mat3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

JointRotations JointRotationsFromParams(const FlameParams& p) {
  auto rod = [](float x, float y, float z) { return RodriguesSmplx(Vec3d(x, y, z)); };
  return {rod(p.rotation[0], p.rotation[1], p.rotation[2]),
          rod(p.neck_pose[0], p.neck_pose[1], p.neck_pose[2]),
          rod(p.jaw_pose[0], p.jaw_pose[1], p.jaw_pose[2]),
          rod(p.eyes_pose[0], p.eyes_pose[1], p.eyes_pose[2]),
          rod(p.eyes_pose[3], p.eyes_pose[4], p.eyes_pose[5])};
}

std::array<double, kNumPoseFeatures> PoseFeatures(const JointRotations& rotations) {
  std::array<double, kNumPoseFeatures> feat{};
  for (int j = 1; j < kNumJoints; ++j) {
    const Mat3d d = rotations[j] - Mat3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) feat[9 * (j - 1) + 3 * r + c] = d(r, c);
    }
  }
  return feat;
}

ChainTransforms KinematicChain(const RestJoints& joints, const JointRotations& rotations,
                               const std::array<int, kNumJoints>& parents) {
  ChainTransforms out;
  for (int j = 0; j < kNumJoints; ++j) {
    const int parent = parents[j];
    const Vec3d rel = parent < 0 ? Vec3d(joints.row(j).transpose())
                                 : Vec3d((joints.row(j) - joints.row(parent)).transpose());
    Mat4d local = Mat4d::Identity();
    local.topLeftCorner<3, 3>() = rotations[j];
    local.topRightCorner<3, 1>() = rel;
    out.G[j] = parent < 0 ? local : Mat4d(out.G[parent] * local);
    out.A[j] = out.G[j];
    out.A[j].topRightCorner<3, 1>() -= out.G[j].topLeftCorner<3, 3>() * joints.row(j).transpose();
  }
  return out;
}

}  // namespace gaia
