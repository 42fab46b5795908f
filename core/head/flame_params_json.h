// File: flame_params_json.h
//
// FlameParams from JSON: an object with any of the keys `shape`, `expr`, `eyelids`, `rotation`,
// `neck_pose`, `jaw_pose`, `eyes_pose`, `translation` (the names of the VHAP/GaussianAvatars
// track npz), each an array of numbers; a VHAP-style single-row array ([[...]]) is accepted too.
// Missing keys are zero.
//
//   ASSIGN_OR_RETURN(FlameParams p, ParseFlameParamsJson(R"({"jaw_pose": [0.3, 0, 0]})"));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/head/flame_params.h"

namespace gaia {

// INVALID_ARGUMENT for malformed JSON, a non-object, unknown keys, non-numeric or non-finite
// entries, and fixed-size fields of the wrong length ("eyes_pose: expected 6 numbers, got 3").
// Lengths of `shape` and `expr` are checked against a model by ValidateFlameParams.
absl::StatusOr<FlameParams> ParseFlameParamsJson(std::string_view json);

// Reads a file and parses it; NOT_FOUND if it cannot be opened.
absl::StatusOr<FlameParams> ReadFlameParamsJson(const std::string& path);

}  // namespace gaia
