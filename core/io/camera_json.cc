#include "core/io/camera_json.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

using nlohmann::json;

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
  if (x < 1 || x > kMaxCameraSide) {
    return absl::InvalidArgumentError(
        absl::StrFormat("camera: %s: %.17g is outside [1, %d]", name, x, kMaxCameraSide));
  }
  return static_cast<int>(x);
}

}  // namespace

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
  ASSIGN_OR_RETURN(const std::string text, ReadFileBytes(path, "camera"));
  absl::StatusOr<Camera> camera = ParseCameraJson(text);
  if (!camera.ok()) return WithPath(camera.status(), path);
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
