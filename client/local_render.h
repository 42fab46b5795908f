// File: local_render.h
//
// LocalRender: gaia-client's `replay --format rig --render-local`: each frame's Gaussians,
// animated on the client from the RIG stream (core/rig/rig_animator.h), drawn with the core
// splatting renderer at the stream's camera and background and encoded as PNG, with the time
// each step took (the client's local animate + render rate).
//
//   LocalRender local;
//   ASSIGN_OR_RETURN(const std::string& png, local.Draw(animator));
//   std::printf("%s\n", local.StatsLine().c_str());
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "core/encode/image_encoder.h"
#include "core/render/render_types.h"
#include "core/render/renderer.h"
#include "core/rig/rig_animator.h"

namespace gaia::client {

class LocalRender {
 public:
  LocalRender();

  // Renders the animator's current cloud; the PNG bytes stay valid until the next call.
  absl::StatusOr<std::string> Draw(const RigAnimator& animator);

  // "local: F frames, animate A ms, render R ms, png P ms per frame (X FPS animate + render)".
  std::string StatsLine() const;

 private:
  Renderer renderer_;
  ImageEncoder encoder_;
  RenderOutput image_;
  int frames_ = 0;
  double animate_ms_ = 0, render_ms_ = 0, png_ms_ = 0;
};

}  // namespace gaia::client
