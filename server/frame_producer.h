// File: frame_producer.h
//
// StreamSession and ProduceFrame: one frame of one identity on the executor thread — animate
// (LBS, expression branch, lift, skin), then render and encode a JPEG/PNG, or pack the dynamic
// Gaussian buffer — with per-stage timings. Responses larger than the message limit are split
// into chunks here (ChunkFrame, ChunkStatic).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/avatar/avatar.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/image_encoder.h"
#include "core/render/camera.h"
#include "core/render/render_types.h"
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
};

// Fills frame's payload (whole), format, size and timings (queue_ms is the caller's).
absl::Status ProduceFrame(Executor& executor, StreamSession& session, const FlameParams& params, uint64_t sequence,
                          v1::Frame* frame);

// The identity-constant Gaussian part of a session (GAUSSIANS_* outputs).
std::string StaticGaussianPayload(StreamSession& session);

GaussianDType DTypeOf(v1::OutputFormat format);

// Splits a frame (whole payload) into responses of at most `max_message_bytes`.
void ChunkFrame(const v1::Frame& frame, size_t max_message_bytes, std::vector<v1::AnimateResponse>& out);
void ChunkStatic(const std::string& payload, size_t max_message_bytes, std::vector<v1::AnimateResponse>& out);

}  // namespace gaia
