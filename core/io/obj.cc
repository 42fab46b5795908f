#include "core/io/obj.h"

#include <cstdio>

#include "core/io/file_bytes.h"

namespace gaia {
namespace {

// printf-style formatting appended to `out` (OBJ lines are short).
template <typename... Args>
void AppendLine(std::string& out, const char* format, Args... args) {
  char line[160];
  const int n = std::snprintf(line, sizeof(line), format, args...);
  out.append(line, static_cast<size_t>(n));
}

}  // namespace

absl::Status WriteObj(const std::string& path, const Points3f& vertices, const Faces3i& faces,
                      const Points2f& uv, const Faces3i& uv_faces) {
  if (uv_faces.rows() != faces.rows()) {
    return absl::InvalidArgumentError("obj: uv_faces must have one row per face");
  }
  std::string text;
  AppendLine(text, "# gaia head mesh: %d vertices, %d faces\n", static_cast<int>(vertices.rows()),
             static_cast<int>(faces.rows()));
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
    AppendLine(text, "v %.9g %.9g %.9g\n", vertices(i, 0), vertices(i, 1), vertices(i, 2));
  }
  for (Eigen::Index i = 0; i < uv.rows(); ++i) AppendLine(text, "vt %.9g %.9g\n", uv(i, 0), uv(i, 1));
  for (Eigen::Index i = 0; i < faces.rows(); ++i) {
    AppendLine(text, "f %d/%d %d/%d %d/%d\n", faces(i, 0) + 1, uv_faces(i, 0) + 1, faces(i, 1) + 1,
               uv_faces(i, 1) + 1, faces(i, 2) + 1, uv_faces(i, 2) + 1);
  }
  return WriteFileAtomically(path, text, "obj");
}

}  // namespace gaia
