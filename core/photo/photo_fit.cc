#include "core/photo/photo_fit.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

absl::Status Prefixed(const std::string& field, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(field, ": ", status.message()));
}

}  // namespace

absl::StatusOr<PhotoFit> FindPhotoFace(const FaceModels& models, std::span<const uint8_t> bytes,
                                       const std::string& field) {
  PhotoFit out;
  absl::StatusOr<Rgb8Image> image = DecodeImage(bytes);
  if (!image.ok()) return Prefixed(field, image.status());
  out.image = *std::move(image);
  ASSIGN_OR_RETURN(const std::vector<FaceAnalysis> faces, AnalyzeFace(models, out.image));
  const FaceAnalysis* face = LargestFace(faces);
  if (face == nullptr) return absl::InvalidArgumentError(absl::StrCat(field, ": no face found"));
  const double side = std::min(face->detection.box.width, face->detection.box.height);
  if (side < kMinFaceSidePx) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: the face is %d px, at least %d px are needed", field,
                                                      static_cast<int>(std::floor(side)), kMinFaceSidePx));
  }
  out.face = *face;
  return out;
}

absl::StatusOr<PhotoFit> FitPhoto(const FaceModels& models, const HeadModel& head, std::span<const uint8_t> bytes,
                                  const std::string& field, const LandmarkFitOptions& options) {
  ASSIGN_OR_RETURN(PhotoFit out, FindPhotoFace(models, bytes, field));
  absl::StatusOr<LandmarkFit> fit = FitLandmarks(head, out.face.landmarks, out.image.width, out.image.height, options);
  if (!fit.ok()) return Prefixed(field, fit.status());
  out.fit = *std::move(fit);
  return out;
}

}  // namespace gaia
