#include "core/io/file_bytes.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gaia {
namespace {

// A file descriptor closed when it goes out of scope (errors of that close are ignored: the
// paths that care close explicitly).
class ScopedFd {
 public:
  explicit ScopedFd(int fd) : fd_(fd) {}
  ~ScopedFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  ScopedFd(const ScopedFd&) = delete;
  ScopedFd& operator=(const ScopedFd&) = delete;
  int get() const { return fd_; }
  int Release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

absl::Status ErrnoError(int error, std::string_view format, std::string_view what, const std::string& path) {
  return absl::ErrnoToStatus(error, absl::StrFormat("%s: %s '%s'", format, what, path));
}

absl::Status DataLoss(int error, std::string_view format, std::string_view what, const std::string& path) {
  return absl::DataLossError(absl::StrFormat("%s: %s '%s': %s", format, what, path, std::strerror(error)));
}

// write(2) until done, across partial writes and signals; errno on failure.
bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

absl::Status SyncDirectoryOf(const std::string& path, std::string_view format) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  ScopedFd fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) return ErrnoError(errno, format, "cannot open the directory of", path);
  if (::fsync(fd.get()) != 0) return DataLoss(errno, format, "cannot sync the directory of", path);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::string> ReadFileBytes(const std::string& path, std::string_view format) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) return ErrnoError(errno, format, "cannot open", path);
  if (!S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: '%s' is not a regular file", format, path));
  }
  ScopedFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return ErrnoError(errno, format, "cannot open", path);
  std::string bytes;
  try {
    bytes.resize(static_cast<size_t>(info.st_size));
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("%s: '%s' (%d bytes) does not fit in memory", format, path, info.st_size));
  }
  size_t done = 0;
  for (;;) {
    if (done == bytes.size()) bytes.resize(bytes.size() + 4096);  // the file grew, or probe for EOF
    const ssize_t n = ::read(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return DataLoss(errno, format, "reading failed for", path);
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

absl::Status WriteFileAtomically(const std::string& path, std::string_view bytes, std::string_view format) {
  const std::string tmp = path + ".tmp";
  ScopedFd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
  if (fd.get() < 0) return ErrnoError(errno, format, "cannot create", tmp);
  const auto fail = [&](absl::Status status) {
    ::close(fd.Release());
    std::remove(tmp.c_str());
    return status;
  };
  if (!WriteAll(fd.get(), bytes)) {
    const int error = errno;
    return fail(error == ENOSPC || error == EDQUOT ? ErrnoError(error, format, "cannot write", tmp)
                                                   : DataLoss(error, format, "cannot write", tmp));
  }
  if (::fsync(fd.get()) != 0) return fail(DataLoss(errno, format, "cannot sync", tmp));
  if (::close(fd.Release()) != 0) {
    const int error = errno;
    std::remove(tmp.c_str());
    return DataLoss(error, format, "cannot close", tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(tmp.c_str());
    return ErrnoError(error, format, absl::StrCat("cannot rename '", tmp, "' to"), path);
  }
  return SyncDirectoryOf(path, format);
}

absl::Status WithPath(const absl::Status& status, const std::string& path) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(status.message(), " (in '", path, "')"));
}

}  // namespace gaia
