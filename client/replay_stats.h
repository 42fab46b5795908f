// File: replay_stats.h
//
// What a replay measured on one stream, or on several together, and the lines gaia-client
// prints for it (docs/client.md, "Stats line"):
//
//   stats frames=150 sent=150 dropped=0 fps=24.9 p50_ms=18.20 p95_ms=25.10 p99_ms=31.70 bytes=48123
//   stream 0 frames=150 fps=24.9
//
// Latency is the time from writing frame s to receiving the last chunk of response frame s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gaia::client {

struct ReplayStats {
  uint64_t frames_received = 0;
  uint64_t frames_sent = 0;
  uint64_t frames_dropped = 0;  // as the server reports (gaia.v1.StreamStats.frames_dropped_stale)
  uint64_t payload_bytes = 0;   // frame and Gaussian-static payloads received
  double elapsed_s = 0;         // from opening the stream to its end
  std::vector<double> latencies_ms;
};

// The q-th percentile (q in [0, 100]) with linear interpolation between the closest ranks
// (numpy's default): sorted x[(n−1)·q/100]. 0 for no values.
double Percentile(std::vector<double> values, double q);

// Several streams as one: counts, bytes and latencies added up; elapsed the longest.
ReplayStats CombineReplayStats(const std::vector<ReplayStats>& streams);

// frames_received / elapsed_s, 0 when nothing elapsed.
double FramesPerSecond(const ReplayStats& stats);

std::string FormatStatsLine(const ReplayStats& stats);
std::string FormatStreamLine(int index, const ReplayStats& stats);

}  // namespace gaia::client
