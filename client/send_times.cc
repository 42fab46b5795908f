#include "client/send_times.h"

namespace gaia::client {

void SendTimes::Record(uint64_t sequence, Clock::time_point when) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sequence == times_.size()) times_.push_back(when);
}

std::optional<double> SendTimes::MillisecondsSince(uint64_t sequence, Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sequence >= times_.size()) return std::nullopt;
  return std::chrono::duration<double, std::milli>(now - times_[sequence]).count();
}

}  // namespace gaia::client
