// File: track_csv.h
//
// FLAME tracks as CSV: a header row of column names `expr_0..expr_{E-1}`, `rotation_0..2`,
// `neck_pose_0..2`, `jaw_pose_0..2`, `eyes_pose_0..5`, `translation_0..2`, `eyelids_0..1` and an
// optional `time_code` (seconds), in any order, then one row of numbers per frame. A field
// present in the header must have all its columns; absent fields are zero. Blank lines are
// skipped.
//
//   time_code,expr_0,expr_1,jaw_pose_0,jaw_pose_1,jaw_pose_2
//   0.00,0.8,0.1,0.2,0,0
//
//   ASSIGN_OR_RETURN(FlameTrack track, ReadCsvTrack("take.csv"));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "client/track_file.h"

namespace gaia::client {

// Errors name the line and the column: "line 1: unknown column 'jaw_0'", "line 1: rotation_2
// missing", "line 7 (frame 5): expected 12 fields, got 11", "line 7 (frame 5): jaw_pose_1 is not
// finite".
absl::StatusOr<FlameTrack> ParseCsvTrack(std::string_view text);
absl::StatusOr<FlameTrack> ReadCsvTrack(const std::string& path);

}  // namespace gaia::client
