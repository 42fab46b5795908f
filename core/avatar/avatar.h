// File: avatar.h
//
// Avatar: one animated identity (head model + bindings + cached identity) → per frame
//
//   LBS of (β of the identity, ψ, θ, eyelids, t)            → V_T, A_j, T_v      (Eq. 2–3)
//   expression branch δA = B_e(w_s, ψ)                                            (Eq. 5)
//   A = Ā + M ⊙ δA, lifted only where a Gaussian reads M                          (Eq. 6–9)
//   μ_T = I'(V_T) + offset; T_g = Σ_k b_k T_v[v_k] (= Σ_j W_gj A_j); μ = T_g·[μ_T; 1] + eyelids
//   + t; q = polar(T_g) ⊗ q_T; SH band 1 rotated by polar(T_g)                    (Eq. 10)
//
// With Composition::kAgora (composition.h) the lift and skinning steps are AGORA's instead: every
// Gaussian is recomposed from I(Ā) and I(δA), μ = I'(V_posed) + R₀·offset, q = q(R₀) ⊗ q.
//
// → a GaussianCloud (SH degree 1) for the renderer. Gaussians outside M's reach take Ā's lifted
// attributes from the identity unchanged, so they are bit-identical across expressions. No
// allocation per frame once constructed. Not thread-safe: one Avatar per stream; the pool may be
// shared with other work that does not run concurrently with Animate.
//
//   Avatar avatar(rig, identity, generator, &pool);
//   const GaussianCloud& cloud = avatar.Animate(frame);
//   renderer.Render(cloud, camera, {}, image);
#pragma once

#include <memory>

#include "core/avatar/identity.h"
#include "core/avatar/skinning_options.h"
#include "core/generator/generator.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "core/uv/avatar_rig.h"
#include "core/util/parallel.h"

namespace gaia {

// Wall-clock split of the last Animate call, milliseconds.
struct AvatarTimings {
  double lbs_ms = 0, expression_ms = 0, lift_ms = 0, skin_ms = 0;
};

class Avatar {
 public:
  Avatar(std::shared_ptr<const AvatarRig> rig, std::shared_ptr<const Identity> identity,
         const Generator& generator, ThreadPool* pool, SkinningOptions options = {});

  // `frame` must pass ValidateFlameParams for the rig's head; its `shape` is ignored (β is the
  // identity's). Returns the posed Gaussians, valid until the next call.
  const GaussianCloud& Animate(const FlameParams& frame);

  const GaussianCloud& cloud() const { return cloud_; }
  const PosedHead& posed() const { return posed_; }
  const AvatarTimings& timings() const { return timings_; }
  const Identity& identity() const { return *identity_; }
  const AvatarRig& rig() const { return *rig_; }

 private:
  void LiftExpressionGaussians();
  void Skin(const FlameParams& frame);
  void ComposeAgora();

  std::shared_ptr<const AvatarRig> rig_;
  std::shared_ptr<const Identity> identity_;
  ActivationConstants activation_;
  Composition composition_;
  SkinningOptions options_;
  ThreadPool* pool_;
  std::unique_ptr<ExpressionBranch> branch_;
  LbsEngine lbs_;
  FlameParams params_;          // the frame with the identity's β
  PosedHead posed_;
  AttributeMaps delta_;         // δA
  LiftedAttributes lifted_;     // this frame's lifted attributes (identity's outside M)
  GaussianCloud cloud_;
  AvatarTimings timings_;
};

}  // namespace gaia
