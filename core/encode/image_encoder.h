// File: image_encoder.h
//
// ImageEncoder: a rendered frame (display-referred float RGB in [0, 1], row 0 at the top) to a
// JPEG or PNG file in memory through OpenImageIO, with provenance metadata: every image declares
// itself synthetic (GAIA paper A.8) in an XMP packet — IPTC DigitalSourceType
// (`algorithmicMedia` for procedural identities, `trainedAlgorithmicMedia` for neural ones),
// the identity id, the model fingerprint and, for an identity made from a user's photo,
// gaia:DerivedFromPhoto="true" — placed in a JPEG APP1 segment (after JFIF's APP0) or
// a PNG iTXt chunk "XML:com.adobe.xmp" (after IHDR); the EXIF ImageDescription says the same in
// words. Buffers are reused across frames.
//
//   ImageEncoder encoder;
//   std::string jpeg;
//   RETURN_IF_ERROR(encoder.Encode(out.rgb.data(), 512, 512, {.format = ImageFormat::kJpeg}, jpeg));
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"

namespace gaia {

enum class ImageFormat { kJpeg, kPng };

inline constexpr char kDigitalSourceAlgorithmic[] = "algorithmicMedia";
inline constexpr char kDigitalSourceTrainedAlgorithmic[] = "trainedAlgorithmicMedia";

struct ImageEncoding {
  ImageFormat format = ImageFormat::kJpeg;
  int jpeg_quality = 90;                                   // 1..100
  std::string digital_source_type = kDigitalSourceAlgorithmic;
  std::string identity_id{};
  std::string model_fingerprint{};
  bool from_photo = false;  // the identity derives from a user's photo (gaia:DerivedFromPhoto="true")
};

// The XMP packet written into every image.
std::string ProvenanceXmp(const ImageEncoding& encoding);

class ImageEncoder {
 public:
  // `rgb` holds width·height·3 floats; `out` receives the file bytes (its buffer reused).
  absl::Status Encode(const float* rgb, int width, int height, const ImageEncoding& encoding, std::string& out);

 private:
  std::vector<unsigned char> pixels_;
  std::vector<unsigned char> file_;
  ImageEncoding provenance_;  // what xmp_ was made for
  std::string xmp_, png_chunk_;
};

}  // namespace gaia
