// File: avatar_command.h
//
// gaia-tool's avatar commands (procedural or neural generator, fast pipeline):
//
//   gaia-tool render --head-model procedural|FILE.npz [--generator neural --weights W.safetensors]
//                    --seed S [--params PARAMS.json]
//                    [--camera CAM.json | --yaw Y --pitch P --radius R] [--resolution R]
//                    [--uv-resolution T] [--nearest-blendweight] [--background r,g,b] --out x.png
//   gaia-tool export-ply --head-model ... --seed S [--params PARAMS.json] [--uv-resolution T] --out x.ply
//   gaia-tool avatar-sheet --kind grid|turn [--head-model ...] [--resolution R] --out sheet.png
//
// Angles in radians; --radius is a multiple of the default framing distance (1 = the whole
// head fills the frame). `render` writes a display-referred PNG (as render-ply does);
// `export-ply` writes the posed Gaussians as a standard 3DGS .ply.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"

namespace gaia {

inline constexpr int kMaxImageResolution = 4096;

struct AvatarCommandOptions {
  std::string head_model = "procedural";
  std::string generator = "procedural";  // or "neural" with `weights`
  std::string weights;
  std::string expression_approx = "none";  // neural only: none | lowrank:K[:N]
  uint64_t seed = 0;
  std::string params_path;        // FLAME parameters JSON; empty = neutral
  std::string camera_path;        // camera JSON; empty = orbit
  double yaw = 0, pitch = 0, radius = 1.0;
  int resolution = 512;           // image size of the orbit camera
  int uv_resolution = 256;        // T
  bool nearest_blendweight = false;
  std::string background = "1,1,1";
  std::string kind = "grid";      // avatar-sheet
  std::string out_path;
};

// INVALID_ARGUMENT naming the flag.
absl::Status ValidateAvatarCommandOptions(const AvatarCommandOptions& options);

absl::Status RunAvatarRender(const AvatarCommandOptions& options);
absl::Status RunAvatarExportPly(const AvatarCommandOptions& options);
absl::Status RunAvatarSheet(const AvatarCommandOptions& options);
// Writes a random-weight neural generator file (core/generator/neural/random_weights.h) at
// T = uv_resolution with `expression` none|full|fork.
absl::Status RunRandomWeights(const AvatarCommandOptions& options, const std::string& expression);

}  // namespace gaia
