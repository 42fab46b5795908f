// File: rig_frame.h
//
// RIG's frames (docs/gaussian-buffers.md, "RIG"): what a client animates its static part
// (rig_static.h) with — the frame's FLAME parameters (ψ of the stream's E components, eyelids,
// pose, translation) and, for the D dynamic Gaussians, the change the expression branch's masked
// output M ⊙ δA made to their lift (Eq. 6–9 as the server evaluated them), in 23 channels of 8
// bits (delta_channels.h) predicted over the UV grid and zstd-coded:
//
//   0–2 offset − offset_T   3–5 ln(s / s_T)   6–9 q − q_T (w, x, y, z)   10 o − o_T   11–22 sh − sh_T
//
// A channel the frame leaves at the identity's value has step 0 and no bytes, so a stream without
// expression-dependent appearance (OutputConfig.neutral_appearance) sends the parameters alone.
//
//   RigFrameEncoder encoder;
//   encoder.Encode(params, E, avatar.canonical(), identity.lifted, layout, sequence, payload);   // server
//   ASSIGN_OR_RETURN(uint64_t seq, ApplyRigFrame(payload, part, params, lifted));              // client
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/attributes/lifted_attributes.h"
#include "core/encode/gaussian_quantized.h"
#include "core/encode/zstd_frames.h"
#include "core/head/flame_params.h"
#include "core/rig/rig_static.h"

namespace gaia {

inline constexpr int kRigChannels = 23;

// Reused across a stream's frames (buffers and zstd context): a steady stream allocates nothing.
class RigFrameEncoder {
 public:
  RigFrameEncoder();

  // `frame`: its first `expr_dim` ψ are sent (the stream's; the rest are zero). `current`: the
  // frame's lift (Avatar::canonical()); `identity`: the static part's. `layout`: the Gaussians'
  // texels and the dynamic ones (as in GAUSSIANS_Q), its prediction table cached.
  void Encode(const FlameParams& frame, int expr_dim, const LiftedAttributes& current,
              const LiftedAttributes& identity, const GaussianQuantizedLayout& layout, uint64_t sequence,
              std::string& out);

 private:
  ZstdCompressor zstd_;
  GaussianQuantizedTables layout_;  // the stream's layout and prediction tables
  std::vector<float> deltas_;  // [kRigChannels, D]
  std::vector<uint8_t> codes_, body_, scratch_;
};

// Decodes a frame of `part`'s stream: its parameters into `params` (shape empty, E ψ), and the
// D dynamic Gaussians' lift (the identity's plus the frame's change) into `lifted`, which holds
// `part.identity` or a previous frame's. Returns the sequence; INVALID_ARGUMENT "RIG frame: …".
absl::StatusOr<uint64_t> ApplyRigFrame(std::string_view bytes, const RigStatic& part, FlameParams& params,
                                       LiftedAttributes& lifted);

}  // namespace gaia
