// File: file_bytes.h
//
// Whole-file reads for the loaders, with their error conventions: NOT_FOUND when the file cannot
// be opened, INVALID_ARGUMENT for a directory, RESOURCE_EXHAUSTED when it does not fit in
// memory, DATA_LOSS when the read fails; messages start with the caller's format name.
//
//   ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path, "ply"));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gaia {

absl::StatusOr<std::string> ReadFileBytes(const std::string& path, std::string_view format);

// `status` with " (in 'path')" appended to its message (OK stays OK).
absl::Status WithPath(const absl::Status& status, const std::string& path);

}  // namespace gaia
