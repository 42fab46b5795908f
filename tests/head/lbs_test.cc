// LbsEngine against PoseHeadReference on the procedural head, Rodrigues against closed forms,
// and the kinematic chain's invariants.
#include "core/head/lbs.h"

#include <cmath>

#include "core/head/procedural_head.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

FlameParams RandomParams(SplitMix64& rng, int n_shape, int n_expr, double pose_scale) {
  FlameParams p;
  for (int i = 0; i < n_shape; ++i) p.shape.push_back(static_cast<float>(rng.Normal()));
  for (int i = 0; i < n_expr; ++i) p.expr.push_back(static_cast<float>(rng.Normal()));
  for (auto* a : {&p.rotation, &p.neck_pose, &p.jaw_pose}) {
    for (float& x : *a) x = static_cast<float>(pose_scale * rng.Normal());
  }
  for (float& x : p.eyes_pose) x = static_cast<float>(pose_scale * rng.Normal());
  p.eyelids = {static_cast<float>(rng.Uniform()), static_cast<float>(rng.Uniform())};
  p.translation = {static_cast<float>(rng.Normal() * 0.1), static_cast<float>(rng.Normal() * 0.1),
                   static_cast<float>(rng.Normal())};
  return p;
}

float MaxAbsDiff(const Points3f& a, const Points3f& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(Rodrigues, ZeroIsIdentityExactly) {
  EXPECT_EQ(RodriguesSmplx(Vec3d::Zero()), Mat3d::Identity());
}

TEST(Rodrigues, QuarterTurnAboutZ) {
  const Mat3d r = RodriguesSmplx(Vec3d(0, 0, kPi / 2));
  Mat3d expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  // The 1e-8 added to each component tilts the axis by ~1e-8 rad.
  EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), 3e-8);
}

// smplx divides θ by ‖θ + 1e-8‖, so the axis is not exactly unit length and R is orthonormal
// only to ~1e-8/‖θ‖: the reproduction is faithful, not a textbook rotation.
TEST(Rodrigues, IsARotationForLargeAngles) {
  SplitMix64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3d theta(rng.Uniform(-6, 6), rng.Uniform(-6, 6), rng.Uniform(-6, 6));
    const Mat3d r = RodriguesSmplx(theta);
    EXPECT_LT((r * r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-7);
    // Rotates about its own axis: the axis is a fixed point.
    EXPECT_LT((r * theta - theta).norm(), 1e-6 * theta.norm());
  }
}

TEST(KinematicChain, RestPoseTransformsAreIdentity) {
  RestJoints joints;
  joints << 0, -0.2, 0, 0, -0.1, 0, 0, 0, 0.01, 0.03, 0.03, 0.06, -0.03, 0.03, 0.06;
  JointRotations rotations;
  rotations.fill(Mat3d::Identity());
  const ChainTransforms chain = KinematicChain(joints, rotations, kFlameParents);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_LT((chain.A[j] - Mat4d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((chain.G[j].topRightCorner<3, 1>() - joints.row(j).transpose()).norm(), 1e-15);
  }
}

TEST(KinematicChain, ChildInheritsParentRotation) {
  RestJoints joints = RestJoints::Zero();
  joints.row(1) = Vec3d(0, 1, 0).transpose();
  joints.row(2) = Vec3d(0, 2, 0).transpose();
  JointRotations rotations;
  rotations.fill(Mat3d::Identity());
  rotations[1] = RodriguesSmplx(Vec3d(0, 0, kPi / 2));  // neck turns the jaw's joint
  const ChainTransforms chain = KinematicChain(joints, rotations, kFlameParents);
  // The jaw joint (rest (0,2,0)) rotates 90° about z around the neck joint (0,1,0) → (−1,1,0).
  EXPECT_LT((chain.G[2].topRightCorner<3, 1>() - Vec3d(-1, 1, 0)).norm(), 1e-7);
  // A_j maps the rest joint position to the posed one.
  const Eigen::Vector4d rest(0, 2, 0, 1);
  EXPECT_LT(((chain.A[2] * rest).head<3>() - Vec3d(-1, 1, 0)).norm(), 1e-7);
}

TEST(LbsEngine, MatchesReferenceOnProceduralHead) {
  const HeadModel& head = ProceduralHead();
  LbsEngine lbs(head);
  PosedHead fast;
  SplitMix64 rng(11);
  FlameParams previous;
  for (int i = 0; i < 12; ++i) {
    FlameParams p = RandomParams(rng, i % 3 == 0 ? 300 : 20, i % 2 ? 100 : 50, i < 6 ? 0.3 : 2.0);
    if (i % 4 == 1) p.shape = previous.shape;  // exercise the cached identity
    lbs.Pose(p, fast);
    const PosedHead ref = PoseHeadReference(head, p);
    EXPECT_LT(MaxAbsDiff(fast.v_shaped, ref.v_shaped), 2e-6) << "set " << i;
    EXPECT_LT(MaxAbsDiff(fast.v_posed, ref.v_posed), 2e-6) << "set " << i;
    EXPECT_LT(MaxAbsDiff(fast.vertices, ref.vertices), 5e-6) << "set " << i;
    EXPECT_LT((fast.joints - ref.joints).cwiseAbs().maxCoeff(), 1e-6f);
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_LT((fast.joint_transforms[j] - ref.joint_transforms[j]).cwiseAbs().maxCoeff(), 1e-6f);
    }
    for (int v = 0; v < head.num_vertices(); v += 97) {
      EXPECT_LT((fast.vertex_transforms[v] - ref.vertex_transforms[v]).cwiseAbs().maxCoeff(), 1e-6f);
    }
    previous = p;
  }
}

TEST(LbsEngine, VertexTransformsReproduceSkinnedVertices) {
  const HeadModel& head = ProceduralHead();
  SplitMix64 rng(5);
  const FlameParams p = RandomParams(rng, 10, 10, 0.5);
  const PosedHead posed = PoseHeadReference(head, p);
  for (int v = 0; v < head.num_vertices(); v += 31) {
    Vec3f y = posed.vertex_transforms[v].leftCols<3>() * posed.v_posed.row(v).transpose() +
              posed.vertex_transforms[v].col(3) + posed.translation;
    y += p.eyelids[0] * head.l_eyelid.row(v).transpose() + p.eyelids[1] * head.r_eyelid.row(v).transpose();
    EXPECT_LT((y - posed.vertices.row(v).transpose()).norm(), 1e-6f);
  }
}

TEST(LbsEngine, TranslationIsAddedLast) {
  const HeadModel& head = ProceduralHead();
  FlameParams p;
  p.jaw_pose = {0.2f, 0, 0};
  const PosedHead a = PoseHeadReference(head, p);
  p.translation = {0.1f, -0.2f, 0.3f};
  const PosedHead b = PoseHeadReference(head, p);
  const Eigen::RowVector3f t(0.1f, -0.2f, 0.3f);
  EXPECT_LT(((b.vertices.rowwise() - t) - a.vertices).cwiseAbs().maxCoeff(), 1e-6f);
}

}  // namespace
}  // namespace gaia
