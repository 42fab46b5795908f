// File: camera.cc
//
// The orbit camera, camera validation and the camera JSON form of camera.h:
//   {"width":W,"height":H,"fx":..,"fy":..,"cx":..,"cy":..,"world_to_camera":[16 numbers]}
// (row-major 4×4, world → camera, OpenCV axes). Every key is required, unknown keys are errors,
// and CameraToJson writes 17 significant digits, so ParseCameraJson(CameraToJson(c)) gives back
// exactly the same doubles.
//
//   Camera cam = OrbitCamera({.yaw = 0.3, .pitch = 0.1, .radius = 2.7}, 512, 512);
//   std::string text = CameraToJson(cam);
//   ASSIGN_OR_RETURN(Camera back, ParseCameraJson(text));   // back == cam, bit for bit
#include "core/render/camera.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

using nlohmann::json;

constexpr int kMaxImageSide = 16384;
constexpr double kRotationTolerance = 1e-4;

constexpr const char* kKeys[] = {"width", "height", "fx", "fy", "cx", "cy", "world_to_camera"};

absl::StatusOr<double> FiniteNumber(const std::string& name, const json& value) {
  if (!value.is_number()) {
    return absl::InvalidArgumentError(absl::StrFormat("camera: %s: not a number", name));
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    return absl::InvalidArgumentError(absl::StrFormat("camera: %s: not a finite number", name));
  }
  return x;
}

absl::StatusOr<int> ImageSide(const std::string& name, const json& value) {
  ASSIGN_OR_RETURN(const double x, FiniteNumber(name, value));
  if (x != std::floor(x)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: %s: %.17g is not an integer", name, x));
  }
  if (x < 1 || x > kMaxImageSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: %s: %.17g is outside [1, %d]", name, x, kMaxImageSide));
  }
  return static_cast<int>(x);
}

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
  if (camera.width < 1 || camera.width > kMaxImageSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: width %d is outside [1, %d]", camera.width, kMaxImageSide));
  }
  if (camera.height < 1 || camera.height > kMaxImageSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: height %d is outside [1, %d]", camera.height, kMaxImageSide));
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

absl::StatusOr<Camera> ParseCameraJson(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrFormat("camera: malformed JSON: %s", e.what()));
  }
  if (!doc.is_object()) return absl::InvalidArgumentError("camera: expected a JSON object");
  for (const auto& [key, value] : doc.items()) {
    bool known = false;
    for (const char* name : kKeys) known = known || key == name;
    if (!known) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "camera: unknown key '%s' (expected width, height, fx, fy, cx, cy, world_to_camera)",
          key));
    }
  }
  for (const char* name : kKeys) {
    if (!doc.contains(name)) {
      return absl::InvalidArgumentError(absl::StrFormat("camera: missing key '%s'", name));
    }
  }
  Camera camera;
  ASSIGN_OR_RETURN(camera.width, ImageSide("width", doc["width"]));
  ASSIGN_OR_RETURN(camera.height, ImageSide("height", doc["height"]));
  ASSIGN_OR_RETURN(camera.fx, FiniteNumber("fx", doc["fx"]));
  ASSIGN_OR_RETURN(camera.fy, FiniteNumber("fy", doc["fy"]));
  ASSIGN_OR_RETURN(camera.cx, FiniteNumber("cx", doc["cx"]));
  ASSIGN_OR_RETURN(camera.cy, FiniteNumber("cy", doc["cy"]));
  const json& matrix = doc["world_to_camera"];
  if (!matrix.is_array() || matrix.size() != 16) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "camera: world_to_camera: expected an array of 16 numbers (row-major 4x4), got %s",
        matrix.is_array() ? absl::StrCat(matrix.size(), " elements") : matrix.type_name()));
  }
  for (int i = 0; i < 16; ++i) {
    ASSIGN_OR_RETURN(camera.camera_from_world(i / 4, i % 4),
                     FiniteNumber(absl::StrFormat("world_to_camera[%d]", i), matrix[i]));
  }
  RETURN_IF_ERROR(ValidateCamera(camera));
  return camera;
}

absl::StatusOr<Camera> ReadCameraJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrFormat("camera: cannot open '%s'", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrFormat("camera: reading '%s' failed", path));
  absl::StatusOr<Camera> camera = ParseCameraJson(buffer.str());
  if (!camera.ok()) {
    return absl::Status(camera.status().code(),
                        absl::StrCat(camera.status().message(), " (in '", path, "')"));
  }
  return camera;
}

std::string CameraToJson(const Camera& camera) {
  std::string out = absl::StrFormat(
      R"({"width":%d,"height":%d,"fx":%.17g,"fy":%.17g,"cx":%.17g,"cy":%.17g,"world_to_camera":[)",
      camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy);
  for (int i = 0; i < 16; ++i) {
    absl::StrAppendFormat(&out, "%s%.17g", i == 0 ? "" : ",",
                          camera.camera_from_world(i / 4, i % 4));
  }
  out += "]}";
  return out;
}

}  // namespace gaia
