#include "client/stream_receiver.h"

#include <optional>

#include "absl/strings/str_format.h"
#include "client/console.h"
#include "core/util/status_macros.h"

namespace gaia::client {

StreamReceiver::StreamReceiver(StreamSink* sink, const SendTimes* send_times)
    : sink_(sink), send_times_(send_times) {}

absl::Status StreamReceiver::Receive(const gaia::v1::AnimateResponse& response) {
  switch (response.message_case()) {
    case gaia::v1::AnimateResponse::kFrame: return ReceiveFrame(response.frame());
    case gaia::v1::AnimateResponse::kGaussianStatic:
      return ReceiveStatic(response.gaussian_static());
    case gaia::v1::AnimateResponse::kStatus:
      ReceiveStatus(response.status());
      return absl::OkStatus();
    case gaia::v1::AnimateResponse::kStats:
      stats_.frames_dropped = response.stats().frames_dropped_stale();
      return absl::OkStatus();
    default:  // the config echo, keepalives
      return absl::OkStatus();
  }
}

absl::Status StreamReceiver::ReceiveFrame(const gaia::v1::Frame& frame) {
  stats_.payload_bytes += frame.payload().size();
  ASSIGN_OR_RETURN(
      std::optional<std::string> payload,
      frames_.Add(frame.sequence(), frame.chunk_index(), frame.chunk_count(), frame.payload()));
  if (!payload.has_value()) return absl::OkStatus();
  if (const std::optional<double> ms =
          send_times_->MillisecondsSince(frame.sequence(), Clock::now())) {
    stats_.latencies_ms.push_back(*ms);
  }
  ++stats_.frames_received;
  return sink_ == nullptr ? absl::OkStatus() : sink_->OnFrame(frame.sequence(), *payload);
}

absl::Status StreamReceiver::ReceiveStatic(const gaia::v1::GaussianStatic& part) {
  stats_.payload_bytes += part.payload().size();
  ASSIGN_OR_RETURN(std::optional<std::string> payload,
                   static_.Add(0, part.chunk_index(), part.chunk_count(), part.payload()));
  if (!payload.has_value() || sink_ == nullptr) return absl::OkStatus();
  return sink_->OnGaussianStatic(*payload);
}

void StreamReceiver::ReceiveStatus(const gaia::v1::InBandStatus& status) {
  const bool error = status.level() == gaia::v1::InBandStatus::ERROR;
  if (!error && status.level() != gaia::v1::InBandStatus::WARNING) return;
  const auto code = static_cast<absl::StatusCode>(status.code());
  PrintNotice(absl::StrFormat("gaia-client: %s: %s: %s", error ? "ERROR" : "WARNING",
                              absl::StatusCodeToString(code), status.message()));
  if (error && in_band_error_.ok()) {
    // An ERROR with code OK would read as success; it is an error whatever its code says.
    in_band_error_ = absl::Status(code == absl::StatusCode::kOk ? absl::StatusCode::kUnknown : code,
                                  absl::StrFormat("in-band ERROR: %s", status.message()));
  }
}

}  // namespace gaia::client
