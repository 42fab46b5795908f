// File: animate_stream.h
//
// One Animate stream (callback API). The reactor is a thin shell; StreamCore holds the state,
// shared with the executor, which may outlive the reactor by one frame:
//
//   reads    one in flight. The first message must be a StreamConfig (else FAILED_PRECONDITION);
//            frames are validated on arrival (INVALID_ARGUMENT ends the stream, naming the field).
//            LATEST keeps one pending frame (a newer one replaces it: a stale drop); LOSSLESS
//            queues up to kLosslessQueue and stops reading while full, so gRPC flow control slows
//            the client.
//   work     the stream schedules itself on the executor while it has pending frames and room
//            for output; one frame per turn (round-robin across streams).
//   writes   one in flight. LATEST replaces a produced frame that has not started writing by a
//            newer one (a stale drop); LOSSLESS produces only while fewer than
//            kLosslessOutputs frames wait.
//   end      after EndOfStream (or the client's half-close) the accepted frames are finished,
//            then StreamStats, then OK. Drain (SIGTERM) does the same with an in-band status.
#pragma once

#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.pb.h"
#include "server/avatar_runtime.h"
#include "server/frame_producer.h"

namespace gaia {

class StreamCore;

class AnimateReactor : public grpc::ServerBidiReactor<v1::AnimateRequest, v1::AnimateResponse> {
 public:
  explicit AnimateReactor(std::shared_ptr<StreamCore> core);
  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

  v1::AnimateRequest request;
  v1::AnimateResponse response;

 private:
  std::shared_ptr<StreamCore> core_;
};

class StreamCore : public std::enable_shared_from_this<StreamCore> {
 public:
  static constexpr size_t kLosslessQueue = 4;
  static constexpr size_t kLosslessOutputs = 2;

  // `on_done` runs once when the reactor is done (the service's stream accounting).
  StreamCore(AvatarRuntime& runtime, std::function<void()> on_done);

  // From the reactor (gRPC threads).
  void Start(AnimateReactor* reactor);
  void ReadDone(bool ok);
  void WriteDone(bool ok);
  void Cancelled();
  void Done();
  // From the service: finish the accepted frames, tell the client, end with OK.
  void Drain(const std::string& reason);
  // From the service's timer: a Keepalive when nothing was written for `idle` (proxies with idle
  // timeouts keep the stream).
  void KeepaliveIfIdle(std::chrono::steady_clock::duration idle);

 private:
  struct Pending {
    FlameParams params;
    std::optional<Camera> camera;
    uint64_t sequence = 0;
    double time_code = 0;
    std::chrono::steady_clock::time_point received;
  };

  // All with mu_ held.
  void AcceptConfig(const v1::StreamConfig& config);
  void AcceptFrame(const v1::FlameFrame& frame);
  void ContinueReading();
  void ScheduleIfReady();
  bool ReadyForWork() const;
  void Push(std::vector<v1::AnimateResponse> responses, bool is_frame);
  void TryWrite();
  void Fail(const grpc::Status& status);
  void MaybeFinish();

  // Executor thread.
  bool Setup();
  bool Turn();

  AvatarRuntime& runtime_;
  std::function<void()> on_done_;
  std::mutex mu_;
  AnimateReactor* reactor_ = nullptr;  // null once done
  bool configured_ = false, ready_ = false, lossless_ = false;
  bool read_in_flight_ = false, read_paused_ = false, input_ended_ = false;
  bool write_in_flight_ = false, scheduled_ = false, finished_ = false, stats_queued_ = false;
  std::optional<grpc::Status> final_status_;
  int expr_dim_ = 0;
  std::string identity_id_;
  std::deque<Pending> pending_;
  struct Outbound {
    v1::AnimateResponse response;
    bool frame_start;  // the first chunk of a frame (LATEST may replace the whole frame)
    uint64_t frame_id;
  };
  std::deque<Outbound> outbound_;
  uint64_t frames_queued_out_ = 0, next_frame_id_ = 0;
  std::chrono::steady_clock::time_point last_write_ = std::chrono::steady_clock::now();
  v1::StreamStats stats_;
  StreamSession session_;  // executor thread only (after Setup)
  v1::StreamConfig accepted_;
};

}  // namespace gaia
