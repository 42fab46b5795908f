#include "client/local_render.h"

#include <chrono>

#include "absl/strings/str_format.h"
#include "core/render/gaussian_cloud.h"
#include "core/util/timing.h"

namespace gaia::client {

LocalRender::LocalRender() : renderer_(0) {}

absl::StatusOr<std::string> LocalRender::Draw(const RigAnimator& animator) {
  // A frame's values come from the server: what the renderer is given must be a valid cloud.
  if (absl::Status s = ValidateGaussianCloud(animator.cloud()); !s.ok()) return s;
  const RigStatic& part = animator.part();
  const RigAnimatorTimings& t = animator.timings();
  animate_ms_ += t.decode_ms + t.lbs_ms + t.skin_ms;
  auto start = std::chrono::steady_clock::now();
  RenderOptions options;
  options.background = part.background;
  renderer_.Render(animator.cloud(), part.camera, options, image_);
  render_ms_ += MsSince(start);
  start = std::chrono::steady_clock::now();
  std::string png;
  ImageEncoding encoding;
  encoding.format = ImageFormat::kPng;
  if (absl::Status s = encoder_.Encode(image_.rgb.data(), image_.width, image_.height, encoding, png); !s.ok()) {
    return s;
  }
  png_ms_ += MsSince(start);
  ++frames_;
  return png;
}

std::string LocalRender::StatsLine() const {
  const double n = frames_ > 0 ? frames_ : 1;
  const double per_frame = (animate_ms_ + render_ms_) / n;
  return absl::StrFormat("local: %d frames, animate %.2f ms, render %.2f ms, png %.2f ms per frame (%.1f FPS animate + render)",
                         frames_, animate_ms_ / n, render_ms_ / n, png_ms_ / n, per_frame > 0 ? 1000.0 / per_frame : 0.0);
}

}  // namespace gaia::client
