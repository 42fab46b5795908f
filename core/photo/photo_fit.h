// File: photo_fit.h
//
// FitPhoto: a user's photo (JPEG/PNG bytes) to a fitted head — decode with the photo limits
// (core/io/image_decode.h), find faces and their 68 landmarks (core/face, face-api's nets), take
// the largest face, which must be at least kMinFaceSidePx on its box's shorter side, and fit the
// head to its landmarks (landmark_fit.h). Errors are INVALID_ARGUMENT with a reason a user can act
// on, prefixed by `field` (the caller's name for the photo, e.g. "spec.photo"):
//   "spec.photo: image: not a JPEG or PNG file", "spec.photo: no face found",
//   "spec.photo: the face is 41 px, at least 64 px are needed".
//
//   ASSIGN_OR_RETURN(PhotoFit fit, FitPhoto(models, head, bytes, "spec.photo"));
//   fit.fit.params;   // β, ψ, jaw, eyelids;  fit.fit.camera: the photo's camera and head pose
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "absl/status/statusor.h"
#include "core/face/face_analysis.h"
#include "core/head/head_model.h"
#include "core/io/image_decode.h"
#include "core/photo/landmark_fit.h"

namespace gaia {

inline constexpr int kMinFaceSidePx = 64;

struct PhotoFit {
  Rgb8Image image;      // the decoded photo
  FaceAnalysis face;    // the largest face
  LandmarkFit fit;
};

// FitPhoto's first half, also each frame of a track (photo_track.h): the photo decoded and its
// largest face, which must be at least kMinFaceSidePx; `fit` is left default.
absl::StatusOr<PhotoFit> FindPhotoFace(const FaceModels& models, std::span<const uint8_t> bytes,
                                       const std::string& field = "photo");

absl::StatusOr<PhotoFit> FitPhoto(const FaceModels& models, const HeadModel& head, std::span<const uint8_t> bytes,
                                  const std::string& field = "photo", const LandmarkFitOptions& options = {});

}  // namespace gaia
