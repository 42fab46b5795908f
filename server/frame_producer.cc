#include "server/frame_producer.h"

#include <chrono>

#include "core/util/timing.h"

namespace gaia {
namespace {

using Clock = std::chrono::steady_clock;

// Room left for the other fields of a chunk message.
constexpr size_t kChunkHeadroom = 1024;

}  // namespace

GaussianDType DTypeOf(v1::OutputFormat format) {
  return format == v1::GAUSSIANS_F16 ? GaussianDType::kF16 : GaussianDType::kF32;
}

absl::Status ProduceFrame(Executor& executor, StreamSession& s, const FlameParams& params, uint64_t sequence,
                          v1::Frame* frame) {
  const GaussianCloud& cloud = s.avatar->Animate(params);
  const AvatarTimings& t = s.avatar->timings();
  v1::StageTimings* timings = frame->mutable_timings();
  timings->set_expression_ms(t.lbs_ms + t.expression_ms + t.compose_ms + t.lift_ms);
  timings->set_skin_ms(t.skin_ms);
  frame->set_format(s.output.format);
  if (s.output.gaussians()) {
    const auto start = Clock::now();
    frame->set_payload(
        EncodeGaussianDynamic(cloud, s.avatar->rig().expression_gaussians, sequence, DTypeOf(s.output.format)));
    timings->set_encode_ms(MsSince(start));
    return absl::OkStatus();
  }
  auto start = Clock::now();
  RenderOptions options;
  options.background = s.output.background;
  executor.renderer().Render(cloud, s.camera, options, s.render);
  timings->set_render_ms(MsSince(start));
  start = Clock::now();
  if (auto st = executor.image_encoder().Encode(s.render.rgb.data(), s.camera.width, s.camera.height, s.encoding,
                                                *frame->mutable_payload());
      !st.ok()) {
    return st;
  }
  timings->set_encode_ms(MsSince(start));
  frame->set_width(s.camera.width);
  frame->set_height(s.camera.height);
  return absl::OkStatus();
}

std::string StaticGaussianPayload(StreamSession& s) {
  return EncodeGaussianStatic(s.avatar->cloud(), s.avatar->rig().expression_gaussians, DTypeOf(s.output.format));
}

void ChunkFrame(const v1::Frame& frame, size_t max_message_bytes, std::vector<v1::AnimateResponse>& out) {
  const std::vector<std::string_view> chunks = ChunkPayload(frame.payload(), max_message_bytes - kChunkHeadroom);
  for (size_t i = 0; i < chunks.size(); ++i) {
    v1::Frame* f = out.emplace_back().mutable_frame();
    f->set_sequence(frame.sequence());
    f->set_time_code(frame.time_code());
    f->set_format(frame.format());
    f->set_payload(std::string(chunks[i]));
    f->set_chunk_index(static_cast<int>(i));
    f->set_chunk_count(static_cast<int>(chunks.size()));
    *f->mutable_timings() = frame.timings();
    f->set_width(frame.width());
    f->set_height(frame.height());
  }
}

void ChunkStatic(const std::string& payload, size_t max_message_bytes, std::vector<v1::AnimateResponse>& out) {
  const std::vector<std::string_view> chunks = ChunkPayload(payload, max_message_bytes - kChunkHeadroom);
  for (size_t i = 0; i < chunks.size(); ++i) {
    v1::GaussianStatic* g = out.emplace_back().mutable_gaussian_static();
    g->set_payload(std::string(chunks[i]));
    g->set_chunk_index(static_cast<int>(i));
    g->set_chunk_count(static_cast<int>(chunks.size()));
  }
}

}  // namespace gaia
