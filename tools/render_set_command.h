// File: render_set_command.h
//
// gaia-tool render-set: renders a list of avatar views in one process through the real pipeline
// (AvatarScene: identity branch once per identity, Animate, the fast renderer), for batch jobs
// such as ./gaia eval.
//
//   gaia-tool render-set SET.json --out DIR [--resolution R] [--uv-resolution T]
//       [--head-model procedural|FILE.npz] [--generator neural --weights W.safetensors]
//       [--background r,g,b]
//
// SET.json: the render list of render_set.h. DIR/<name>.png is each display-referred image at
// R² with the default orbit camera at the entry's yaw and pitch; DIR/renders.json lists, per
// render in input order,
//   name, image, seed, yaw, pitch,
//   camera          the camera JSON (core/render/camera.h: intrinsics + world_to_camera),
//   head_to_world   16 numbers row-major: the neck joint's rigid transform A_1 plus translation,
//                   which moves the skull and face (all but the jaw) from rest into the world,
//   landmarks       68 × [x, y, z] world points of the posed mesh (head_model.landmarks), or null
//                   where the head model's embedding has no such point,
//   landmarks_rest  the same points on the identity's rest shape (β only: no ψ, pose or eyelids),
//   landmarks_2d    68 × [u, v] pixel projections of `landmarks` (null where undefined).
// Consecutive entries of one identity (seed and β) share its identity branch run.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "tools/avatar_command.h"

namespace gaia {

// `options` carries the scene flags (head model, generator, weights, resolution, uv_resolution,
// background) and out_path, the output directory (created if missing).
absl::Status RunRenderSet(const std::string& set_path, const AvatarCommandOptions& options);

}  // namespace gaia
