// File: photo_track.h
//
// PhotoTracker: the landmark fit on a sequence of images of one person and one camera (issue 17's
// tracking, `gaia-client track`). The first image with a usable face is fitted as a photo
// (FitPhoto: β, focal and the rest); each later one starts at the frame before (FitLandmarksNext:
// β and focal held, temporal smoothing of ψ, jaw and eyelids), with each eyelid pulled toward the
// closure its pixels show (eye_aperture.h: EyelidClosureObserved of the frame's aperture against
// the widest the track has seen of that eye, so a track should start with open eyes; until an eye
// is read, it has no observation). An image FitPhoto rejects (no face,
// a face under kMinFaceSidePx, not an image) leaves the tracker as it was.
//
// ReplayFrame(fit) is the FLAME frame that replays a fit in front of the frontal camera (the orbit
// at yaw = pitch = 0, whose rotation R_front the fit's camera starts from: camera = R_front·R_k·v +
// t_k, landmark_fit.h). The head's rotation is R_k; its translation is the sideways motion since
// the first fitted frame, Δ_k = (t_k − t₀) with its depth component (camera z) zeroed, in FLAME's
// convention of a global rotation about the root joint J₀ (lbs.h):
//
//   T_k = R_k·J₀ − J₀ + R_frontᵀ·Δ_k   so that   R_front·(R_k(v − J₀) + J₀ + T_k) + t₀ = R_front·R_k·v + t₀ + Δ_k
//
// with J₀ that of the fitted shape β: the head turns about its neck and moves across the image as
// in the photos. Depth is dropped because one camera's landmarks do not tell it apart from the
// face's size and expression: on a rendered sequence at constant depth the fitted t_z swung by
// 10 cm (4 % of the distance) with the jaw's opening. ψ, jaw and eyelids are the fit's; neck and
// eyes stay zero.
//
//   PhotoTracker tracker(models, head);
//   absl::StatusOr<LandmarkFit> fit = tracker.Next(bytes, "frame_0001.png");
//   if (fit.ok()) track.frames.push_back(tracker.ReplayFrame(*fit));
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/face/face_analysis.h"
#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "core/photo/landmark_fit.h"
#include "core/util/math.h"

namespace gaia {

class PhotoTracker {
 public:
  // `models` and `head` must outlive the tracker.
  PhotoTracker(const FaceModels& models, const HeadModel& head, const LandmarkFitOptions& options = {});

  // The next image's fit. INVALID_ARGUMENT prefixed by `field` for an image FitPhoto rejects.
  absl::StatusOr<LandmarkFit> Next(std::span<const uint8_t> bytes, const std::string& field);

  // ReplayFrame of `fit` (a fit this tracker returned) with the first fit's J₀ and t₀.
  FlameParams ReplayFrame(const LandmarkFit& fit) const;

  // β of the first fit (empty before it): the tracked person's shape.
  const std::vector<float>& shape() const { return shape_; }

 private:
  const FaceModels& models_;
  const HeadModel& head_;
  LandmarkFitOptions options_;
  std::optional<LandmarkFit> previous_;
  std::vector<float> shape_;          // β of the first fit
  Vec3d first_translation_ = Vec3d::Zero();  // t₀
  Vec3d root_joint_ = Vec3d::Zero();  // J₀ of β
  std::array<double, 2> open_aperture_{};  // the widest MeasureEyeAperture so far, per eye (NaN: none read)
};

// The FLAME frame that replays `fit` (above): rotation R_k, translation T_k for the root joint
// J₀ = `root_joint` of the fit's β and the first frame's camera translation t₀.
FlameParams ReplayFrame(const LandmarkFit& fit, const Vec3d& root_joint, const Vec3d& first_translation);

// J₀ of `head` with shape β.
Vec3d RootJoint(const HeadModel& head, const std::vector<float>& shape);

}  // namespace gaia
