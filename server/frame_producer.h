// File: frame_producer.h
//
// StreamSession and ProduceFrame: one frame of one identity on the executor thread — animate
// (LBS, expression branch, compose, lift, skin), then render and encode a JPEG/PNG, or pack the
// dynamic Gaussian buffer — with per-stage timings, into a Frame message the session reuses
// (its payload keeps its buffer), so a steady stream's frames allocate nothing of their own.
// Messages are split into chunks by OutboundQueue (outbound_queue.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "core/avatar/avatar.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "core/encode/image_encoder.h"
#include "core/render/camera.h"
#include "core/render/render_types.h"
#include "core/rig/rig_frame.h"
#include "gaia/v1/avatar.pb.h"
#include "server/executor.h"
#include "server/proto_convert.h"

namespace gaia {

struct StreamSession {
  std::string identity_id;
  std::unique_ptr<Avatar> avatar;
  OutputSpec output;
  Camera camera;
  ImageEncoding encoding;
  RenderOutput render;
  GaussianQuantizedEncoder quantized;  // GAUSSIANS_Q
  RigFrameEncoder rig;                 // RIG
  int expr_dim = 0;                    // the stream's ψ components (RIG sends these)
  std::vector<int> every_gaussian;     // RIG under AGORA's composition: the dynamic list
  v1::Frame frame;  // the frame being produced
};

// Fills `frame`'s payload (whole), format, size and stage timings but queue_ms (the caller's,
// with the sequence and time code).
absl::Status ProduceFrame(Executor& executor, StreamSession& session, const FlameParams& params, v1::Frame& frame);

// The identity-constant Gaussian part of a session (GAUSSIANS_* outputs; GAUSSIANS_Q: the
// identity's canonical lift, gaussian_quantized.h).
std::string StaticGaussianPayload(StreamSession& session);

GaussianDType DTypeOf(v1::OutputFormat format);

// Room left in a message for the fields of a chunk beside its payload.
inline constexpr size_t kChunkHeadroom = 1024;

}  // namespace gaia
