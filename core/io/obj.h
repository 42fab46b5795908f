// File: obj.h
//
// Wavefront OBJ export of a posed head: `v` lines in model order with full float precision
// (9 significant digits, so the text round-trips to the same float), then `vt`, then `f v/vt`
// (1-based), the layout of FLAME's head_template.obj.
//
//   RETURN_IF_ERROR(WriteObj("mesh.obj", posed.vertices, model.faces, model.uv, model.uv_faces));
#pragma once

#include <string>

#include "absl/status/status.h"
#include "core/util/math.h"

namespace gaia {

// Written with WriteFileAtomically (file_bytes.h): a reader never sees a partial file.
absl::Status WriteObj(const std::string& path, const Points3f& vertices, const Faces3i& faces,
                      const Points2f& uv, const Faces3i& uv_faces);

}  // namespace gaia
