// File: animate_stream.h
//
// One Animate stream with the synchronous gRPC API: a writer thread sends the StreamConfig, the
// track's frames (sequence = the running frame index, paced at `fps` if set) and EndOfStream;
// the calling thread reads until the server ends the stream. Every stream carries the
// `x-avatar-id` metadata.
//
//   StreamPlan plan{config, &track, /*fps=*/25};
//   StreamCounters counters;
//   ASSIGN_OR_RETURN(ReplayStats stats, RunAnimateStream(client.stub(), plan, &sink, counters));
#pragma once

#include <atomic>
#include <cstdint>

#include "absl/status/statusor.h"
#include "client/replay_stats.h"
#include "client/stream_receiver.h"
#include "client/track_file.h"
#include "gaia/v1/avatar.grpc.pb.h"

namespace gaia::client {

struct StreamPlan {
  gaia::v1::StreamConfig config;      // identity_id, output, policy, expr_dim
  const FlameTrack* track = nullptr;  // expr already padded to config.expr_dim
  double fps = 0;                     // frames per second to send; 0 = as fast as the stream takes
  double loop_seconds = 0;            // > 0: replay the track in a loop for this long; 0: once
};

// Live counts of a running stream, for a progress bar on another thread.
struct StreamCounters {
  std::atomic<uint64_t> frames_sent{0};
  std::atomic<uint64_t> frames_received{0};
};

// Runs the stream to its end. Errors: the final gRPC status if not OK ("Animate: UNAVAILABLE:
// ..."), the first in-band ERROR, malformed chunking, or the sink's error (which cancels the
// stream).
absl::StatusOr<ReplayStats> RunAnimateStream(gaia::v1::AvatarService::Stub& stub,
                                             const StreamPlan& plan, StreamSink* sink,
                                             StreamCounters& counters);

}  // namespace gaia::client
