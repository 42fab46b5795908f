// File: photo_appearance.h
//
// MeasurePhotoAppearance: the skin and hair colours a photo shows, read at places its 68
// landmarks name, for the procedural parts of a photo identity (the neck, ears, scalp and hair
// the photo does not texture) to be painted the person's colours (IdentitySpec::photo_appearance).
//
//   skin   the per-channel median over two cheek disks, each centred between the nose tip (30)
//          and the jaw line (2, 14), of radius 0.12·(outer eye corner distance, 36–45)
//   hair   the per-channel median over a band just above the hairline: along columns from the
//          brows' inner points (18 … 25) up the face (chin 8 → brows 19, 24), the hairline is the
//          first run of pixels whose colour differs from the skin by more than kHairSkinContrast,
//          from 0.1 of that length above the brows up to 0.6 of it; the band is the next 0.15 of
//          it, pixels like the skin left out (so the background above the hair is not reached).
//          Seen where at least half of the columns find a hairline with the band inside the photo
//          (else the photo shows a bald head or a forehead cut off, not hair).
//
// Colours are display RGB in [0, 1], as the photo's pixels.
//
//   ASSIGN_OR_RETURN(PhotoFit fit, FitPhoto(models, head, bytes));
//   spec.photo_appearance = MeasurePhotoAppearance(fit.image, fit.face.landmarks);
#pragma once

#include "core/face/face_analysis.h"
#include "core/generator/generator.h"
#include "core/io/image_decode.h"

namespace gaia {

// Euclidean distance in display RGB below which a pixel above the brows is taken for skin.
inline constexpr double kHairSkinContrast = 0.12;

IdentitySpec::PhotoAppearance MeasurePhotoAppearance(const Rgb8Image& photo, const Landmarks68& landmarks);

}  // namespace gaia
