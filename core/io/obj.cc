#include "core/io/obj.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "absl/strings/str_format.h"

namespace gaia {

absl::Status WriteObj(const std::string& path, const Points3f& vertices, const Faces3i& faces,
                      const Points2f& uv, const Faces3i& uv_faces) {
  if (uv_faces.rows() != faces.rows()) {
    return absl::InvalidArgumentError("obj: uv_faces must have one row per face");
  }
  const std::string tmp = path + ".tmp";
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(tmp.c_str(), "wb"), &std::fclose);
  if (!file) return absl::PermissionDeniedError(absl::StrFormat("obj: cannot write '%s'", tmp));
  FILE* f = file.get();
  std::fprintf(f, "# gaia head mesh: %d vertices, %d faces\n", static_cast<int>(vertices.rows()),
               static_cast<int>(faces.rows()));
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
    std::fprintf(f, "v %.9g %.9g %.9g\n", vertices(i, 0), vertices(i, 1), vertices(i, 2));
  }
  for (Eigen::Index i = 0; i < uv.rows(); ++i) std::fprintf(f, "vt %.9g %.9g\n", uv(i, 0), uv(i, 1));
  for (Eigen::Index i = 0; i < faces.rows(); ++i) {
    std::fprintf(f, "f %d/%d %d/%d %d/%d\n", faces(i, 0) + 1, uv_faces(i, 0) + 1, faces(i, 1) + 1,
                 uv_faces(i, 1) + 1, faces(i, 2) + 1, uv_faces(i, 2) + 1);
  }
  if (std::fflush(f) != 0 || std::ferror(f)) {
    return absl::DataLossError(absl::StrFormat("obj: write to '%s' failed", tmp));
  }
  file.reset();
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return absl::DataLossError(absl::StrFormat("obj: rename to '%s': %s", path, ec.message()));
  return absl::OkStatus();
}

}  // namespace gaia
