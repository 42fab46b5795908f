// Tests of core/photo's landmark model and fit against the head's own LBS (PoseHeadReference):
// the closed-form landmarks equal LBS's, and fits to exact projections of posed, shaped heads
// recover the view within a fraction of a degree (a mirrored photo, the negative control, does
// not). The fit on face-api's landmarks of real renders is landmark_fit_render_test.cc.
#include "core/photo/landmark_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/head/landmark_embedding.h"
#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "core/photo/jaw_contour.h"
#include "core/photo/landmark_model.h"
#include "core/photo/view_angles.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kDeg = M_PI / 180.0;

FlameParams RandomParams(uint64_t seed, int n_shape, int n_expr) {
  SplitMix64 rng(seed);
  FlameParams p;
  for (int l = 0; l < n_shape; ++l) p.shape.push_back(static_cast<float>(rng.Normal()));
  for (int l = 0; l < n_expr; ++l) p.expr.push_back(static_cast<float>(0.5 * rng.Normal()));
  p.jaw_pose = {static_cast<float>(rng.Uniform(0.0, 0.3)), static_cast<float>(rng.Uniform(-0.05, 0.05)),
                static_cast<float>(rng.Uniform(-0.05, 0.05))};
  p.eyelids = {static_cast<float>(rng.Uniform(0.0, 0.6)), static_cast<float>(rng.Uniform(0.0, 0.6))};
  return p;
}

// The 68 landmarks of `params` on `embedding` (default: the head's) projected by `camera` (the
// renders' landmarks_2d).
Landmarks68 ProjectedLandmarks(const FlameParams& params, const Camera& camera,
                               const LandmarkEmbedding* embedding = nullptr) {
  const HeadModel& head = ProceduralHead();
  const PosedHead posed = PoseHeadReference(head, params);
  const Points3f l = LandmarkPoints(embedding ? *embedding : head.landmarks, head.faces, posed.vertices);
  Landmarks68 out{};
  for (int i = 0; i < kNumLandmarks; ++i) {
    const Vec3d c = camera.rotation() * l.row(i).transpose().cast<double>() + camera.translation();
    out[i] = Vec2d(camera.fx * c.x() / c.z() + camera.cx, camera.fy * c.y() / c.z() + camera.cy);
  }
  return out;
}

// The same with the jaw line where a detector sees it: on the head's silhouette (JawContour).
Landmarks68 SilhouetteLandmarks(const FlameParams& params, const Camera& camera) {
  const HeadModel& head = ProceduralHead();
  const LandmarkEmbedding e = JawContour(head).Rebind(head.landmarks, PoseHeadReference(head, params).vertices, camera);
  return ProjectedLandmarks(params, camera, &e);
}

TEST(LandmarkModel, EqualsLbsOfTheFullMesh) {
  const HeadModel& head = ProceduralHead();
  const LandmarkModel model(head, 14, 14);
  for (uint64_t seed : {1, 2, 3}) {
    const FlameParams p = RandomParams(seed, 14, 14);
    const Points3f want = LandmarkPoints(head.landmarks, head.faces, PoseHeadReference(head, p).vertices);
    std::vector<double> shape(p.shape.begin(), p.shape.end()), expr(p.expr.begin(), p.expr.end());
    const double jaw[3] = {p.jaw_pose[0], p.jaw_pose[1], p.jaw_pose[2]};
    const double eyelids[2] = {p.eyelids[0], p.eyelids[1]};
    double max_err = 0;
    for (int i = 0; i < kNumLandmarks; ++i) {
      const Vec3d got = model.Evaluate<double>(i, shape.data(), expr.data(), jaw, eyelids);
      max_err = std::max(max_err, (got - want.row(i).transpose().cast<double>()).norm());
    }
    EXPECT_LT(max_err, 2e-6) << "seed " << seed;  // float LBS vs double: ~1e-7 m
  }
}

TEST(LandmarkModel, JawOpeningMovesOnlyTheLowerFace) {
  const HeadModel& head = ProceduralHead();
  const LandmarkModel model(head, 0, 0);
  const double zero[3] = {0, 0, 0}, open[3] = {0.3, 0, 0}, lids[2] = {0, 0};
  const double chin = (model.Evaluate<double>(8, zero, zero, open, lids) - model.Evaluate<double>(8, zero, zero, zero, lids)).norm();
  const double brow = (model.Evaluate<double>(19, zero, zero, open, lids) - model.Evaluate<double>(19, zero, zero, zero, lids)).norm();
  EXPECT_GT(chin, 0.01);  // the chin drops by centimetres
  EXPECT_LT(brow, 1e-9);
}

TEST(ViewAngles, RecoverOrbitCameras) {
  for (double yaw : {-0.7, -0.2, 0.0, 0.4}) {
    for (double pitch : {-0.3, 0.0, 0.25}) {
      const ViewAngles v = ViewAnglesOf(OrbitCamera({.yaw = yaw, .pitch = pitch}, 64, 64).rotation());
      EXPECT_NEAR(v.yaw, yaw, 1e-12);
      EXPECT_NEAR(v.pitch, pitch, 1e-12);
      EXPECT_NEAR(v.roll, 0.0, 1e-12);
    }
  }
  // A camera rolled by +0.1 about its own z axis (x toward y).
  const Mat3d rolled = Eigen::AngleAxisd(-0.1, Vec3d::UnitZ()).toRotationMatrix() *
                       OrbitCamera({.yaw = 0.3}, 64, 64).rotation();
  EXPECT_NEAR(ViewAnglesOf(rolled).roll, 0.1, 1e-12);
  EXPECT_NEAR(ViewAnglesOf(rolled).yaw, 0.3, 1e-12);
}

struct View {
  double yaw_deg, pitch_deg;
};

// Fits to exact projections of random shaped, expressive heads with open jaws and eyelids at
// `views`; returns the largest yaw and pitch errors in degrees.
struct FitErrors {
  double yaw = 0, pitch = 0, roll = 0, rms_px = 0, jaw = 0;
};
// The points are the fixed embedding's (no silhouette), so the jaw line's re-binding to the
// silhouette is off unless `silhouette_jaw`: then the jaw line is JawContour's of the true head.
FitErrors FitExactProjections(LandmarkFitOptions options, bool silhouette_jaw = false) {
  if (!silhouette_jaw) options.contour_rounds = 0;
  const View views[] = {{0, 0}, {-30, 0}, {30, 0}, {15, -10}, {-20, 12}, {40, 5}};
  FitErrors worst;
  uint64_t seed = 10;
  for (const View& view : views) {
    const FlameParams truth = RandomParams(seed++, 14, 14);
    const Camera camera = OrbitCamera({.yaw = view.yaw_deg * kDeg, .pitch = view.pitch_deg * kDeg,
                                       .radius = 2.7, .target = Vec3d(0, 0.02, 0)}, 512, 512);
    const absl::StatusOr<LandmarkFit> fit = FitLandmarks(
        ProceduralHead(), silhouette_jaw ? SilhouetteLandmarks(truth, camera) : ProjectedLandmarks(truth, camera), 512,
        512, options);
    EXPECT_TRUE(fit.ok()) << fit.status();
    if (!fit.ok()) continue;
    worst.yaw = std::max(worst.yaw, std::abs(fit->view.yaw / kDeg - view.yaw_deg));
    worst.pitch = std::max(worst.pitch, std::abs(fit->view.pitch / kDeg - view.pitch_deg));
    worst.roll = std::max(worst.roll, std::abs(fit->view.roll / kDeg));
    worst.rms_px = std::max(worst.rms_px, fit->rms_inner_px);
    worst.jaw = std::max(worst.jaw, std::abs(double{fit->params.jaw_pose[0]} - truth.jaw_pose[0]));
  }
  return worst;
}

// With (almost) no priors and the true focal length the model explains the points exactly: the
// closed form is the LBS of the render, so only the solver's tolerance remains.
TEST(FitLandmarks, RecoversTheViewOfExactProjectionsWithoutPriors) {
  LandmarkFitOptions o;
  o.fit_focal = false;
  o.shape_prior = o.expr_prior = o.jaw_prior = o.eyelid_prior = 1e-4;
  const FitErrors e = FitExactProjections(o);
  EXPECT_LT(e.yaw, 0.2);
  EXPECT_LT(e.pitch, 0.2);
  EXPECT_LT(e.roll, 0.2);
  EXPECT_LT(e.rms_px, 0.05);
  EXPECT_LT(e.jaw, 0.01);
}

// The default priors trade a little of that for robustness to detector noise; on heads with
// β ~ N(0, 1) in all 14 named components (stronger than the generator's) the bias stays < 2°.
TEST(FitLandmarks, DefaultPriorsBiasTheViewLittle) {
  const FitErrors e = FitExactProjections({});
  EXPECT_LT(e.yaw, 2.0);
  EXPECT_LT(e.pitch, 1.0);
  EXPECT_LT(e.roll, 0.5);
  EXPECT_LT(e.rms_px, 0.3);  // of a face ~70 px across
  EXPECT_LT(e.jaw, 0.05);
}

// A jaw line on the silhouette (JawContour's of the true head): with the re-binding the view is
// recovered to a few degrees (measured 2.55° worst, over views up to 40°: the re-binding starts
// from the fixed points' fit and its band runs only from the midline to the embedded point, so
// it is not exact); with it off the fixed cheek points pull the turned views far away (measured
// 19.5°, the negative control).
TEST(FitLandmarks, RecoversTheViewWithTheJawLineOnTheSilhouette) {
  LandmarkFitOptions o;
  o.fit_focal = false;
  o.shape_prior = o.expr_prior = o.jaw_prior = o.eyelid_prior = 1e-4;
  o.jaw_line_weight = 1.0;
  const FitErrors with = FitExactProjections(o, /*silhouette_jaw=*/true);
  EXPECT_LT(with.yaw, 3.0);
  EXPECT_LT(with.pitch, 3.0);
  o.contour_rounds = 0;
  const FitErrors without = FitExactProjections(o, /*silhouette_jaw=*/true);
  std::printf("silhouette jaw line: worst yaw error %.3f° with the re-binding, %.3f° without\n", with.yaw, without.yaw);
  EXPECT_GT(without.yaw, 3 * with.yaw);
}

TEST(FitLandmarks, NegativeControlMirroredPhotoGivesTheOppositeYaw) {
  const HeadModel& head = ProceduralHead();
  const Camera camera = OrbitCamera({.yaw = 20 * kDeg, .radius = 2.7}, 512, 512);
  Landmarks68 points = ProjectedLandmarks(RandomParams(5, 14, 14), camera);
  for (Vec2d& p : points) p.x() = 512 - p.x();  // mirrored without re-ordering the iBUG indices
  const absl::StatusOr<LandmarkFit> fit = FitLandmarks(head, points, 512, 512);
  ASSERT_TRUE(fit.ok()) << fit.status();
  EXPECT_GT(std::abs(fit->view.yaw / kDeg - 20.0), 3.0);  // the 3° target would catch it
}

// Tracking on exact projections of a sequence (one head turning and opening its jaw): each frame
// after the first starts at the one before with β and the focal length held; the view and jaw
// follow to the default priors' bias. Negative control: a temporal weight of 100 pins ψ, jaw and
// eyelids to the frame before, and the jaw lags the truth.
TEST(FitLandmarksNext, FollowsASequenceWithShapeAndFocalHeld) {
  for (const double temporal_weight : {0.1, 100.0}) {
    LandmarkFitOptions o;
    o.contour_rounds = 0;
    o.temporal_weight = temporal_weight;
    FlameParams truth = RandomParams(40, 14, 14);
    LandmarkFit first, previous;
    double worst_yaw = 0, worst_jaw = 0;
    for (int f = 0; f < 6; ++f) {
      truth.jaw_pose[0] = static_cast<float>(0.06 * f);
      const double yaw = 4.0 * f;
      const Camera camera = OrbitCamera({.yaw = yaw * kDeg, .radius = 2.7, .target = Vec3d(0, 0.02, 0)}, 512, 512);
      const Landmarks68 points = ProjectedLandmarks(truth, camera);
      const absl::StatusOr<LandmarkFit> fit = f == 0 ? FitLandmarks(ProceduralHead(), points, 512, 512, o)
                                                     : FitLandmarksNext(ProceduralHead(), points, previous, o);
      ASSERT_TRUE(fit.ok()) << fit.status();
      if (f == 0) first = *fit;
      EXPECT_EQ(fit->params.shape, first.params.shape) << "frame " << f;
      EXPECT_EQ(fit->camera.fx, first.camera.fx) << "frame " << f;
      worst_yaw = std::max(worst_yaw, std::abs(fit->view.yaw / kDeg - yaw));
      worst_jaw = std::max(worst_jaw, std::abs(double{fit->params.jaw_pose[0]} - truth.jaw_pose[0]));
      previous = *fit;
    }
    std::printf("temporal weight %g: worst yaw error %.2f°, jaw error %.3f rad\n", temporal_weight, worst_yaw, worst_jaw);
    if (temporal_weight < 1) {
      EXPECT_LT(worst_yaw, 2.0);
      EXPECT_LT(worst_jaw, 0.05);
    } else {
      EXPECT_GT(worst_jaw, 0.1);
    }
  }
}

// An observed eyelid closure (eye_aperture.h) outweighs lid points that stay open, as face-api's
// do on a blink: exact projections of an open-eyed head, observed closures 0.8 (left) and none
// (right). The left lid follows the observation; the right one stays with its landmarks.
TEST(FitLandmarksNext, ObservedEyelidClosureOutweighsOpenLidPoints) {
  LandmarkFitOptions o;
  o.contour_rounds = 0;
  const Camera camera = OrbitCamera({.radius = 2.7, .target = Vec3d(0, 0.02, 0)}, 512, 512);
  const Landmarks68 points = ProjectedLandmarks(FlameParams{}, camera);
  const LandmarkFit first = FitLandmarks(ProceduralHead(), points, 512, 512, o).value();
  const LandmarkFit next = FitLandmarksNext(ProceduralHead(), points, first, o, {0.8, kNoObservation}).value();
  const LandmarkFit unobserved = FitLandmarksNext(ProceduralHead(), points, first, o).value();
  std::printf("eyelids observed [0.8, none]: fitted %.3f %.3f (unobserved %.3f %.3f)\n", next.params.eyelids[0],
              next.params.eyelids[1], unobserved.params.eyelids[0], unobserved.params.eyelids[1]);
  EXPECT_NEAR(next.params.eyelids[0], 0.8, 0.1);
  EXPECT_NEAR(next.params.eyelids[1], unobserved.params.eyelids[1], 0.05);
  EXPECT_LT(std::abs(unobserved.params.eyelids[0]), 0.1);
  o.eyelid_observation_weight = -1;
  EXPECT_EQ(FitLandmarksNext(ProceduralHead(), points, first, o, {0.8, 0.8}).status().message(),
            "fit: eyelid_observation_weight -1, must be finite and ≥ 0");
}

TEST(FitLandmarks, RejectsBadInput) {
  const HeadModel& head = ProceduralHead();
  Landmarks68 points = ProjectedLandmarks(FlameParams{}, OrbitCamera({}, 256, 256));
  EXPECT_EQ(FitLandmarks(head, points, 0, 256).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FitLandmarks(head, points, 256, 256, {.n_shape = 301}).status().message(),
            "fit: n_shape 301, must be in [0, 300]");
  Landmarks68 nan = points;
  nan[30].x() = std::nan("");
  EXPECT_EQ(FitLandmarks(head, nan, 256, 256).status().message(), "fit: landmark 30 is not finite");
  Landmarks68 same{};
  same.fill(Vec2d(10, 10));
  EXPECT_EQ(FitLandmarks(head, same, 256, 256).status().message(), "fit: the landmarks coincide (no face size)");
}

}  // namespace
}  // namespace gaia
