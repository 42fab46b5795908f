// File: procedural_generator.h
//
// ProceduralGenerator: the embedded default two-branch generator (same interface as a neural
// one, generator.h), painting attribute maps by code for any head model with the usual region
// masks (the procedural head, or FLAME with SMIRK's masks).
//
// Identity branch (seed or z, β): traits drawn from the seed (identity_traits.h) → skin tone,
// redness, pores, freckles, beard shadow, hair colour/style/hairline/volume, eyebrows (shape,
// tilt, length), iris colour, lips, age, sex-typical cues; the identity's shape β drawn from the
// seed as well (identity_shape.h) with the spec's β added to it (GeneratedIdentity.beta, what LBS
// uses; the spec's β alone on heads other than the procedural one); painted per texel on the
// β-shaped neutral head (appearance_painter.h) with
// baked soft key/fill lighting, cavity occlusion and a view-facing SH band-1 term; Gaussians
// sized to the texel spacing, flattened along the normal, hair and brows elongated along their
// flow, hair lifted off the scalp by position offsets. The latent w_s is the trait vector.
//
// Expression branch (w_s, ψ, jaw, eyelids, and the frame's posed head): the skin's local stretch
// under the current expression (per-face UV Jacobians of the posed mesh against the neutral one)
// drives crease shading (crease_patterns.h: forehead lines, glabella, crow's feet, nasolabial
// folds, lip lines) and a general darkening of compressed / lightening of stretched skin; in the
// mouth region stretched texels grow their Gaussians (scale offsets) so opening lips stay
// closed surfaces, and the mouth cavity and teeth brighten as the jaw opens.
// `camera` and `truncation` of the spec have no procedural meaning and are ignored.
#pragma once

#include <memory>
#include <optional>

#include "core/uv/avatar_rig.h"
#include "core/generator/generator.h"
#include "core/generator/procedural/crease_patterns.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/head/face_anchors.h"
#include "core/generator/procedural/texel_regions.h"
#include "core/generator/procedural/texel_surface.h"

namespace gaia {

// The length of an explicit latent z the procedural generator takes (it is hashed to a seed);
// that of the usual StyleGAN mapping input.
inline constexpr int kProceduralZDim = 512;

// A seed's traits painted a photo's measured colours (IdentitySpec::photo_appearance): its skin,
// its hair and brows where the photo shows hair, no grown facial hair (the photo's own face is
// textured over the seed's). Where the photo shows hair at its hairline a bald or receding style
// would contradict it, so such a seed takes the short style at the usual hairline; the rest of the
// seed's traits stay. Without a photo the traits are returned as drawn.
IdentityTraits WithPhotoAppearance(IdentityTraits traits,
                                   const std::optional<IdentitySpec::PhotoAppearance>& photo);

class ProceduralGenerator : public Generator {
 public:
  explicit ProceduralGenerator(std::shared_ptr<const AvatarRig> rig);

  std::string_view kind() const override { return "procedural"; }
  int resolution() const override { return rig_->map_resolution(); }
  const ActivationConstants& activation() const override { return activation_; }
  absl::StatusOr<GeneratedIdentity> GenerateIdentity(const IdentitySpec& spec,
                                                     ThreadPool* pool) const override;
  std::unique_ptr<ExpressionBranch> NewExpressionBranch(
      std::shared_ptr<const GeneratedIdentity> identity) const override;

  // Identity-independent data the expression branch reads (indices: map bindings).
  const AvatarRig& rig() const { return *rig_; }
  const FaceAnchors& anchors() const { return anchors_; }
  const TexelRegions& regions() const { return regions_; }
  const std::vector<Vec3f>& template_positions() const { return template_surface_.position; }
  const std::vector<int>& mask_gaussians() const { return mask_gaussians_; }
  const std::vector<std::array<CreasePattern, kMaxCreases>>& creases() const { return creases_; }
  const std::vector<int>& crease_counts() const { return crease_counts_; }
  // [G] the texels an eyelid moves (the folded lid skin that shuts the eye: shut_lids.h), the
  // template's cavity occlusion and the shut-lid template's.
  const std::vector<bool>& shut_lid() const { return shut_lid_; }
  const std::vector<float>& occlusion() const { return occlusion_; }
  const std::vector<float>& shut_occlusion() const { return shut_occlusion_; }

 private:
  std::shared_ptr<const AvatarRig> rig_;
  ActivationConstants activation_;
  FaceAnchors anchors_;
  TexelRegions regions_;
  TexelSurface template_surface_;
  std::vector<Vec3f> lids_closed_;         // [G] template positions with both eyelids closed
  std::vector<float> occlusion_;           // [G of the map bindings]
  std::vector<float> shut_occlusion_;      // [G] with both eyelids closed
  std::vector<bool> shut_lid_;             // [G]
  std::vector<float> shut_edge_distance_;  // [G] to the nearest lid edge, both lids shut
  std::vector<int> mask_gaussians_;        // map-binding indices of M's texels
  std::vector<std::array<CreasePattern, kMaxCreases>> creases_;  // [mask_gaussians_]
  std::vector<int> crease_counts_;                                // [mask_gaussians_]
};

}  // namespace gaia
