// File: gaussian_buffer.h
//
// Raw Gaussian buffers of a stream (docs/gaussian-buffers.md): a little-endian structure of
// arrays in float32 or float16. The identity-constant part (GaussianStatic) is sent once; each
// frame then carries only what changes (GaussianDynamic): every Gaussian's position and rotation,
// and scale, opacity and SH of the "dynamic" Gaussians (those the expression can change, listed
// in the static part).
//
//   static  "GAIAGS01" u32 version=1 u32 dtype(1 f32, 2 f16) u32 N u32 sh_degree u32 D
//           scales[N,3] opacities[N] sh[N,K,3] dynamic_index[D] (u32)
//   dynamic "GAIAGD01" u32 version=1 u32 dtype u32 N u32 D u64 sequence
//           positions[N,3] rotations[N,4] (w,x,y,z) scales[D,3] opacities[D] sh[D,K,3]
//
// Values are as in GaussianCloud (linear scales, unit quaternions, opacities in [0, 1], SH
// coefficient-major with RGB triples, K = (degree + 1)²). Payloads larger than a message allows
// are split into chunks by the transport; concatenating the chunks gives these bytes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/render/gaussian_cloud.h"

namespace gaia {

enum class GaussianDType : uint32_t { kF32 = 1, kF16 = 2 };

std::string EncodeGaussianStatic(const GaussianCloud& cloud, const std::vector<int>& dynamic_index,
                                 GaussianDType dtype);
// Into `out`, replacing its content and reusing its buffer (a stream's frames allocate nothing).
void EncodeGaussianDynamic(const GaussianCloud& cloud, const std::vector<int>& dynamic_index, uint64_t sequence,
                           GaussianDType dtype, std::string& out);
inline std::string EncodeGaussianDynamic(const GaussianCloud& cloud, const std::vector<int>& dynamic_index,
                                         uint64_t sequence, GaussianDType dtype) {
  std::string out;
  EncodeGaussianDynamic(cloud, dynamic_index, sequence, dtype, out);
  return out;
}

// A decoded static part: the cloud's constant attributes (positions and rotations zero) and the
// dynamic index. INVALID_ARGUMENT naming the field for malformed bytes.
struct GaussianStaticPart {
  GaussianCloud cloud;
  std::vector<int> dynamic_index;
};
absl::StatusOr<GaussianStaticPart> DecodeGaussianStatic(std::string_view bytes);

// Applies a dynamic part to `cloud` (from the static part or a previous frame); returns the
// sequence number.
absl::StatusOr<uint64_t> ApplyGaussianDynamic(std::string_view bytes, const std::vector<int>& dynamic_index,
                                              GaussianCloud& cloud);

}  // namespace gaia
