#include "core/photo/photo_identity.h"

#include "core/photo/photo_appearance.h"
#include "core/util/status_macros.h"

namespace gaia {

absl::StatusOr<PhotoIdentity> CreatePhotoIdentity(const AvatarRig& rig, const Generator& generator,
                                                  const FaceModels& models, std::span<const uint8_t> photo,
                                                  IdentitySpec spec, ThreadPool* pool, const std::string& field) {
  ASSIGN_OR_RETURN(PhotoFit fit, FitPhoto(models, *rig.head, photo, field));
  return CreatePhotoIdentityFromFit(rig, generator, std::move(fit), std::move(spec), pool);
}

absl::StatusOr<PhotoIdentity> CreatePhotoIdentityFromFit(const AvatarRig& rig, const Generator& generator,
                                                         PhotoFit fit, IdentitySpec spec, ThreadPool* pool) {
  PhotoIdentity out;
  out.fit = std::move(fit);
  spec.beta = out.fit.fit.params.shape;
  spec.draw_shape = false;  // the identity's shape is the fitted β alone, not added to the seed's
  out.appearance = MeasurePhotoAppearance(out.fit.image, out.fit.face.landmarks);
  spec.photo_appearance = out.appearance;
  ASSIGN_OR_RETURN(GeneratedIdentity generated, generator.GenerateIdentity(spec, pool));
  ASSIGN_OR_RETURN(out.texture, ApplyPhotoTexture(rig, generator.activation(), out.fit.image, out.fit.fit, generated.maps));
  out.identity = LiftIdentity(rig, generator.activation(), std::make_shared<const GeneratedIdentity>(std::move(generated)), pool);
  return out;
}

}  // namespace gaia
