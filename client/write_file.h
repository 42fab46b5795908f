// File: write_file.h
//
// Whole-file writes for gaia-client's outputs.
//
//   RETURN_IF_ERROR(WriteFile("out/000000.jpg", payload));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace gaia::client {

// Creates or replaces `path` with `bytes`. INTERNAL naming the path if it cannot be written.
absl::Status WriteFile(const std::string& path, std::string_view bytes);

}  // namespace gaia::client
