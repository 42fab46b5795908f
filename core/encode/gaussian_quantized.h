// File: gaussian_quantized.h
//
// GAUSSIANS_Q (docs/gaussian-buffers.md): a quantized, zstd-coded per-frame Gaussian buffer.
// The static part (sent once, float32) carries the identity-constant attributes in canonical
// space: each Gaussian's template rotation q_T, scale, opacity and unrotated SH, and the dynamic
// index. Each frame carries
//
//   positions   16-bit fixed point in the frame's bounding box, per axis
//   rotations   smallest-three in 32 bits (2-bit index of the largest component, 3 × 10 bits)
//   dynamic     the D dynamic Gaussians' change from the identity (the static part) of ln s,
//               opacity and canonical SH, 8 bits each with a per-frame step per channel and 0
//               on a level, so what an expression leaves alone comes back exactly
//
// each integer field predicted from its neighbours on the UV grid (texel_prediction.h: the
// Gaussian above and the previous one), its zigzagged residuals split into byte planes, then
// zstd. The decoder turns SH band 1 of every Gaussian by its skinning rotation R = q ⊗ q_T⁻¹ (the
// rotation the server's image path applies), so the decoded cloud renders as the server's image.
//
//   GaussianQuantizedLayout layout{T, bindings.texel, rig.expression_gaussians};
//   GaussianQuantizedEncoder encoder;
//   std::string s = EncodeGaussianQuantizedStatic(canonical, layout);   // once
//   encoder.Encode(frame_cloud, CanonicalOf(avatar.canonical()), CanonicalOf(identity.lifted), layout,
//                  sequence, payload);
//   ASSIGN_OR_RETURN(GaussianQuantizedStatic part, DecodeGaussianQuantizedStatic(s));
//   ASSIGN_OR_RETURN(uint64_t seq, ApplyGaussianQuantized(payload, part, cloud));
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/render/gaussian_cloud.h"
#include "core/util/parallel.h"

namespace gaia {

// Where the N Gaussians sit on the T×T UV grid (UvBindings::texel) and which D of them are
// dynamic: the neighbourhood a frame's fields are predicted over. Both lists increasing.
struct GaussianQuantizedLayout {
  int resolution = 0;                  // T
  std::span<const int> texel;          // [N] i·T + j
  std::span<const int> dynamic_index;  // [D] Gaussian indices
};

// A layout held with its prediction tables (texel_prediction.h: ItemsAbove over all Gaussians and
// over the dynamic ones): the encoders' per-stream cache, rebuilt only when the layout changes.
struct GaussianQuantizedTables {
  int resolution = -1;
  std::vector<int> texel, dynamic_index, above, dynamic_above;
  void Update(const GaussianQuantizedLayout& layout);
};

// Canonical (unskinned) attributes of N Gaussians: linear scales [N, 3], opacities [N], SH of
// degree 1 in canonical axes [N, 4, 3] (a LiftedAttributes' or a GaussianCloud's fields).
struct CanonicalAttributes {
  std::span<const float> scales, opacities, sh;
};
template <typename Attributes>
CanonicalAttributes CanonicalOf(const Attributes& a) {
  return {a.scales, a.opacities, a.sh};
}

// `canonical`: the identity's Gaussians before skinning (rotations q_T, SH unrotated; positions
// unused). SH degree 1.
std::string EncodeGaussianQuantizedStatic(const GaussianCloud& canonical, const GaussianQuantizedLayout& layout);

// Reused across a stream's frames (its buffers and zstd context), so a steady stream allocates
// nothing per frame.
class GaussianQuantizedEncoder {
 public:
  GaussianQuantizedEncoder();
  ~GaussianQuantizedEncoder();
  GaussianQuantizedEncoder(GaussianQuantizedEncoder&&) noexcept;
  GaussianQuantizedEncoder& operator=(GaussianQuantizedEncoder&&) noexcept;

  // `frame`: the posed cloud (its positions and rotations are sent); `current`: the frame's
  // attributes before skinning (Avatar::canonical()); `identity`: the static part's. The layout's
  // prediction tables are built on the first frame and again only when the layout changes. With a
  // pool, positions, rotations and the dynamic channels are coded in parallel (the same bytes).
  void Encode(const GaussianCloud& frame, const CanonicalAttributes& current, const CanonicalAttributes& identity,
              const GaussianQuantizedLayout& layout, uint64_t sequence, std::string& out,
              ThreadPool* pool = nullptr);

 private:
  struct Context;
  std::unique_ptr<Context> context_;
  std::vector<uint8_t> body_;
};

// A decoded static part: the canonical cloud (positions zero), the layout and its prediction
// tables (texel_prediction.h: ItemsAbove over all Gaussians and over the dynamic ones).
struct GaussianQuantizedStatic {
  GaussianCloud canonical;
  int resolution = 0;
  std::vector<int> texel, dynamic_index;
  std::vector<int> above, dynamic_above;
  GaussianQuantizedLayout layout() const { return {resolution, texel, dynamic_index}; }
};
absl::StatusOr<GaussianQuantizedStatic> DecodeGaussianQuantizedStatic(std::string_view bytes);

// Decodes a frame into `cloud` (resized to N, SH degree 1): positions, rotations, every
// Gaussian's scale and opacity (the identity's changed by the frame's for the dynamic ones) and
// SH with band 1 turned by R = q ⊗ q_T⁻¹. Returns the sequence; INVALID_ARGUMENT naming the problem.
absl::StatusOr<uint64_t> ApplyGaussianQuantized(std::string_view bytes, const GaussianQuantizedStatic& part,
                                                GaussianCloud& cloud);

}  // namespace gaia
