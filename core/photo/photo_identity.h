// File: photo_identity.h
//
// CreatePhotoIdentity: an identity from a user's photo (issue 17, paper A.1's one-shot avatar):
// FitPhoto finds the largest face and fits the head (β, ψ, jaw, eyelids, pose, focal); the
// generator's identity branch runs on the spec with β replaced by the fitted β; the photo is
// projected into Ā's colour (ApplyPhotoTexture, with the head posed as in the photo); Ā is lifted.
// The fitted ψ, jaw and eyelids only place the photo on the surface: the identity itself is
// neutral (its expression comes from the stream's frames), and they are reported in `fit`.
//
//   ASSIGN_OR_RETURN(PhotoIdentity p, CreatePhotoIdentity(*rig, generator, models, bytes, spec, &pool));
//   Avatar avatar(rig, p.identity, generator, &pool);
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "absl/status/statusor.h"
#include "core/avatar/identity.h"
#include "core/face/face_analysis.h"
#include "core/generator/generator.h"
#include "core/photo/photo_fit.h"
#include "core/photo/photo_texture.h"

namespace gaia {

struct PhotoIdentity {
  std::shared_ptr<const Identity> identity;
  PhotoFit fit;
  PhotoTextureReport texture;
  IdentitySpec::PhotoAppearance appearance;  // the photo's skin and hair colours it was painted with
};

// Errors of the photo are INVALID_ARGUMENT prefixed by `field` (photo_fit.h).
absl::StatusOr<PhotoIdentity> CreatePhotoIdentity(const AvatarRig& rig, const Generator& generator,
                                                  const FaceModels& models, std::span<const uint8_t> photo,
                                                  IdentitySpec spec, ThreadPool* pool,
                                                  const std::string& field = "photo");

// The same from a fit already made (FitPhoto); takes `fit` over.
absl::StatusOr<PhotoIdentity> CreatePhotoIdentityFromFit(const AvatarRig& rig, const Generator& generator,
                                                         PhotoFit fit, IdentitySpec spec, ThreadPool* pool);

}  // namespace gaia
