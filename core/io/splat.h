// File: splat.h
//
// antimatter15's `.splat` (github.com/antimatter15/splat convert.py / main.js, splatting.md
// §2.2): no header, 32 bytes per splat, little-endian:
//
//   bytes  0–11  position f32 × 3
//   bytes 12–23  scale f32 × 3, linear (exp already applied)
//   bytes 24–27  RGBA u8: rgb = clip((0.5 + C0·f_dc)·255), a = opacity·255 (sigmoid applied)
//   bytes 28–31  rotation u8 × 4 in (w, x, y, z) order: clip(q/‖q‖·128 + 128);
//                decoded as (b − 128)/128, then normalized
//
// There is no SH beyond the DC term, so reading gives SH degree 0 with
// f_dc = (rgb/255 − 0.5)/C0 and opacity = a/255; an all-128 quaternion decodes to the identity.
// Writing keeps the cloud's order (convert.py sorts by size·opacity; the viewer sorts anyway),
// drops SH coefficients above the DC term, and rounds to the nearest byte (convert.py
// truncates, so its bytes can be one lower). Quantization of a write → read round trip, with
// colours inside the byte range (|f_dc| ≤ 0.5/C0 ≈ 1.77):
//   position, scale: exact;  f_dc: ≤ 0.5/255/C0 ≈ 0.00696;  opacity: ≤ 0.5/255 ≈ 0.00196;
//   rotation: ‖q_read − q‖ ≤ 1/64 for unit q (each byte is off by ≤ 1/256 before the
//   renormalization; q·128 + 128 = 256 is clipped to 255, which the renormalization undoes for
//   axis-aligned quaternions). q and −q are the same rotation but are stored as given.
//
//   ASSIGN_OR_RETURN(GaussianCloud cloud, ReadSplat("scene.splat"));
//   RETURN_IF_ERROR(WriteSplat("/tmp/preview.splat", cloud));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/render/gaussian_cloud.h"

namespace gaia {

inline constexpr int kSplatRecordBytes = 32;

// INVALID_ARGUMENT if the size is not a multiple of 32, the count exceeds 2³¹ − 1, or a
// position or scale is not finite (or a scale is negative), naming the splat index. The result
// passes ValidateGaussianCloud.
absl::StatusOr<GaussianCloud> ParseSplat(std::string_view bytes);

// Reads `path` (NOT_FOUND if it cannot be opened) and parses it; errors name the path.
absl::StatusOr<GaussianCloud> ReadSplat(const std::string& path);

// The bytes WriteSplat writes. INVALID_ARGUMENT if `cloud` fails ValidateGaussianCloud.
absl::StatusOr<std::string> SerializeSplat(const GaussianCloud& cloud);

// Writes `cloud` with WriteFileAtomically.
absl::Status WriteSplat(const std::string& path, const GaussianCloud& cloud);

}  // namespace gaia
