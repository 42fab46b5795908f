// File: camera_json.h
//
// The JSON form of a Camera (core/render/camera.h) used by every tool:
//   {"width":W,"height":H,"fx":..,"fy":..,"cx":..,"cy":..,"world_to_camera":[16 numbers]}
// (row-major 4×4, world → camera, OpenCV axes). Every key is required, unknown keys are errors,
// and CameraToJson writes 17 significant digits, so ParseCameraJson(CameraToJson(c)) gives back
// exactly the same doubles.
//
//   std::string text = CameraToJson(cam);
//   ASSIGN_OR_RETURN(Camera back, ParseCameraJson(text));   // back == cam, bit for bit
#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/render/camera.h"

namespace gaia {

absl::StatusOr<Camera> ParseCameraJson(std::string_view json);   // then ValidateCamera
absl::StatusOr<Camera> ReadCameraJson(const std::string& path);  // file errors: file_bytes.h
std::string CameraToJson(const Camera& camera);                  // 17 significant digits

}  // namespace gaia
