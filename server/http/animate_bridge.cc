#include "server/http/animate_bridge.h"

namespace gaia {

std::shared_ptr<AnimateBridge> AnimateBridge::Start(v1::AvatarService::Stub& stub, const v1::StreamConfig& config,
                                                    Callbacks callbacks) {
  std::shared_ptr<AnimateBridge> bridge(new AnimateBridge(std::move(callbacks)));
  bridge->self_ = bridge;
  stub.async()->Animate(&bridge->context_, bridge.get());
  *bridge->writing_.mutable_config() = config;
  bridge->write_in_flight_ = true;
  bridge->StartWrite(&bridge->writing_);
  bridge->StartRead(&bridge->reading_);
  bridge->StartCall();
  return bridge;
}

void AnimateBridge::Send(const v1::FlameFrame& frame) {
  std::lock_guard<std::mutex> lock(mu_);
  if (done_) return;
  if (write_in_flight_) {
    if (!next_) next_.emplace();
    *next_->mutable_frame() = frame;  // latest-wins
    return;
  }
  *writing_.mutable_frame() = frame;
  write_in_flight_ = true;
  StartWrite(&writing_);
}

void AnimateBridge::OnWriteDone(bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  write_in_flight_ = false;
  if (!ok || !next_ || done_) return;
  writing_ = *std::move(next_);
  next_.reset();
  write_in_flight_ = true;
  StartWrite(&writing_);
}

void AnimateBridge::OnReadDone(bool ok) {
  if (!ok) return;  // the stream is ending; OnDone follows
  Deliver();
  StartRead(&reading_);
}

void AnimateBridge::Deliver() {
  switch (reading_.message_case()) {
    case v1::AnimateResponse::kConfig:
      callbacks_.on_config(reading_.config());
      break;
    case v1::AnimateResponse::kFrame: {
      v1::Frame& chunk = *reading_.mutable_frame();
      const bool last = chunk.chunk_count() <= 1 || chunk.chunk_index() == chunk.chunk_count() - 1;
      if (chunk.chunk_index() == 0) {
        assembling_ = std::move(chunk);
      } else {
        assembling_.mutable_payload()->append(chunk.payload());
      }
      if (last) callbacks_.on_frame(assembling_);
      break;
    }
    case v1::AnimateResponse::kGaussianStatic: {
      v1::GaussianStatic& chunk = *reading_.mutable_gaussian_static();
      if (chunk.chunk_index() == 0) assembling_static_.clear();
      assembling_static_.append(chunk.payload());
      if (chunk.chunk_count() <= 1 || chunk.chunk_index() == chunk.chunk_count() - 1) {
        if (callbacks_.on_static) callbacks_.on_static(assembling_static_);
      }
      break;
    }
    default:  // keepalives, in-band status (the stream's status follows), stats
      break;
  }
}

void AnimateBridge::OnDone(const grpc::Status& status) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    done_ = true;
  }
  callbacks_.on_done(status);
  std::shared_ptr<AnimateBridge> keep = std::move(self_);  // may be the last reference
}

}  // namespace gaia
