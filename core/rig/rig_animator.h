// File: rig_animator.h
//
// RigAnimator: the client side of RIG — a stream's static part (rig_static.h) animated by its
// frames (rig_frame.h) into the Gaussians the server's GAUSSIANS_F32 output carries for the same
// frame, with the server's own units:
//
//   LBS    V_T, A_j, T_v of the frame's ψ, pose, eyelids and translation on T + B_S(β)  (Eq. 2–3)
//   lift   the dynamic Gaussians' lift: the identity's plus the frame's change
//   μ_T    I'(V_T) + offset                                                           (Eq. 9)
//   Skin   G = S(G_T, J, θ, W_g), SH band 1 turned with each Gaussian                 (Eq. 10)
//
// (SkinAgora for AGORA's composition). What differs from the server is the 8-bit change of the
// dynamic Gaussians' lift (docs/gaussian-buffers.md gives the bound) and LBS's rest joints,
// which the client regresses from T + B_S(β) instead of adding β's regressed bases (float
// rounding). No allocation per frame but the frame decoder's buffers. Not thread-safe.
//
//   RigAnimator animator(part, &pool);
//   ASSIGN_OR_RETURN(uint64_t sequence, animator.Apply(payload));
//   renderer.Render(animator.cloud(), part->camera, {.background = part->background}, image);
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/avatar/lift.h"
#include "core/head/flame_params.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "core/rig/rig_static.h"
#include "core/util/parallel.h"

namespace gaia {

// Wall-clock split of the last Apply, milliseconds.
struct RigAnimatorTimings {
  double decode_ms = 0, lbs_ms = 0, skin_ms = 0;
};

class RigAnimator {
 public:
  // `pool` may be null (single-threaded).
  RigAnimator(std::shared_ptr<const RigStatic> part, ThreadPool* pool);

  // Decodes and animates one frame; the cloud is valid until the next call. On an error the
  // cloud keeps the last good frame.
  absl::StatusOr<uint64_t> Apply(std::string_view frame);

  const GaussianCloud& cloud() const { return cloud_; }
  const FlameParams& params() const { return params_; }
  const RigStatic& part() const { return *part_; }
  const RigAnimatorTimings& timings() const { return timings_; }

 private:
  std::shared_ptr<const RigStatic> part_;
  ThreadPool* pool_;
  LbsEngine lbs_;
  FlameParams params_;
  PosedHead posed_;
  TemplateGaussians templ_;
  GaussianCloud cloud_;
  RigAnimatorTimings timings_;
};

}  // namespace gaia
