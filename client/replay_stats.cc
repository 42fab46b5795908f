#include "client/replay_stats.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace gaia::client {

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank =
      (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 100.0) / 100.0;
  const size_t below = static_cast<size_t>(std::floor(rank));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = rank - static_cast<double>(below);
  return values[below] + (values[above] - values[below]) * fraction;
}

ReplayStats CombineReplayStats(const std::vector<ReplayStats>& streams) {
  ReplayStats total;
  for (const ReplayStats& s : streams) {
    total.frames_received += s.frames_received;
    total.frames_sent += s.frames_sent;
    total.frames_dropped += s.frames_dropped;
    total.payload_bytes += s.payload_bytes;
    total.elapsed_s = std::max(total.elapsed_s, s.elapsed_s);
    total.latencies_ms.insert(total.latencies_ms.end(), s.latencies_ms.begin(),
                              s.latencies_ms.end());
  }
  return total;
}

double FramesPerSecond(const ReplayStats& stats) {
  return stats.elapsed_s > 0 ? static_cast<double>(stats.frames_received) / stats.elapsed_s : 0.0;
}

std::string FormatStatsLine(const ReplayStats& stats) {
  return absl::StrFormat(
      "stats frames=%d sent=%d dropped=%d fps=%.1f p50_ms=%.2f p95_ms=%.2f p99_ms=%.2f bytes=%d",
      stats.frames_received, stats.frames_sent, stats.frames_dropped, FramesPerSecond(stats),
      Percentile(stats.latencies_ms, 50), Percentile(stats.latencies_ms, 95),
      Percentile(stats.latencies_ms, 99), stats.payload_bytes);
}

std::string FormatStreamLine(int index, const ReplayStats& stats) {
  return absl::StrFormat("stream %d frames=%d fps=%.1f", index, stats.frames_received,
                         FramesPerSecond(stats));
}

}  // namespace gaia::client
