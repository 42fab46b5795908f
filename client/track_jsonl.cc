#include "client/track_jsonl.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "absl/strings/ascii.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/pose_fields.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia::client {
namespace {

using nlohmann::json;

absl::StatusOr<double> FiniteNumber(const std::string& name, const json& value) {
  if (!value.is_number()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s is not a number", name));
  }
  const double d = value.get<double>();
  if (!std::isfinite(d)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s is not finite", name));
  }
  return d;
}

absl::StatusOr<float> FiniteFloat(const std::string& name, const json& value) {
  ASSIGN_OR_RETURN(const double d, FiniteNumber(name, value));
  const float f = static_cast<float>(d);
  if (!std::isfinite(f)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s is not a finite float32", name));
  }
  return f;
}

absl::StatusOr<std::vector<float>> NumberArray(const std::string& key, const json& value) {
  if (!value.is_array()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: expected an array of numbers", key));
  }
  std::vector<float> out;
  for (size_t i = 0; i < value.size(); ++i) {
    ASSIGN_OR_RETURN(const float f, FiniteFloat(absl::StrFormat("%s[%d]", key, i), value[i]));
    out.push_back(f);
  }
  return out;
}

std::optional<PoseField> FindPoseField(const std::string& key) {
  for (PoseField field : kPoseFields) {
    if (PoseFieldName(field) == key) return field;
  }
  return std::nullopt;
}

absl::Status SetPoseField(PoseField field, const std::vector<float>& values, FlameParams& frame) {
  const std::span<float> dst = PoseFieldValues(frame, field);
  if (values.size() != dst.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: expected %d numbers, got %d", PoseFieldName(field), dst.size(), values.size()));
  }
  std::copy(values.begin(), values.end(), dst.begin());
  return absl::OkStatus();
}

// Adds the frame of one JSON object to `track`. The first frame decides whether every frame
// carries a time code.
absl::Status AddFrame(const json& object, FlameTrack& track) {
  if (!object.is_object()) return absl::InvalidArgumentError("expected a JSON object");
  FlameParams frame;
  const bool first = track.frames.empty();
  std::optional<double> time_code;
  for (const auto& [key, value] : object.items()) {
    if (key == "time_code") {
      ASSIGN_OR_RETURN(time_code, FiniteNumber(key, value));
      continue;
    }
    ASSIGN_OR_RETURN(std::vector<float> numbers, NumberArray(key, value));
    if (key == "expr") {
      frame.expr = std::move(numbers);
    } else if (key == "shape") {
      if (!first) return absl::InvalidArgumentError("shape: only the first frame may carry β");
      track.shape = std::move(numbers);
    } else if (const std::optional<PoseField> field = FindPoseField(key)) {
      RETURN_IF_ERROR(SetPoseField(*field, numbers, frame));
      if (*field == PoseField::kEyelids) track.has_eyelids = true;
    } else {
      return absl::InvalidArgumentError(absl::StrFormat(
          "unknown key '%s' (expected expr, eyelids, rotation, neck_pose, jaw_pose, eyes_pose, "
          "translation, time_code or shape)",
          key));
    }
  }
  const bool expects_time_code = first ? time_code.has_value() : !track.time_codes.empty();
  if (time_code.has_value() != expects_time_code) {
    return absl::InvalidArgumentError("time_code: give it on every frame or on none");
  }
  if (time_code.has_value()) track.time_codes.push_back(*time_code);
  track.frames.push_back(std::move(frame));
  return absl::OkStatus();
}

absl::Status ParseLine(absl::string_view line, FlameTrack& track) {
  json object;
  try {
    object = json::parse(line.begin(), line.end());
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrFormat("malformed JSON: %s", e.what()));
  }
  return AddFrame(object, track);
}

}  // namespace

absl::StatusOr<FlameTrack> ParseJsonlTrack(std::string_view text) {
  FlameTrack track;
  int line_number = 0;
  for (const absl::string_view raw :
       absl::StrSplit(absl::string_view(text.data(), text.size()), '\n')) {
    ++line_number;
    const absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty()) continue;
    const absl::Status status = ParseLine(line, track);
    if (!status.ok()) {
      return absl::InvalidArgumentError(absl::StrFormat("line %d (frame %d): %s", line_number,
                                                        track.num_frames(), status.message()));
    }
  }
  EqualizeExprLengths(track);
  return track;
}
absl::StatusOr<FlameTrack> ReadJsonlTrack(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string text, ReadFileBytes(path, "track"));
  absl::StatusOr<FlameTrack> track = ParseJsonlTrack(text);
  if (!track.ok()) return WithPath(track.status(), path);
  return track;
}

}  // namespace gaia::client
