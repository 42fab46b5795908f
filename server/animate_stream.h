// File: animate_stream.h
//
// One Animate stream (callback API). The reactor is a thin shell; StreamCore holds the state,
// shared with the executor, which may outlive the reactor by one frame:
//
//   state    kAwaitingConfig → kSettingUp → kStreaming → kClosing → kFinished (StreamState); any
//            state may end in kFinished (an error, a cancel, the reactor done). The read side
//            (`input_ended_`) is separate: the client may end its input in any state.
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
//
// A steady stream allocates nothing per frame on the server's side: the pending frames, the
// frame being produced and the outbound responses are reused (Ring, OutboundQueue), and the
// stream's executor jobs alias the stream itself.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.pb.h"
#include "server/avatar_runtime.h"
#include "server/executor.h"
#include "server/frame_producer.h"
#include "server/outbound_queue.h"
#include "server/ring.h"

namespace gaia {

class StreamCore;

// The three operations a stream asks of its call, and the messages they use: AnimateReactor
// passes them to gRPC; a test can drive a StreamCore through a fake of its own.
class StreamTransport {
 public:
  virtual ~StreamTransport() = default;
  virtual void ReadNext() = 0;  // into `request`; completes with StreamCore::ReadDone
  virtual void Write() = 0;     // `response`; completes with StreamCore::WriteDone
  virtual void End(const grpc::Status& status) = 0;

  v1::AnimateRequest request;
  v1::AnimateResponse response;
};

class AnimateReactor : public grpc::ServerBidiReactor<v1::AnimateRequest, v1::AnimateResponse>,
                       public StreamTransport {
 public:
  explicit AnimateReactor(std::shared_ptr<StreamCore> core);
  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

  void ReadNext() override { StartRead(&request); }
  void Write() override { StartWrite(&response); }
  void End(const grpc::Status& status) override { Finish(status); }

 private:
  std::shared_ptr<StreamCore> core_;
};

enum class StreamState {
  kAwaitingConfig,  // the first message must be a StreamConfig
  kSettingUp,       // config accepted; the executor finds the identity and makes the avatar
  kStreaming,       // frames are produced as they come
  kClosing,         // input over and done, StreamStats queued: the last writes, then OK
  kFinished,        // Finish called, or the reactor is gone
};

class StreamCore : public std::enable_shared_from_this<StreamCore> {
 public:
  static constexpr size_t kLosslessQueue = 4;
  static constexpr size_t kLosslessOutputs = 2;

  // `on_done` runs once when the reactor is done (the service's stream accounting).
  StreamCore(AvatarRuntime& runtime, std::function<void()> on_done);

  // From the transport (gRPC threads).
  void Start(StreamTransport* transport);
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
  // The stream's two executor jobs; posted as shared_ptrs aliasing the stream (no allocation).
  struct SetupJob : Executor::Job {
    StreamCore* core;
    explicit SetupJob(StreamCore* c) : core(c) {}
    Executor::Next Run() override { return core->Setup(); }
  };
  struct FrameJob : Executor::Job {
    StreamCore* core;
    explicit FrameJob(StreamCore* c) : core(c) {}
    Executor::Next Run() override { return core->Turn(); }
  };

  // All with mu_ held.
  void AcceptConfig(const v1::StreamConfig& config);
  void AcceptFrame(const v1::FlameFrame& frame);
  void ContinueReading();
  void ScheduleIfReady();
  bool ReadyForWork() const;
  void Schedule(Executor::Job& job);
  void DropStaleFrames();
  void TryWrite();
  void Fail(const grpc::Status& status);
  void MaybeFinish();

  // Executor thread.
  Executor::Next Setup();  // always kDone: the stream schedules its frames itself
  Executor::Next Turn();   // kRunAgain while more frames are ready

  AvatarRuntime& runtime_;
  std::function<void()> on_done_;
  std::mutex mu_;
  StreamTransport* transport_ = nullptr;  // the call; null once done
  StreamState state_ = StreamState::kAwaitingConfig;
  bool lossless_ = false;
  bool input_ended_ = false;                                // EndOfStream, half-close or drain
  bool read_in_flight_ = false, write_in_flight_ = false;   // one read, one write at a time
  bool scheduled_ = false;                                  // a job of this stream is queued or running
  std::optional<grpc::Status> final_status_;
  int expr_dim_ = 0;
  std::string identity_id_;
  Ring<Pending> pending_;
  OutboundQueue outbound_;
  uint64_t frames_queued_out_ = 0, next_frame_id_ = 0;
  std::chrono::steady_clock::time_point last_write_ = std::chrono::steady_clock::now();
  v1::StreamStats stats_;
  SetupJob setup_job_{this};
  FrameJob frame_job_{this};
  Pending current_;        // executor thread only: the frame being produced
  StreamSession session_;  // executor thread only (after Setup)
  v1::StreamConfig accepted_;
};

}  // namespace gaia
