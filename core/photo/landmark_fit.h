// File: landmark_fit.h
//
// FitLandmarks: a head's shape, expression and pose from the 68 landmarks face-api finds in a
// photo (core/face), by robust least squares with priors (Ceres, Levenberg–Marquardt). The unknowns
// are the leading β and ψ, the jaw's axis-angle θ₂, the two eyelid coefficients (LandmarkModel),
// the head's rotation R and translation t in the photo's camera and the camera's focal length f;
// the principal point is the image centre (camera.h's pixel convention). Each landmark i gives
//
//   r_i = w_i · ρ( (π(R·L_i(β, ψ, θ₂, e) + t; f) − x_i) / s )     π(p) = (f p_x/p_z + W/2, f p_y/p_z + H/2)
//
// with x_i the detected point, s the face's size in the photo (the RMS distance of the inner
// points from their centroid, so the weights do not depend on the image's resolution), w_i = 1 for
// the inner points 17–67 and jaw_line_weight for the jaw line 0–16 (a silhouette: fixed surface
// points match it only near frontal views), ρ Huber's loss (huber_scale, in units of s). Priors are
// Gaussian: β_l·shape_prior, ψ_l·expr_prior, θ₂·jaw_prior, e·eyelid_prior and
// ln(f / f₀)·focal_prior with f₀ = normalized_focal·W, the same focal normalisation as
// OrbitCamera; eyelids are bounded to [eyelid_min, 1], the jaw's opening (θ₂,x) to [jaw_min, jaw_max].
//
// Two stages: the rigid pose alone on the inner points from a frontal start (R = OrbitCamera's
// yaw 0, t placing the model's landmark centroid on the detected one at the depth that matches
// their spreads), then everything; then contour_rounds times the jaw line's cheek points are
// re-bound to the fitted head's silhouette (JawContour) and everything is solved again.
//
//   ASSIGN_OR_RETURN(LandmarkFit fit, FitLandmarks(head, face->landmarks, photo.width, photo.height));
//   fit.params;   // β, ψ, jaw_pose, eyelids (rotation, translation zero: the pose is in fit.camera)
//   fit.camera;   // camera_from_world = the head's pose: model → camera
//   ViewAngles v = fit.view;   // yaw, pitch, roll of the camera around the head
#pragma once

#include <array>
#include <limits>

#include "absl/status/statusor.h"
#include "core/face/face_analysis.h"
#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/photo/view_angles.h"
#include "core/render/camera.h"

namespace gaia {

struct LandmarkFitOptions {
  int n_shape = 14;  // leading β fitted (the procedural head's named components, procedural-head.md)
  int n_expr = 14;   // leading ψ fitted
  double normalized_focal = 4.2647;  // f₀ / W (OrbitParams' default)
  bool fit_focal = true;
  double jaw_line_weight = 0.2;  // of 0.1–0.3: pitch on renders best at 0.15–0.2, likeness at 0.2–0.3
  double brow_weight = 1.0;         // points 17–26
  double nose_bridge_weight = 1.0;  // points 27–30
  double huber_scale = 0.03;
  double shape_prior = 0.02;
  double expr_prior = 0.02;
  double jaw_prior = 0.05;
  double eyelid_prior = 0.02;
  double focal_prior = 0.5;
  double eyelid_min = -0.3;
  double jaw_min = -0.05, jaw_max = 0.6;
  int max_iterations = 100;
  int contour_rounds = 2;  // jaw-line re-bindings to the fitted silhouette (jaw_contour.h), each re-solved
  double temporal_weight = 0.1;  // FitLandmarksNext: pull of ψ, jaw, eyelids toward the previous frame
  double eyelid_observation_weight = 1.0;  // FitLandmarksNext: pull of each eyelid toward its observed closure
};

inline constexpr double kNoObservation = std::numeric_limits<double>::quiet_NaN();

struct LandmarkFit {
  FlameParams params;      // shape [n_shape], expr [n_expr], jaw_pose, eyelids; the rest zero
  Camera camera;           // the photo's camera, with the head's pose as camera_from_world
  ViewAngles view;         // ViewAnglesOf(camera.rotation())
  Landmarks68 fitted{};    // the fitted landmarks projected (NaN where the model has none)
  double rms_inner_px = 0;  // RMS distance of points 17–67 to the detected ones, pixels
  double rms_jaw_px = 0;    // same for the jaw line 0–16
  double face_size_px = 0;  // s
  int iterations = 0;       // Levenberg–Marquardt steps, both stages
};

// INVALID_ARGUMENT for a head without the inner landmarks, non-finite or coincident points, a
// non-positive image size or options out of range (named).
absl::StatusOr<LandmarkFit> FitLandmarks(const HeadModel& head, const Landmarks68& points, int width, int height,
                                         const LandmarkFitOptions& options = {});

// Tracking (the same solver on a sequence): the next frame of the same person and camera, started
// at `previous` (a fit of the frame before, same options), β and focal held at previous's, and
// temporal smoothing priors temporal_weight·(x − x_previous) on ψ, jaw and eyelids; one stage.
// An eyelid closure seen in the image (`eyelids_observed`, [left, right], NaN: none; PhotoTracker
// reads them with MeasureEyeAperture) adds eyelid_observation_weight·(e_k − observed_k): on a
// blink face-api's eye points stay nearly open, so without it the lids follow little of it.
absl::StatusOr<LandmarkFit> FitLandmarksNext(const HeadModel& head, const Landmarks68& points,
                                             const LandmarkFit& previous, const LandmarkFitOptions& options = {},
                                             const std::array<double, 2>& eyelids_observed = {kNoObservation,
                                                                                              kNoObservation});

}  // namespace gaia
