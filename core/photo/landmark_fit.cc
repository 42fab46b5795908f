#include "core/photo/landmark_fit.h"

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "absl/strings/str_format.h"
#include "ceres/ceres.h"
#include "ceres/normal_prior.h"
#include "core/head/lbs.h"
#include "core/photo/jaw_contour.h"
#include "core/photo/landmark_model.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

// The parameter blocks, in the order the residuals take them.
enum Block : int { kRotation, kTranslation, kLogFocal, kShape, kExpr, kJaw, kEyelids, kNumBlocks };

struct Unknowns {
  std::array<double, 3> rotation{};     // axis-angle of R relative to the frontal camera
  std::array<double, 3> translation{};  // t
  double log_focal = 0;                 // ln(f / f₀)
  std::vector<double> shape, expr;      // never empty (Ceres has no empty blocks): ≥ 1 entry
  std::array<double, 3> jaw{};
  std::array<double, 2> eyelids{};
  std::array<double*, kNumBlocks> blocks() {
    return {rotation.data(), translation.data(), &log_focal, shape.data(), expr.data(), jaw.data(), eyelids.data()};
  }
};

struct Frame {
  Mat3d frontal;   // OrbitCamera's rotation at yaw = pitch = 0
  double f0, cx, cy;
};

// π(R_front·R(ω)·L + t; f) for landmark i of `model`.
template <typename T>
Eigen::Matrix<T, 2, 1> Project(const LandmarkModel& model, const Frame& frame, int i, T const* const* p) {
  const Eigen::Matrix<T, 3, 1> l = model.Evaluate<T>(i, p[kShape], p[kExpr], p[kJaw], p[kEyelids]);
  const Eigen::Matrix<T, 3, 1> c = frame.frontal.cast<T>() * (AxisAngleToMatrix(p[kRotation]) * l) +
                                   Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p[kTranslation]);
  using std::exp;
  const T f = T(frame.f0) * exp(p[kLogFocal][0]);
  return {f * c.x() / c.z() + T(frame.cx), f * c.y() / c.z() + T(frame.cy)};
}

// w_i (π(…) − x_i) / s: two residuals.
struct LandmarkResidual {
  const LandmarkModel* model;
  const Frame* frame;
  int i;
  Vec2d observed;
  double weight_over_scale;

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const Eigen::Matrix<T, 2, 1> uv = Project(*model, *frame, i, p);
    r[0] = (uv.x() - T(observed.x())) * T(weight_over_scale);
    r[1] = (uv.y() - T(observed.y())) * T(weight_over_scale);
    return true;
  }
};

ceres::CostFunction* NewLandmarkCost(const LandmarkResidual& residual, const Unknowns& x) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<LandmarkResidual, 8>(new LandmarkResidual(residual));
  for (int size : {3, 3, 1, static_cast<int>(x.shape.size()), static_cast<int>(x.expr.size()), 3, 2}) {
    cost->AddParameterBlock(size);
  }
  cost->SetNumResiduals(2);
  return cost;
}

// weight·(x − 0): a zero-mean Gaussian prior on every entry of a block.
ceres::CostFunction* NewPrior(int size, double weight) {
  return new ceres::NormalPrior(weight * Eigen::MatrixXd::Identity(size, size), Eigen::VectorXd::Zero(size));
}

absl::Status ValidateOptions(const HeadModel& head, const LandmarkFitOptions& o) {
  if (o.n_shape < 0 || o.n_shape > head.n_shape) {
    return absl::InvalidArgumentError(absl::StrFormat("fit: n_shape %d, must be in [0, %d]", o.n_shape, head.n_shape));
  }
  if (o.n_expr < 0 || o.n_expr > head.n_expr) {
    return absl::InvalidArgumentError(absl::StrFormat("fit: n_expr %d, must be in [0, %d]", o.n_expr, head.n_expr));
  }
  for (auto [name, value] : {std::pair{"normalized_focal", o.normalized_focal}, {"huber_scale", o.huber_scale}}) {
    if (!(value > 0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrFormat("fit: %s %g, must be finite and > 0", name, value));
    }
  }
  for (auto [name, value] : {std::pair{"jaw_line_weight", o.jaw_line_weight}, {"shape_prior", o.shape_prior},
                             {"expr_prior", o.expr_prior}, {"jaw_prior", o.jaw_prior},
                             {"eyelid_prior", o.eyelid_prior}, {"focal_prior", o.focal_prior},
                             {"temporal_weight", o.temporal_weight},
                             {"eyelid_observation_weight", o.eyelid_observation_weight}}) {
    if (!(value >= 0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrFormat("fit: %s %g, must be finite and ≥ 0", name, value));
    }
  }
  if (!(o.eyelid_min < 1) || !(o.jaw_min < o.jaw_max) || o.max_iterations < 1) {
    return absl::InvalidArgumentError("fit: eyelid_min < 1, jaw_min < jaw_max and max_iterations ≥ 1 are needed");
  }
  return absl::OkStatus();
}

// Centroid and RMS distance from it of points [first, 68).
std::pair<Vec2d, double> Spread(const Landmarks68& points, int first) {
  Vec2d c = Vec2d::Zero();
  for (int i = first; i < kNumLandmarks; ++i) c += points[i];
  c /= kNumLandmarks - first;
  double s2 = 0;
  for (int i = first; i < kNumLandmarks; ++i) s2 += (points[i] - c).squaredNorm();
  return {c, std::sqrt(s2 / (kNumLandmarks - first))};
}

// The frontal start: R = frontal, t putting the model's inner centroid under the detected one.
void InitializePose(const LandmarkModel& model, const Frame& frame, const Landmarks68& points, Unknowns& x) {
  Landmarks68 rest{};
  Vec3d centroid = Vec3d::Zero();
  double* p[kNumBlocks];
  const auto blocks = x.blocks();
  std::copy(blocks.begin(), blocks.end(), p);
  for (int i = kFirstInnerLandmark; i < kNumLandmarks; ++i) {
    const Vec3d l = frame.frontal * model.Evaluate<double>(i, p[kShape], p[kExpr], p[kJaw], p[kEyelids]);
    centroid += l;
    rest[i] = l.head<2>();
  }
  centroid /= kNumInnerLandmarks;
  const auto [model_centre, model_spread] = Spread(rest, kFirstInnerLandmark);
  const auto [image_centre, image_spread] = Spread(points, kFirstInnerLandmark);
  const double depth = frame.f0 * model_spread / image_spread;
  const Vec3d t = depth * Vec3d((image_centre.x() - frame.cx) / frame.f0, (image_centre.y() - frame.cy) / frame.f0, 1.0) -
                  centroid;
  x.translation = {t.x(), t.y(), t.z()};
}

double LandmarkWeight(const LandmarkFitOptions& o, int i) {
  if (i < kFirstInnerLandmark) return o.jaw_line_weight;
  if (i < 27) return o.brow_weight;
  if (i < 31) return o.nose_bridge_weight;
  return 1.0;
}

struct Stage {
  bool rigid;                         // only R and t, on the inner points
  const Unknowns* previous = nullptr;  // tracking: β and f held, ψ/jaw/eyelids pulled toward these
  std::array<double, 2> eyelids_observed = {kNoObservation, kNoObservation};
};

// weight·(e_k − observed): one eye's closure seen in the image (eye_aperture.h).
struct EyelidObservation {
  int k;
  double observed, weight;
  template <typename T>
  bool operator()(const T* eyelids, T* r) const {
    r[0] = (eyelids[k] - T(observed)) * T(weight);
    return true;
  }
};

int Solve(const LandmarkModel& model, const Frame& frame, const Landmarks68& points, double scale,
          const LandmarkFitOptions& o, Stage stage, Unknowns& x) {
  ceres::Problem problem;
  auto blocks = x.blocks();
  std::vector<double*> all(blocks.begin(), blocks.end());
  for (int i = stage.rigid ? kFirstInnerLandmark : 0; i < kNumLandmarks; ++i) {
    if (!model.defined(i)) continue;
    const double w = LandmarkWeight(o, i);
    if (w == 0) continue;
    problem.AddResidualBlock(NewLandmarkCost({&model, &frame, i, points[i], w / scale}, x),
                             new ceres::HuberLoss(o.huber_scale * w), all);
  }
  problem.AddResidualBlock(NewPrior(static_cast<int>(x.shape.size()), o.shape_prior), nullptr, blocks[kShape]);
  problem.AddResidualBlock(NewPrior(static_cast<int>(x.expr.size()), o.expr_prior), nullptr, blocks[kExpr]);
  problem.AddResidualBlock(NewPrior(3, o.jaw_prior), nullptr, blocks[kJaw]);
  problem.AddResidualBlock(NewPrior(2, o.eyelid_prior), nullptr, blocks[kEyelids]);
  problem.AddResidualBlock(NewPrior(1, o.focal_prior), nullptr, blocks[kLogFocal]);
  for (int k = 0; k < 2; ++k) {
    problem.SetParameterLowerBound(blocks[kEyelids], k, o.eyelid_min);
    problem.SetParameterUpperBound(blocks[kEyelids], k, 1.0);
  }
  problem.SetParameterLowerBound(blocks[kJaw], 0, o.jaw_min);
  problem.SetParameterUpperBound(blocks[kJaw], 0, o.jaw_max);
  if (stage.rigid) {
    for (Block b : {kLogFocal, kShape, kExpr, kJaw, kEyelids}) problem.SetParameterBlockConstant(blocks[b]);
  } else {
    if (!o.fit_focal) problem.SetParameterBlockConstant(blocks[kLogFocal]);
    if (o.n_shape == 0) problem.SetParameterBlockConstant(blocks[kShape]);
    if (o.n_expr == 0) problem.SetParameterBlockConstant(blocks[kExpr]);
  }
  if (stage.previous != nullptr) {
    Unknowns prev = *stage.previous;  // NormalPrior copies its centre
    problem.SetParameterBlockConstant(blocks[kShape]);
    problem.SetParameterBlockConstant(blocks[kLogFocal]);
    auto temporal = [&](Block b, int size) {
      const Eigen::Map<const Eigen::VectorXd> centre(prev.blocks()[b], size);
      problem.AddResidualBlock(new ceres::NormalPrior(o.temporal_weight * Eigen::MatrixXd::Identity(size, size), centre),
                               nullptr, blocks[b]);
    };
    temporal(kExpr, static_cast<int>(x.expr.size()));
    temporal(kJaw, 3);
    temporal(kEyelids, 2);
  }
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(stage.eyelids_observed[k])) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EyelidObservation, 1, 2>(
                                 new EyelidObservation{k, stage.eyelids_observed[k], o.eyelid_observation_weight}),
                             nullptr, blocks[kEyelids]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = o.max_iterations;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

absl::Status ValidateInput(const HeadModel& head, const Landmarks68& points, int width, int height,
                           const LandmarkFitOptions& o) {
  RETURN_IF_ERROR(ValidateOptions(head, o));
  if (width <= 0 || height <= 0) {
    return absl::InvalidArgumentError(absl::StrFormat("fit: image %d×%d, both sides must be > 0", width, height));
  }
  for (int i = kFirstInnerLandmark; i < kNumLandmarks; ++i) {
    if (!head.landmarks.defined(i)) {
      return absl::InvalidArgumentError(absl::StrFormat("fit: the head model defines no landmark %d", i));
    }
  }
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (!points[i].allFinite()) return absl::InvalidArgumentError(absl::StrFormat("fit: landmark %d is not finite", i));
  }
  if (!(Spread(points, kFirstInnerLandmark).second > 1e-3)) {
    return absl::InvalidArgumentError("fit: the landmarks coincide (no face size)");
  }
  return absl::OkStatus();
}

Frame FrameOf(const LandmarkFitOptions& o, int width, int height) {
  return {OrbitCamera({}, 1, 1).rotation(), o.normalized_focal * width, 0.5 * width, 0.5 * height};
}

// The unknowns of a finished fit (to start the next frame of a track from).
Unknowns UnknownsOf(const LandmarkFit& fit, const Frame& frame, const LandmarkFitOptions& o) {
  Unknowns x;
  const Eigen::AngleAxisd r(frame.frontal.transpose() * fit.camera.rotation());
  const Vec3d aa = r.angle() * r.axis();
  x.rotation = {aa.x(), aa.y(), aa.z()};
  const Vec3d t = fit.camera.translation();
  x.translation = {t.x(), t.y(), t.z()};
  x.log_focal = std::log(fit.camera.fx / frame.f0);
  x.shape.assign(std::max(o.n_shape, 1), 0.0);
  x.expr.assign(std::max(o.n_expr, 1), 0.0);
  for (int l = 0; l < o.n_shape && l < static_cast<int>(fit.params.shape.size()); ++l) x.shape[l] = fit.params.shape[l];
  for (int l = 0; l < o.n_expr && l < static_cast<int>(fit.params.expr.size()); ++l) x.expr[l] = fit.params.expr[l];
  for (int k = 0; k < 3; ++k) x.jaw[k] = fit.params.jaw_pose[k];
  for (int k = 0; k < 2; ++k) x.eyelids[k] = fit.params.eyelids[k];
  return x;
}

LandmarkFit ResultOf(const LandmarkModel& model, const Frame& frame, const Landmarks68& points, int width,
                     int height, const LandmarkFitOptions& o, Unknowns& x) {
  LandmarkFit fit;
  fit.face_size_px = Spread(points, kFirstInnerLandmark).second;
  fit.params.shape.assign(x.shape.begin(), x.shape.begin() + o.n_shape);
  fit.params.expr.assign(x.expr.begin(), x.expr.begin() + o.n_expr);
  for (int k = 0; k < 3; ++k) fit.params.jaw_pose[k] = static_cast<float>(x.jaw[k]);
  for (int k = 0; k < 2; ++k) fit.params.eyelids[k] = static_cast<float>(x.eyelids[k]);

  const double f = frame.f0 * std::exp(x.log_focal);
  fit.camera.width = width;
  fit.camera.height = height;
  fit.camera.fx = fit.camera.fy = f;
  fit.camera.cx = frame.cx;
  fit.camera.cy = frame.cy;
  fit.camera.camera_from_world.topLeftCorner<3, 3>() = frame.frontal * AxisAngleToMatrix(x.rotation.data());
  fit.camera.camera_from_world.topRightCorner<3, 1>() = Vec3d(x.translation[0], x.translation[1], x.translation[2]);
  fit.view = ViewAnglesOf(fit.camera.rotation());

  const auto blocks = x.blocks();
  double sum_inner = 0, sum_jaw = 0;
  int n_jaw = 0;
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (!model.defined(i)) {
      fit.fitted[i] = Vec2d::Constant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    fit.fitted[i] = Project<double>(model, frame, i, blocks.data());
    const double e2 = (fit.fitted[i] - points[i]).squaredNorm();
    if (i < kFirstInnerLandmark) {
      sum_jaw += e2;
      ++n_jaw;
    } else {
      sum_inner += e2;
    }
  }
  fit.rms_inner_px = std::sqrt(sum_inner / kNumInnerLandmarks);
  fit.rms_jaw_px = n_jaw > 0 ? std::sqrt(sum_jaw / n_jaw) : 0.0;
  return fit;
}

}  // namespace

absl::StatusOr<LandmarkFit> FitLandmarks(const HeadModel& head, const Landmarks68& points, int width, int height,
                                         const LandmarkFitOptions& o) {
  RETURN_IF_ERROR(ValidateInput(head, points, width, height, o));
  const LandmarkModel model(head, o.n_shape, o.n_expr);
  const Frame frame = FrameOf(o, width, height);
  Unknowns x;
  x.shape.assign(std::max(o.n_shape, 1), 0.0);
  x.expr.assign(std::max(o.n_expr, 1), 0.0);
  InitializePose(model, frame, points, x);
  const double scale = Spread(points, kFirstInnerLandmark).second;
  int iterations = Solve(model, frame, points, scale, o, {.rigid = true}, x);
  iterations += Solve(model, frame, points, scale, o, {.rigid = false}, x);
  LandmarkFit fit = ResultOf(model, frame, points, width, height, o, x);
  if (o.contour_rounds > 0 && !head.landmarks.inner_only()) {
    // The jaw line slides onto the fitted head's silhouette, then everything is solved again.
    const JawContour contour(head);
    LbsEngine lbs(head);
    PosedHead posed;
    for (int round = 0; round < o.contour_rounds; ++round) {
      lbs.Pose(fit.params, posed);
      const LandmarkModel moved(head, contour.Rebind(head.landmarks, posed.vertices, fit.camera), o.n_shape, o.n_expr);
      iterations += Solve(moved, frame, points, scale, o, {.rigid = false}, x);
      fit = ResultOf(moved, frame, points, width, height, o, x);
    }
  }
  fit.iterations = iterations;
  return fit;
}

absl::StatusOr<LandmarkFit> FitLandmarksNext(const HeadModel& head, const Landmarks68& points,
                                             const LandmarkFit& previous, const LandmarkFitOptions& o,
                                             const std::array<double, 2>& eyelids_observed) {
  const int width = previous.camera.width, height = previous.camera.height;
  RETURN_IF_ERROR(ValidateInput(head, points, width, height, o));
  const LandmarkModel model(head, o.n_shape, o.n_expr);
  const Frame frame = FrameOf(o, width, height);
  const Unknowns prev = UnknownsOf(previous, frame, o);
  Unknowns x = prev;
  const double scale = Spread(points, kFirstInnerLandmark).second;
  const int iterations =
      Solve(model, frame, points, scale, o, {.rigid = false, .previous = &prev, .eyelids_observed = eyelids_observed}, x);
  LandmarkFit fit = ResultOf(model, frame, points, width, height, o, x);
  fit.iterations = iterations;
  return fit;
}

}  // namespace gaia
