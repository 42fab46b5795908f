// File: animate_bridge.h
//
// AnimateBridge: one viewer page's Animate stream, a gRPC client of the AvatarService over the
// server's in-process channel, so the page's frames pass the same admission (--max-streams),
// validation, LATEST scheduling on the executor and pipeline as any gRPC client's.
//
//   writes   the StreamConfig, then frames, one write in flight; a frame sent while one is being
//            written waits in a single slot, and a newer one replaces it (latest-wins).
//   reads    whole frames (chunks joined) go to `on_frame`; the accepted config to `on_config`; a
//            Gaussian stream's static part (chunks joined) to `on_static`, before its first frame.
//   end      `on_done` once with the stream's status (Cancel ends it with CANCELLED).
//
// Callbacks run on gRPC's threads. The bridge keeps itself alive until the stream is done.
//
//   auto bridge = AnimateBridge::Start(stub, config, {on_config, on_frame, on_done});
//   bridge->Send(frame);
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.grpc.pb.h"

namespace gaia {

class AnimateBridge : public grpc::ClientBidiReactor<v1::AnimateRequest, v1::AnimateResponse> {
 public:
  struct Callbacks {
    std::function<void(const v1::StreamConfig&)> on_config;
    std::function<void(const v1::Frame&)> on_frame;  // payload whole
    std::function<void(const std::string&)> on_static;  // GaussianStatic payload, whole
    std::function<void(const grpc::Status&)> on_done;
  };

  static std::shared_ptr<AnimateBridge> Start(v1::AvatarService::Stub& stub, const v1::StreamConfig& config,
                                              Callbacks callbacks);

  void Send(const v1::FlameFrame& frame);
  void Cancel() { context_.TryCancel(); }

  void OnWriteDone(bool ok) override;
  void OnReadDone(bool ok) override;
  void OnDone(const grpc::Status& status) override;

 private:
  explicit AnimateBridge(Callbacks callbacks) : callbacks_(std::move(callbacks)) {}
  void Deliver();

  Callbacks callbacks_;
  grpc::ClientContext context_;
  std::shared_ptr<AnimateBridge> self_;  // until OnDone
  std::mutex mu_;
  v1::AnimateRequest writing_;
  std::optional<v1::AnimateRequest> next_;
  bool write_in_flight_ = false, done_ = false;
  v1::AnimateResponse reading_;
  v1::Frame assembling_;
  std::string assembling_static_;
};

}  // namespace gaia
