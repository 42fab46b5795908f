#include "client/track_csv.h"

#include <cmath>
#include <optional>
#include <set>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/pose_fields.h"
#include "core/head/head_model.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

// What one column holds: a component of expr or of a pose field, or the time code.
struct Column {
  std::string name;
  enum class Kind { kExpr, kPose, kTimeCode } kind = Kind::kExpr;
  PoseField field = PoseField::kRotation;
  int index = 0;
};

// "<prefix>_<index>" with index in [0, limit) (limit −1: any), else nullopt.
std::optional<int> ComponentIndex(absl::string_view name, const std::string& prefix, int limit) {
  if (!absl::ConsumePrefix(&name, prefix + "_")) return std::nullopt;
  int index = 0;
  if (name.empty() || !absl::ascii_isdigit(static_cast<unsigned char>(name[0])) ||
      !absl::SimpleAtoi(name, &index) || (limit >= 0 && index >= limit)) {
    return std::nullopt;
  }
  return index;
}

absl::StatusOr<Column> ParseColumn(const std::string& name) {
  if (name == "time_code") return Column{name, Column::Kind::kTimeCode};
  if (const std::optional<int> i = ComponentIndex(name, "expr", -1)) {
    if (*i >= kFlameExprDim) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "column '%s': expression index %d, the limit is %d (FLAME's %d components)", name, *i,
          kFlameExprDim - 1, kFlameExprDim));
    }
    return Column{name, Column::Kind::kExpr, PoseField::kRotation, *i};
  }
  for (PoseField field : kPoseFields) {
    if (const std::optional<int> i =
            ComponentIndex(name, PoseFieldName(field), PoseFieldSize(field))) {
      return Column{name, Column::Kind::kPose, field, *i};
    }
  }
  return absl::InvalidArgumentError(absl::StrFormat(
      "unknown column '%s' (expected expr_<i>, rotation_0..2, neck_pose_0..2, jaw_pose_0..2, "
      "eyes_pose_0..5, translation_0..2, eyelids_0..1 or time_code)",
      name));
}

// Every field named in the header has all its columns: expr_0..expr_{E-1}, rotation_0..2, ...
absl::Status CheckComplete(const std::vector<Column>& columns) {
  std::set<std::string> names;
  int expr_dim = 0;
  std::set<PoseField> fields;
  for (const Column& c : columns) {
    if (!names.insert(c.name).second) {
      return absl::InvalidArgumentError(absl::StrFormat("column '%s' appears twice", c.name));
    }
    if (c.kind == Column::Kind::kExpr) expr_dim = std::max(expr_dim, c.index + 1);
    if (c.kind == Column::Kind::kPose) fields.insert(c.field);
  }
  std::vector<std::string> needed;
  for (int i = 0; i < expr_dim; ++i) needed.push_back(absl::StrFormat("expr_%d", i));
  for (PoseField field : fields) {
    for (int i = 0; i < PoseFieldSize(field); ++i) {
      needed.push_back(absl::StrFormat("%s_%d", PoseFieldName(field), i));
    }
  }
  for (const std::string& name : needed) {
    if (names.count(name) == 0) return absl::InvalidArgumentError(name + " missing");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<Column>> ParseHeader(absl::string_view line) {
  std::vector<Column> columns;
  for (const absl::string_view name : absl::StrSplit(line, ',')) {
    ASSIGN_OR_RETURN(Column column, ParseColumn(std::string(absl::StripAsciiWhitespace(name))));
    columns.push_back(std::move(column));
  }
  RETURN_IF_ERROR(CheckComplete(columns));
  return columns;
}

absl::StatusOr<double> ParseNumber(const std::string& column, absl::string_view text) {
  double value = 0;
  if (!absl::SimpleAtod(text, &value)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: '%s' is not a number", column, std::string(text)));
  }
  if (!std::isfinite(value) || !std::isfinite(static_cast<float>(value))) {
    return absl::InvalidArgumentError(absl::StrFormat("%s is not finite", column));
  }
  return value;
}

absl::Status AddRow(absl::string_view line, const std::vector<Column>& columns, FlameTrack& track) {
  const std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  if (fields.size() != columns.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("expected %d fields, got %d", columns.size(), fields.size()));
  }
  FlameParams frame;
  for (size_t i = 0; i < columns.size(); ++i) {
    const Column& c = columns[i];
    ASSIGN_OR_RETURN(const double value,
                     ParseNumber(c.name, absl::StripAsciiWhitespace(fields[i])));
    switch (c.kind) {
      case Column::Kind::kTimeCode: track.time_codes.push_back(value); break;
      case Column::Kind::kExpr:
        if (frame.expr.size() <= static_cast<size_t>(c.index)) frame.expr.resize(c.index + 1, 0.0f);
        frame.expr[c.index] = static_cast<float>(value);
        break;
      case Column::Kind::kPose:
        PoseFieldValues(frame, c.field)[c.index] = static_cast<float>(value);
        break;
    }
  }
  track.frames.push_back(std::move(frame));
  return absl::OkStatus();
}

bool HasEyelidColumns(const std::vector<Column>& columns) {
  for (const Column& c : columns) {
    if (c.kind == Column::Kind::kPose && c.field == PoseField::kEyelids) return true;
  }
  return false;
}

}  // namespace

absl::StatusOr<FlameTrack> ParseCsvTrack(std::string_view text) {
  absl::string_view rest(text.data(), text.size());
  absl::ConsumePrefix(&rest, "\xEF\xBB\xBF");  // a UTF-8 byte order mark
  FlameTrack track;
  std::optional<std::vector<Column>> columns;
  int line_number = 0;
  for (const absl::string_view raw : absl::StrSplit(rest, '\n')) {
    ++line_number;
    const absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty()) continue;
    if (!columns.has_value()) {
      absl::StatusOr<std::vector<Column>> header = ParseHeader(line);
      if (!header.ok()) {
        return absl::InvalidArgumentError(
            absl::StrFormat("line %d: %s", line_number, header.status().message()));
      }
      columns = std::move(*header);
      track.has_eyelids = HasEyelidColumns(*columns);
      continue;
    }
    const absl::Status status = AddRow(line, *columns, track);
    if (!status.ok()) {
      return absl::InvalidArgumentError(absl::StrFormat("line %d (frame %d): %s", line_number,
                                                        track.num_frames(), status.message()));
    }
  }
  EqualizeExprLengths(track);
  return track;
}

absl::StatusOr<FlameTrack> ReadCsvTrack(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string text, ReadFileBytes(path, "track"));
  absl::StatusOr<FlameTrack> track = ParseCsvTrack(text);
  if (!track.ok()) return WithPath(track.status(), path);
  return track;
}

}  // namespace gaia::client
