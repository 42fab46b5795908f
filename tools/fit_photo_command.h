// File: fit_photo_command.h
//
// `gaia-tool fit-photo PHOTO --out fit.json [--preview fit.png] [--avatar DIR] [--seed S]
// [--face-models DIR] [--head-model procedural|FILE.npz]`: FitPhoto (core/photo/photo_fit.h) on
// one JPEG/PNG file. With --avatar, the photo's identity (CreatePhotoIdentity, procedural
// generator, T = 256, seed S) is rendered into DIR at 512²: neutral.png (frontal), smile.png,
// jaw_open.png, brow_raise.png, frown.png, turn_left.png / turn_right.png (orbit yaw ∓20°), and
// sheet.png (those seven side by side).
// fit.json holds the detection (score, box [x, y, w, h]), the 68 detected and fitted landmarks
// (pixels), their RMS distances, the view (yaw, pitch, roll in degrees, view_angles.h), the
// photo's camera (camera.h JSON, world = the head model's frame), the fitted FLAME parameters
// (flame_params_json.h keys: shape, expr, jaw_pose, eyelids) and the neutral identity's
// (`neutral`: the shape alone — expression, jaw and eyelids removed). The preview is the photo
// with the fitted mesh's front-facing face triangles drawn over it, the detected landmarks
// (green) and the fitted ones (red), cropped to the face (1.8× its box) and scaled to 512 px.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"

namespace gaia {

struct FitPhotoOptions {
  std::string photo_path;
  std::string out_path;      // fit.json (required)
  std::string preview_path;  // .png, optional
  std::string face_models;   // the face-api weights folder
  std::string head_model = "procedural";
  std::string avatar_dir;    // optional
  uint64_t seed = 0;
};

absl::Status RunFitPhoto(const FitPhotoOptions& options);

}  // namespace gaia
