// File: file_bytes.h
//
// The one seam between the project and whole files on disk: every loader reads through
// ReadFileBytes, every writer of a file a reader must never see half-written (3DGS .ply, .splat,
// OBJ, npz, the server's identity registry, the client's frames) writes through
// WriteFileAtomically. One error convention for both:
//
//   NOT_FOUND / PERMISSION_DENIED / RESOURCE_EXHAUSTED / …   from errno (absl::ErrnoToStatus):
//                        a missing file or directory, no access, a full disk
//   INVALID_ARGUMENT     the path is a directory or another non-regular file (reads)
//   RESOURCE_EXHAUSTED   the file does not fit in memory (reads)
//   DATA_LOSS            the read, write, flush or sync itself failed
//
// Messages start with the caller's format name and name the path:
// "ply: cannot open '/x/scene.ply': No such file or directory".
//
//   ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path, "ply"));
//   RETURN_IF_ERROR(WriteFileAtomically(path, bytes, "ply"));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gaia {

absl::StatusOr<std::string> ReadFileBytes(const std::string& path, std::string_view format);

// Writes `bytes` to `path` + ".tmp", flushes it to disk (fsync), renames it over `path` and
// syncs the directory: a reader, or the next run after a crash at any point, finds the old
// file or the new one, never a partial one. On failure the temporary file is removed.
absl::Status WriteFileAtomically(const std::string& path, std::string_view bytes, std::string_view format);

// `status` with " (in 'path')" appended to its message (OK stays OK).
absl::Status WithPath(const absl::Status& status, const std::string& path);

}  // namespace gaia
