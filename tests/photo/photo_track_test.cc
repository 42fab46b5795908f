// ReplayFrame (core/photo/photo_track.h) against the head's own LBS: a fit's view (the head as
// the fit's camera R_front·R_k, t_k saw it) replayed through FLAME's global rotation about the
// root joint and translation, in front of the frontal camera at the first frame's t₀, puts every
// landmark on the same pixel when the head moved sideways; a change of depth is dropped.
// Exactly with the eyes open: SMIRK's eyelid blendshapes are added after skinning (lbs.h), so a
// turned head's closing lids move in the world's axes, while the fit's landmark model turns them
// with the head (measured: up to 0.34 px on a 512² image at 20–25° with lids 0.3–0.5 closed; 0.54
// px since the inner canthi 39 and 42 sit 4.8 mm off the skin (landmark_embedding.h's offsets) on
// triangles the lid blendshapes tilt).
// Negative control: the same frame without the root joint's term.
// The tracker on rendered sequences, through `gaia-client track`, is tests/client/track_command_test.cc.
#include <algorithm>
#include <cmath>

#include "core/head/landmark_embedding.h"
#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "core/photo/photo_track.h"
#include "core/render/camera.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kDeg = M_PI / 180.0;

// The largest pixel distance between the landmarks of `a` seen by camera `ca` and of `b` seen by `cb`.
double LandmarkPixelGap(const FlameParams& a, const Camera& ca, const FlameParams& b, const Camera& cb) {
  const HeadModel& head = ProceduralHead();
  const Points3f la = LandmarkPoints(head.landmarks, head.faces, PoseHeadReference(head, a).vertices);
  const Points3f lb = LandmarkPoints(head.landmarks, head.faces, PoseHeadReference(head, b).vertices);
  double gap = 0;
  for (int i = 0; i < la.rows(); ++i) {
    const Vec3d pa = ca.rotation() * la.row(i).transpose().cast<double>() + ca.translation();
    const Vec3d pb = cb.rotation() * lb.row(i).transpose().cast<double>() + cb.translation();
    const Vec2d ua(ca.fx * pa.x() / pa.z() + ca.cx, ca.fy * pa.y() / pa.z() + ca.cy);
    const Vec2d ub(cb.fx * pb.x() / pb.z() + cb.cx, cb.fy * pb.y() / pb.z() + cb.cy);
    gap = std::max(gap, (ua - ub).norm());
  }
  return gap;
}

Camera PhotoCamera(const Mat3d& rotation, const Vec3d& translation) {
  Camera c = OrbitCamera({}, 512, 512);
  c.camera_from_world.topLeftCorner<3, 3>() = rotation;
  c.camera_from_world.topRightCorner<3, 1>() = translation;
  return c;
}

struct View {
  double yaw, pitch, roll;  // degrees
  Vec3d t;                  // t_k
};

// The fit `fit` seen from `view` and replayed by ReplayFrame: the landmarks' largest pixel gap;
// also checks the rotation's angle, that a change of depth is dropped and (turned views) the
// negative control.
double ReplayGap(LandmarkFit fit, const View& view, const Vec3d& t0) {
  const Mat3d front = OrbitCamera({}, 1, 1).rotation();
  const Mat3d r = (Eigen::AngleAxisd(view.yaw * kDeg, Vec3d::UnitY()) * Eigen::AngleAxisd(view.pitch * kDeg, Vec3d::UnitX()) *
                   Eigen::AngleAxisd(view.roll * kDeg, Vec3d::UnitZ())).toRotationMatrix();
  fit.camera = PhotoCamera(front * r, view.t);
  const Vec3d root = RootJoint(ProceduralHead(), fit.params.shape);
  FlameParams replay = ReplayFrame(fit, root, t0);
  replay.shape = fit.params.shape;
  EXPECT_NEAR(Vec3d(replay.rotation[0], replay.rotation[1], replay.rotation[2]).norm(), Eigen::AngleAxisd(r).angle(), 1e-6);
  const FlameParams deeper = ReplayFrame(fit, root, t0 - Vec3d(0, 0, 0.3));  // t₀ 30 cm nearer: t_k − t₀ deeper
  EXPECT_EQ(deeper.translation, replay.translation) << "depth is dropped";
  const Camera frontal = PhotoCamera(front, t0);
  if (view.yaw != 0) {
    FlameParams about_origin = replay;  // the negative control: R_k about the model's origin
    const Vec3d t = front.transpose() * (view.t - t0);
    for (int k = 0; k < 3; ++k) about_origin.translation[k] = static_cast<float>(t[k]);
    EXPECT_GT(LandmarkPixelGap(fit.params, fit.camera, about_origin, frontal), 1.0) << "yaw " << view.yaw;
  }
  return LandmarkPixelGap(fit.params, fit.camera, replay, frontal);
}

TEST(ReplayFrame, PutsEveryLandmarkWhereTheFitsCameraSawIt) {
  SplitMix64 rng(17);
  LandmarkFit fit;
  fit.fitted.fill(Vec2d::Zero());  // (Eigen's vectors start uninitialized; ReplayFrame reads none)
  for (int l = 0; l < 14; ++l) fit.params.shape.push_back(static_cast<float>(rng.Normal()));
  for (int l = 0; l < 14; ++l) fit.params.expr.push_back(static_cast<float>(0.5 * rng.Normal()));
  fit.params.jaw_pose = {0.2f, 0.01f, -0.02f};
  const Vec3d t0(0.01, -0.02, 2.6);
  const View views[] = {{0, 0, 0, t0}, {25, 0, 0, t0 + Vec3d(0.05, 0, 0)}, {-20, 10, 5, t0 + Vec3d(-0.03, 0.04, 0)},
                        {10, -15, -8, t0 + Vec3d(0, -0.05, 0)}};
  for (const View& v : views) {
    fit.params.eyelids = {0, 0};
    EXPECT_LT(ReplayGap(fit, v, t0), 2e-3) << "yaw " << v.yaw << " pitch " << v.pitch << " roll " << v.roll;  // float LBS
    fit.params.eyelids = {0.3f, 0.5f};
    EXPECT_LT(ReplayGap(fit, v, t0), 0.6) << "yaw " << v.yaw << " pitch " << v.pitch << " roll " << v.roll << ", lids closing";
  }
}

}  // namespace GAIA_TEST_FILE
}  // namespace gaia
