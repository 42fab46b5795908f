// File: camera.cc
//
// The orbit camera and camera validation of camera.h (the JSON form: core/io/camera_json.h).
//
//   Camera cam = OrbitCamera({.yaw = 0.3, .pitch = 0.1, .radius = 2.7}, 512, 512);
#include "core/render/camera.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"

namespace gaia {
namespace {

constexpr double kRotationTolerance = 1e-4;

}  // namespace

Camera OrbitCamera(const OrbitParams& orbit, int width, int height) {
  const double cp = std::cos(orbit.pitch), sp = std::sin(orbit.pitch);
  const double cy = std::cos(orbit.yaw), sy = std::sin(orbit.yaw);
  const Vec3d direction(cp * sy, sp, cp * cy);  // unit vector from the target to the camera
  const Vec3d position = orbit.target + orbit.radius * direction;

  Vec3d forward = orbit.target - position;
  const double distance = forward.norm();
  // A zero radius has no "towards the target"; look along −direction as the orbit would.
  forward = distance > 0 ? Vec3d(forward / distance) : Vec3d(-direction);
  Vec3d x = forward.cross(Vec3d::UnitY());
  const double x_norm = x.norm();
  if (x_norm > 1e-12) {
    x /= x_norm;
  } else {
    // Looking straight up or down (pitch ±90°): the limit of forward × up for this yaw.
    x = Vec3d(cy, 0.0, -sy);
  }
  const Vec3d y = forward.cross(x);

  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = orbit.normalized_focal * width;
  camera.fy = orbit.normalized_focal * height;
  camera.cx = 0.5 * width;
  camera.cy = 0.5 * height;
  Mat3d rotation;
  rotation.row(0) = x.transpose();
  rotation.row(1) = y.transpose();
  rotation.row(2) = forward.transpose();
  camera.camera_from_world = Mat4d::Identity();
  camera.camera_from_world.topLeftCorner<3, 3>() = rotation;
  camera.camera_from_world.topRightCorner<3, 1>() = -(rotation * position);
  return camera;
}

absl::Status ValidateCamera(const Camera& camera) {
  if (camera.width < 1 || camera.width > kMaxCameraSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: width %d is outside [1, %d]", camera.width, kMaxCameraSide));
  }
  if (camera.height < 1 || camera.height > kMaxCameraSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: height %d is outside [1, %d]", camera.height, kMaxCameraSide));
  }
  const std::pair<const char*, double> focals[] = {{"fx", camera.fx}, {"fy", camera.fy}};
  for (const auto& [name, value] : focals) {
    if (!std::isfinite(value) || value <= 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("camera: %s = %g must be finite and > 0", name, value));
    }
  }
  const std::pair<const char*, double> centre[] = {{"cx", camera.cx}, {"cy", camera.cy}};
  for (const auto& [name, value] : centre) {
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("camera: %s = %g is not finite", name, value));
    }
  }
  if (!std::isfinite(camera.znear) || !std::isfinite(camera.zfar) || camera.znear <= 0 ||
      camera.zfar <= camera.znear) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "camera: znear = %g, zfar = %g (need finite 0 < znear < zfar)", camera.znear, camera.zfar));
  }
  const Mat4d& m = camera.camera_from_world;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m(r, c))) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "camera: world_to_camera[%d] (row %d, column %d) is not finite", 4 * r + c, r, c));
      }
    }
  }
  if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "camera: world_to_camera: last row is (%g, %g, %g, %g), must be (0, 0, 0, 1)", m(3, 0),
        m(3, 1), m(3, 2), m(3, 3)));
  }
  const Mat3d r = camera.rotation();
  const double orthonormal_error = (r.transpose() * r - Mat3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormal_error > kRotationTolerance) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "camera: world_to_camera: rotation is not orthonormal (max |RᵀR − I| = %g > %g)",
        orthonormal_error, kRotationTolerance));
  }
  const double det = r.determinant();
  if (det < 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "camera: world_to_camera: rotation is a reflection (det = %g, must be +1)", det));
  }
  return absl::OkStatus();
}

}  // namespace gaia
