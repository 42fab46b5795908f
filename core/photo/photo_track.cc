#include "core/photo/photo_track.h"

#include "core/head/lbs.h"
#include "core/photo/eye_aperture.h"
#include "core/photo/photo_fit.h"
#include "core/render/camera.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

Mat3d FrontalRotation() { return OrbitCamera({}, 1, 1).rotation(); }

}  // namespace

PhotoTracker::PhotoTracker(const FaceModels& models, const HeadModel& head, const LandmarkFitOptions& options)
    : models_(models), head_(head), options_(options) {}

absl::StatusOr<LandmarkFit> PhotoTracker::Next(std::span<const uint8_t> bytes, const std::string& field) {
  if (!previous_) {
    ASSIGN_OR_RETURN(PhotoFit photo, FitPhoto(models_, head_, bytes, field, options_));
    shape_ = photo.fit.params.shape;
    root_joint_ = RootJoint(head_, shape_);
    first_translation_ = photo.fit.camera.translation();
    previous_ = std::move(photo.fit);
    open_aperture_ = MeasureEyeAperture(photo.image, photo.face.landmarks);
    return *previous_;
  }
  ASSIGN_OR_RETURN(const PhotoFit photo, FindPhotoFace(models_, bytes, field));
  const std::array<double, 2> aperture = MeasureEyeAperture(photo.image, photo.face.landmarks);
  const std::array<double, 2> closure = EyelidClosuresObserved(aperture, open_aperture_);
  absl::StatusOr<LandmarkFit> fit = FitLandmarksNext(head_, photo.face.landmarks, *previous_, options_, closure);
  if (!fit.ok()) return absl::Status(fit.status().code(), field + ": " + std::string(fit.status().message()));
  previous_ = *fit;
  return fit;
}

FlameParams PhotoTracker::ReplayFrame(const LandmarkFit& fit) const {
  return gaia::ReplayFrame(fit, root_joint_, first_translation_);
}

FlameParams ReplayFrame(const LandmarkFit& fit, const Vec3d& root_joint, const Vec3d& first_translation) {
  const Mat3d front = FrontalRotation();
  const Mat3d r = front.transpose() * fit.camera.rotation();  // R_k
  const Eigen::AngleAxisd axis_angle(r);
  const Vec3d omega = axis_angle.angle() * axis_angle.axis();
  Vec3d sideways = fit.camera.translation() - first_translation;  // Δ_k, camera axes
  sideways.z() = 0;
  const Vec3d t = r * root_joint - root_joint + front.transpose() * sideways;
  FlameParams out;
  out.expr = fit.params.expr;
  out.jaw_pose = fit.params.jaw_pose;
  out.eyelids = fit.params.eyelids;
  for (int k = 0; k < 3; ++k) {
    out.rotation[k] = static_cast<float>(omega[k]);
    out.translation[k] = static_cast<float>(t[k]);
  }
  return out;
}

Vec3d RootJoint(const HeadModel& head, const std::vector<float>& shape) {
  FlameParams shaped;
  shaped.shape = shape;
  return PoseHeadReference(head, shaped).joints.row(kRootJoint).transpose().cast<double>();
}

}  // namespace gaia
