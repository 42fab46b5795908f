// File: avatar.h
//
// Avatar: one animated identity (head model + rig + cached identity). Animate wires the
// per-frame units, each a file of its own beside its plain twin in avatar_reference.h:
//
//   LBS                 V_T, A_j, T_v of (β of the identity, ψ, θ, eyelids, t)   (Eq. 2–3)  head/lbs.h
//   expression branch   δA = B_e(w_s, ψ)                                         (Eq. 5)   generator.h
//   ComposeMaps         A = Ā + M ⊙ δA                                           (Eq. 6)   compose.h
//   Lift                G_T: I(A, t_g) activated, μ_T = I'(V_T) + offset          (Eq. 7–9) lift.h
//   Skin                G = S(G_T, J, θ, W_g)                                    (Eq. 10)  skin.h
//
// With Composition::kAgora (core/attributes/composition.h) ComposeAgora and SkinAgora take the
// place of the last three: every Gaussian is recomposed from I(Ā) and I(δA), μ = I'(V_posed) +
// R₀·offset, q = q(R₀) ⊗ q.
//
// → a GaussianCloud (SH degree 1) for the renderer. Gaussians outside M's reach keep Ā's lifted
// attributes from the identity, so they are bit-identical across expressions. No allocation per
// frame once constructed. Not thread-safe: one Avatar per stream; the pool may be shared with
// other work that does not run concurrently with Animate.
//
//   Avatar avatar(rig, identity, generator, &pool);
//   const GaussianCloud& cloud = avatar.Animate(frame);
//   renderer.Render(cloud, camera, {}, image);
#pragma once

#include <memory>

#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/attributes/composition.h"
#include "core/avatar/compose.h"
#include "core/avatar/identity.h"
#include "core/avatar/lift.h"
#include "core/avatar/skinning_options.h"
#include "core/generator/generator.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "core/uv/avatar_rig.h"
#include "core/util/parallel.h"

namespace gaia {

// Wall-clock split of the last Animate call, milliseconds (kAgora: compose_ms covers ComposeAgora,
// lift_ms is 0).
struct AvatarTimings {
  double lbs_ms = 0, expression_ms = 0, compose_ms = 0, lift_ms = 0, skin_ms = 0;
};

class Avatar {
 public:
  Avatar(std::shared_ptr<const AvatarRig> rig, std::shared_ptr<const Identity> identity,
         const Generator& generator, ThreadPool* pool, SkinningOptions options = {});

  // `frame` must pass ValidateFlameParams for the rig's head; its `shape` is ignored (β is the
  // identity's). Returns the posed Gaussians, valid until the next call.
  const GaussianCloud& Animate(const FlameParams& frame);
  // Animate without the skinning: LBS, the expression branch, compose and lift, so canonical()
  // and posed() hold the frame (what a RIG client needs; cloud() is left unskinned, skin_ms 0).
  const LiftedAttributes& AnimateCanonical(const FlameParams& frame);

  // Off: the expression branch is not run and δA stays 0, so every Gaussian keeps the identity's
  // appearance Ā and moves only with the head (LBS: ψ, jaw, eyelids, pose). On by default.
  void SetExpressionAppearance(bool on);

  const GaussianCloud& cloud() const { return cloud_; }
  // The last frame's Gaussians before skinning (G_T's attributes: SH in canonical axes).
  const LiftedAttributes& canonical() const { return templ_.lifted; }
  const PosedHead& posed() const { return posed_; }
  const AvatarTimings& timings() const { return timings_; }
  const Identity& identity() const { return *identity_; }
  const AvatarRig& rig() const { return *rig_; }
  Composition composition() const { return composition_; }

 private:
  // This frame's parameters with the identity's β.
  void SetFrame(const FlameParams& frame);
  ExpressionInput ExpressionInputOfFrame() const;

  std::shared_ptr<const AvatarRig> rig_;
  std::shared_ptr<const Identity> identity_;
  ActivationConstants activation_;
  Composition composition_;
  SkinningOptions options_;
  ThreadPool* pool_;
  bool expression_appearance_ = true;
  std::unique_ptr<ExpressionBranch> branch_;
  LbsEngine lbs_;
  FlameParams params_;          // the frame with the identity's β
  PosedHead posed_;
  AttributeMaps delta_;         // δA
  ComposedMaps composed_;       // A on M
  TemplateGaussians templ_;     // G_T
  GaussianCloud cloud_;         // G
  AvatarTimings timings_;
};

}  // namespace gaia
