// File: image_io.h
//
// RgbImage (linear float RGB, row 0 at the top) and its PNG / generic image I/O through
// OpenImageIO. Pixels are stored linear; WritePng sRGB-encodes to 8 bits and ReadImage decodes
// integer-typed (8/16-bit) files back to linear.
//
//   RgbImage image = MakeRgbImage(256, 128, Vec3f(0.2f, 0.2f, 0.2f));
//   RETURN_IF_ERROR(WritePng("/tmp/preview.png", image));
//   ASSIGN_OR_RETURN(RgbImage back, ReadImage("/tmp/preview.png"));
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/util/math.h"

namespace gaia {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // [height*width*3], row 0 at the top, linear colour in [0,1]
};

// A width×height image filled with `fill` (empty if either size is not positive).
RgbImage MakeRgbImage(int width, int height, const Vec3f& fill);

// Pixel (x, y) of `image`, x to the right, y down. No bounds checks.
inline Vec3f PixelAt(const RgbImage& image, int x, int y) {
  const float* p = image.rgb.data() + (static_cast<size_t>(y) * image.width + x) * 3;
  return Vec3f(p[0], p[1], p[2]);
}
inline void SetPixel(RgbImage& image, int x, int y, const Vec3f& c) {
  float* p = image.rgb.data() + (static_cast<size_t>(y) * image.width + x) * 3;
  p[0] = c.x();
  p[1] = c.y();
  p[2] = c.z();
}

// The sRGB transfer functions (IEC 61966-2-1), for values in [0, 1].
float LinearToSrgb(float linear);
float SrgbToLinear(float encoded);

// Writes `image` as an 8-bit sRGB RGB PNG. `path` must end in ".png" (any case). Values are
// clamped to [0, 1] before encoding; NaN writes 0. Errors name the path.
absl::Status WritePng(const std::string& path, const RgbImage& image);

// Like WritePng, for values that are already display-referred (sRGB-encoded, e.g. a 3DGS
// render): clamped to [0, 1] (NaN → 0) and rounded to 8 bits as they are, with no transfer
// function applied. The file is tagged sRGB, so ReadImage decodes it to linear.
absl::Status WritePngDisplay(const std::string& path, const RgbImage& image);

// Reads any image OpenImageIO can read into linear float RGB. Integer-typed files (8/16-bit PNG,
// JPEG, ...) are sRGB-decoded unless the file declares a linear colour space; float files (EXR,
// HDR) are taken as linear. One channel is replicated to grey; alpha and extra channels are
// dropped (not composited). Only the first subimage is read. Errors name the path.
absl::StatusOr<RgbImage> ReadImage(const std::string& path);

}  // namespace gaia
