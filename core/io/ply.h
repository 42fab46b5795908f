// File: ply.h
//
// The standard 3D Gaussian splatting PLY (graphdeco-inria gaussian-splatting `save_ply`,
// splatting.md §2.1), read into and written from a GaussianCloud:
//
//   ply
//   format binary_little_endian 1.0
//   element vertex N
//   property float x / y / z / nx / ny / nz
//   property float f_dc_0 .. f_dc_2
//   property float f_rest_0 .. f_rest_{3(K−1)−1}      (K = (degree + 1)², channel-major)
//   property float opacity                            (logit)
//   property float scale_0 .. scale_2                 (log of the standard deviations)
//   property float rot_0 .. rot_3                     (w, x, y, z, not normalized)
//   end_header
//   N × little-endian records
//
// Reading activates: opacity = sigmoid(logit), scale = exp(log scale), rotation = the
// normalized (w, x, y, z) (an all-zero quaternion becomes the identity), and f_rest —
// stored channel-major, f_rest[c·(K−1) + (k−1)] is coefficient k of channel c — is transposed
// into GaussianCloud's coefficient-major RGB triples. The SH degree follows from the number of
// f_rest_* properties: 0, 9, 24, 45 → degree 0, 1, 2, 3.
//
// The reader accepts the vertex properties in any order, with extra ones of any scalar type
// ignored (nx/ny/nz, `binding_0`, ...); the needed ones must be `float`/`float32` or
// `double`/`float64`. Other elements (of scalar properties) may come before or after `vertex`.
// Formats: binary_little_endian and ascii; binary_big_endian is rejected. Errors are
// INVALID_ARGUMENT and name the header line, the property, or the vertex index: a missing or
// mistyped property, truncated data, a vertex count that cannot fit the file, non-finite
// values, exp(log scale) overflowing float. PlayCanvas compressed PLY is recognised and rejected.
//
// The writer emits exactly the standard layout above (normals zero) with the inverse
// activations: opacity logit = ln(o / (1 − o)) with o clamped to [1e-6, 1 − 1e-6] first (so 0 and
// 1 stay finite), and log scale = ln(max(s, 1e-20)). It writes through WriteFileAtomically
// (file_bytes.h). Read(Write(c)) reproduces positions and SH bit for bit, and scales, opacities (inside
// the clamp) and rotations to about 1e-6 relative.
//
//   ASSIGN_OR_RETURN(GaussianCloud cloud, ReadGaussianPly("point_cloud.ply"));
//   RETURN_IF_ERROR(WriteGaussianPly("/tmp/copy.ply", cloud));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/render/gaussian_cloud.h"

namespace gaia {

// Opacities are clamped into [kPlyMinOpacity, 1 − kPlyMinOpacity] before the logit.
inline constexpr double kPlyMinOpacity = 1e-6;
// Scales below this (including 0) are written as ln(kPlyMinScale).
inline constexpr double kPlyMinScale = 1e-20;

// Parses a whole PLY file held in memory. The result passes ValidateGaussianCloud.
absl::StatusOr<GaussianCloud> ParseGaussianPly(std::string_view bytes);

// Reads `path` (NOT_FOUND if it cannot be opened) and parses it; errors name the path.
absl::StatusOr<GaussianCloud> ReadGaussianPly(const std::string& path);

// The bytes WriteGaussianPly writes. INVALID_ARGUMENT if `cloud` fails ValidateGaussianCloud.
absl::StatusOr<std::string> SerializeGaussianPly(const GaussianCloud& cloud);

// Writes `cloud` with WriteFileAtomically.
absl::Status WriteGaussianPly(const std::string& path, const GaussianCloud& cloud);

}  // namespace gaia
