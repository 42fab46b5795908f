#include "client/write_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "absl/strings/str_format.h"

namespace gaia::client {

absl::Status WriteFile(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (out) out.close();
  if (!out) {
    return absl::InternalError(
        absl::StrFormat("cannot write '%s': %s", path, std::strerror(errno)));
  }
  return absl::OkStatus();
}

}  // namespace gaia::client
