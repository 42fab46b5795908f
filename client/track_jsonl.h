// File: track_jsonl.h
//
// FLAME tracks as JSON Lines: one JSON object per frame with any of the keys `expr`, `eyelids`,
// `rotation`, `neck_pose`, `jaw_pose`, `eyes_pose`, `translation` (arrays of numbers, the npz
// names), an optional `time_code` (seconds) and, on the first frame only, `shape` (β). Missing
// keys are zero; blank lines are skipped.
//
//   {"expr": [0.8, 0.1], "jaw_pose": [0.2, 0, 0], "time_code": 0.04}
//
//   ASSIGN_OR_RETURN(FlameTrack track, ReadJsonlTrack("take.jsonl"));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "client/track_file.h"

namespace gaia::client {

// Errors name the line and the key: "line 4: jaw_pose: expected 3 numbers, got 2",
// "line 9: expr[3] is not a finite float32", "line 2: unknown key 'jaw'".
absl::StatusOr<FlameTrack> ParseJsonlTrack(std::string_view text);
absl::StatusOr<FlameTrack> ReadJsonlTrack(const std::string& path);

}  // namespace gaia::client
