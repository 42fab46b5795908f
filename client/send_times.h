// File: send_times.h
//
// When each frame of a stream was written, by sequence number (0, 1, 2, ... in order), shared by
// the writing and the reading thread to measure latency.
//
//   SendTimes times;
//   times.Record(0, Clock::now());                 // writer, before writing frame 0
//   std::optional<double> ms = times.MillisecondsSince(0, Clock::now());   // reader
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace gaia::client {

using Clock = std::chrono::steady_clock;

class SendTimes {
 public:
  // Records the time of `sequence`, which must be the next one (0 first).
  void Record(uint64_t sequence, Clock::time_point when);
  // Milliseconds from writing `sequence` to `now`; nullopt for a sequence never written.
  std::optional<double> MillisecondsSince(uint64_t sequence, Clock::time_point now) const;

 private:
  mutable std::mutex mutex_;
  std::vector<Clock::time_point> times_;
};

}  // namespace gaia::client
