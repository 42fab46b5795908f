#include "client/track_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "absl/strings/str_format.h"
#include "client/track_csv.h"
#include "client/track_jsonl.h"
#include "client/track_npz.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

constexpr double kUnpacedFrameRate = 25.0;

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

absl::StatusOr<FlameTrack> ReadByExtension(const std::string& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".npz") return ReadNpzTrack(path);
  if (ext == ".jsonl") return ReadJsonlTrack(path);
  if (ext == ".csv") return ReadCsvTrack(path);
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: unknown track format '%s' (expected .npz, .jsonl or .csv)", path, ext));
}

}  // namespace

absl::StatusOr<FlameTrack> ReadFlameTrack(const std::string& path) {
  ASSIGN_OR_RETURN(FlameTrack track, ReadByExtension(path));
  if (track.frames.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: the track has no frames", path));
  }
  return track;
}

absl::Status PadTrackExpr(FlameTrack& track, int expr_dim) {
  if (track.expr_dim() > expr_dim) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expr: the track has %d components, the model at most %d", track.expr_dim(), expr_dim));
  }
  for (FlameParams& frame : track.frames) frame.expr.resize(expr_dim, 0.0f);
  return absl::OkStatus();
}

void EqualizeExprLengths(FlameTrack& track) {
  size_t longest = 0;
  for (const FlameParams& frame : track.frames) longest = std::max(longest, frame.expr.size());
  for (FlameParams& frame : track.frames) frame.expr.resize(longest, 0.0f);
}

double TrackFrameRate(const FlameTrack& track, double fps) {
  const size_t n = track.time_codes.size();
  if (n >= 2) {
    const double step = (track.time_codes.back() - track.time_codes.front()) / (n - 1);
    if (step > 0) return 1.0 / step;
  }
  return fps > 0 ? fps : kUnpacedFrameRate;
}

double TrackTimeCode(const FlameTrack& track, int64_t index, double fps) {
  const double rate = TrackFrameRate(track, fps);
  if (track.time_codes.empty()) return static_cast<double>(index) / rate;
  const int64_t frames = track.num_frames();
  const int64_t pass = index / frames;
  const double track_length = static_cast<double>(frames) / rate;
  return track.time_codes[index % frames] + static_cast<double>(pass) * track_length;
}

}  // namespace gaia::client
