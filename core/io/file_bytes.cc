#include "core/io/file_bytes.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gaia {

absl::StatusOr<std::string> ReadFileBytes(const std::string& path, std::string_view format) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: '%s' is a directory", format, path));
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return absl::NotFoundError(absl::StrFormat("%s: cannot open '%s'", format, path));
  const std::streamoff size = in.tellg();
  std::string bytes;
  if (size > 0) {
    try {
      bytes.resize(static_cast<size_t>(size));
    } catch (const std::exception&) {
      return absl::ResourceExhaustedError(
          absl::StrFormat("%s: '%s' (%d bytes) does not fit in memory", format, path, size));
    }
    in.seekg(0);
    in.read(bytes.data(), size);
  }
  if (size < 0 || !in) {
    return absl::DataLossError(absl::StrFormat("%s: reading '%s' failed", format, path));
  }
  return bytes;
}

absl::Status WithPath(const absl::Status& status, const std::string& path) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(status.message(), " (in '", path, "')"));
}

}  // namespace gaia
