// File: gaussian_stream_decoder.h
//
// GaussianStreamDecoder: a Gaussian output's static part and frames decoded whatever the format
// (GAUSSIANS_F32/F16: core/encode/gaussian_buffer.h; GAUSSIANS_Q: gaussian_quantized.h; RIG:
// animated here, core/rig/rig_animator.h), into one cloud that each frame updates. Errors name the part ("gaussian_static: …" or the decoder's).
//
//   GaussianStreamDecoder decoder(format);
//   RETURN_IF_ERROR(decoder.SetStatic(static_payload));
//   ASSIGN_OR_RETURN(uint64_t sequence, decoder.Apply(frame_payload));   // decoder.cloud()
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "core/rig/rig_animator.h"
#include "core/util/parallel.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia::client {

class GaussianStreamDecoder {
 public:
  explicit GaussianStreamDecoder(gaia::v1::OutputFormat format) : format_(format) {}

  absl::Status SetStatic(const std::string& payload);
  bool has_static() const { return raw_.has_value() || quantized_.has_value() || rig_.has_value(); }
  // Applies a frame to the cloud; returns the sequence it carries.
  absl::StatusOr<uint64_t> Apply(const std::string& payload);
  const GaussianCloud& cloud() const { return raw_ ? raw_->cloud : rig_ ? rig_->cloud() : cloud_; }
  // RIG: the animator (its static part's camera, its timings); null for the other formats.
  const RigAnimator* rig() const { return rig_ ? &*rig_ : nullptr; }

 private:
  gaia::v1::OutputFormat format_;
  std::optional<GaussianStaticPart> raw_;
  std::optional<GaussianQuantizedStatic> quantized_;
  GaussianCloud cloud_;  // GAUSSIANS_Q frames decode here
  ThreadPool pool_{0};   // RIG's animation
  std::optional<RigAnimator> rig_;
};

}  // namespace gaia::client
