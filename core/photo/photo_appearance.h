// File: photo_appearance.h
//
// MeasurePhotoAppearance: the skin and hair colours a photo shows, read at places its 68
// landmarks name, for the procedural parts of a photo identity (the neck, ears, scalp and hair
// the photo does not texture) to be painted the person's colours (IdentitySpec::photo_appearance).
//
//   skin   the per-channel median over two cheek disks, each centred between the nose tip (30)
//          and the jaw line (2, 14), of radius 0.12·(outer eye corner distance, 36–45)
//   hair   the per-channel median over a disk above the brows: centred at the brows' mid point
//          (19, 24) moved 0.75·(chin 8 → brows) further up the face, radius 0.15 of that length;
//          seen where the disk lies inside the photo and its colour differs from the skin by more
//          than kHairSkinContrast (else the photo shows forehead or background there, not hair)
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

// Euclidean distance in display RGB below which a patch above the brows is taken for skin.
inline constexpr double kHairSkinContrast = 0.12;

IdentitySpec::PhotoAppearance MeasurePhotoAppearance(const Rgb8Image& photo, const Landmarks68& landmarks);

}  // namespace gaia
