#include "client/animate_stream.h"

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "client/avatar_client.h"
#include "client/send_times.h"
#include "common/flame_frame.h"

namespace gaia::client {
namespace {

using AnimateStream = grpc::ClientReaderWriter<gaia::v1::AnimateRequest, gaia::v1::AnimateResponse>;

// Tells the writer to stop, waking it from its pacing sleep.
class StopSignal {
 public:
  void Stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    wake_.notify_all();
  }
  // Sleeps until `when`; false if stopped (before or while sleeping).
  bool SleepUntil(Clock::time_point when) {
    std::unique_lock<std::mutex> lock(mutex_);
    return !wake_.wait_until(lock, when, [this] { return stopped_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopped_ = false;
};

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

gaia::v1::AnimateRequest FrameRequest(const StreamPlan& plan, uint64_t index) {
  const FlameTrack& track = *plan.track;
  gaia::v1::AnimateRequest request;
  *request.mutable_frame() =
      ToFlameFrame(track.frames[index % track.frames.size()], index,
                   TrackTimeCode(track, static_cast<int64_t>(index), plan.fps), track.has_eyelids);
  return request;
}

// The writer thread: config, frames (paced, once or looped), end of stream. Returns early when
// the stream breaks or is stopped.
void WriteStream(AnimateStream& stream, const StreamPlan& plan, SendTimes& send_times,
                 StopSignal& stop, StreamCounters& counters) {
  gaia::v1::AnimateRequest config;
  *config.mutable_config() = plan.config;
  if (!stream.Write(config)) return;
  const Clock::time_point start = Clock::now();
  const uint64_t track_frames = plan.track->frames.size();
  for (uint64_t index = 0;; ++index) {
    if (plan.loop_seconds <= 0 && index >= track_frames) break;
    const Clock::time_point due =
        plan.fps > 0 ? start + Seconds(static_cast<double>(index) / plan.fps) : Clock::now();
    if (!stop.SleepUntil(due)) return;
    if (plan.loop_seconds > 0 && Clock::now() >= start + Seconds(plan.loop_seconds)) break;
    const gaia::v1::AnimateRequest request = FrameRequest(plan, index);
    send_times.Record(index, Clock::now());
    if (!stream.Write(request)) return;
    counters.frames_sent.store(index + 1);
  }
  gaia::v1::AnimateRequest end;
  end.mutable_end();
  if (stream.Write(end)) stream.WritesDone();
}

// Reads until the server ends the stream or a response cannot be taken.
absl::Status ReadStream(AnimateStream& stream, StreamReceiver& receiver, StreamCounters& counters) {
  gaia::v1::AnimateResponse response;
  while (stream.Read(&response)) {
    const absl::Status status = receiver.Receive(response);
    counters.frames_received.store(receiver.stats().frames_received);
    if (!status.ok()) return status;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ReplayStats> RunAnimateStream(gaia::v1::AvatarService::Stub& stub,
                                             const StreamPlan& plan, StreamSink* sink,
                                             StreamCounters& counters) {
  const Clock::time_point opened = Clock::now();
  grpc::ClientContext context;
  AddAvatarId(context, plan.config.identity_id());
  const std::unique_ptr<AnimateStream> stream = stub.Animate(&context);
  SendTimes send_times;
  StopSignal stop;
  std::thread writer([&] { WriteStream(*stream, plan, send_times, stop, counters); });

  StreamReceiver receiver(sink, &send_times);
  const absl::Status read_status = ReadStream(*stream, receiver, counters);
  if (!read_status.ok()) {
    context.TryCancel();
    gaia::v1::AnimateResponse ignored;
    while (stream->Read(&ignored)) {
    }
  }
  stop.Stop();
  writer.join();
  const grpc::Status final_status = stream->Finish();

  if (!read_status.ok()) return read_status;
  if (!receiver.in_band_error().ok()) return receiver.in_band_error();
  if (!final_status.ok()) return FromGrpcStatus("Animate", final_status);
  ReplayStats stats = receiver.stats();
  stats.frames_sent = counters.frames_sent.load();
  stats.elapsed_s = std::chrono::duration<double>(Clock::now() - opened).count();
  return stats;
}

}  // namespace gaia::client
