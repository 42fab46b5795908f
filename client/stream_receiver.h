// File: stream_receiver.h
//
// The reading side of an Animate stream: takes each AnimateResponse, reassembles the chunked
// Gaussian-static and frame payloads, hands the complete ones to a StreamSink, reports in-band
// WARNING and ERROR statuses on stderr, and counts what arrived (frames, payload bytes, latency
// per frame from SendTimes, the server's stale-drop count).
//
//   StreamReceiver receiver(&sink, &send_times);
//   while (stream->Read(&response)) RETURN_IF_ERROR(receiver.Receive(response));
//   if (!receiver.in_band_error().ok()) ...
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "client/chunk_assembler.h"
#include "client/replay_stats.h"
#include "client/send_times.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia::client {

// Receives the complete payloads of a stream, in stream order, on the reading thread.
class StreamSink {
 public:
  virtual ~StreamSink() = default;
  // The identity-constant part of a Gaussian stream, once, before the first frame.
  virtual absl::Status OnGaussianStatic(const std::string& payload) = 0;
  // A frame's whole payload: a JPEG/PNG file or a dynamic Gaussian buffer.
  virtual absl::Status OnFrame(uint64_t sequence, const std::string& payload) = 0;
};

class StreamReceiver {
 public:
  // `sink` may be null (only counting, as in load mode); `send_times` must outlive the receiver.
  StreamReceiver(StreamSink* sink, const SendTimes* send_times);

  // INVALID_ARGUMENT for malformed chunking; a sink's error as it is. In-band statuses are not
  // errors here (see in_band_error).
  absl::Status Receive(const gaia::v1::AnimateResponse& response);

  // The first in-band ERROR status, as an absl::Status with its code; OK if none came.
  const absl::Status& in_band_error() const { return in_band_error_; }
  // Frames, bytes, latencies and drops so far (elapsed_s and frames_sent are the caller's).
  const ReplayStats& stats() const { return stats_; }

 private:
  absl::Status ReceiveFrame(const gaia::v1::Frame& frame);
  absl::Status ReceiveStatic(const gaia::v1::GaussianStatic& part);
  void ReceiveStatus(const gaia::v1::InBandStatus& status);

  StreamSink* sink_;
  const SendTimes* send_times_;
  ChunkAssembler frames_{"frame"};
  ChunkAssembler static_{"gaussian_static"};
  ReplayStats stats_;
  absl::Status in_band_error_;
};

}  // namespace gaia::client
