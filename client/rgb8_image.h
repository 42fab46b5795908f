// File: rgb8_image.h
//
// Rgb8Image: 8-bit RGB pixels as a frame arrives (display-referred, row 0 at the top), decoded
// from a JPEG/PNG payload in memory and written back through OpenImageIO.
//
//   ASSIGN_OR_RETURN(Rgb8Image frame, DecodeImage(payload, "frame.jpg"));
//   Rgb8Image thumb = FitWithin(frame, 256);
//   RETURN_IF_ERROR(WritePngImage("thumb.png", thumb));
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gaia::client {

struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // [height·width·3]
};

// A width×height image of one colour.
Rgb8Image MakeRgb8Image(int width, int height, uint8_t r, uint8_t g, uint8_t b);

// Decodes an image file held in memory; `name_hint` ("frame.jpg") tells OpenImageIO the format.
// One channel is replicated to grey, alpha dropped. INVALID_ARGUMENT for undecodable bytes.
absl::StatusOr<Rgb8Image> DecodeImage(std::string_view bytes, const std::string& name_hint);

// `image` scaled down (never up) so that neither side exceeds `max_side`, keeping the aspect.
Rgb8Image FitWithin(const Rgb8Image& image, int max_side);

// Copies `tile` into `canvas` with its top-left corner at (x, y), clipped to the canvas.
void Paste(const Rgb8Image& tile, int x, int y, Rgb8Image& canvas);

// Writes an 8-bit RGB PNG (sRGB). Errors name the path.
absl::Status WritePngImage(const std::string& path, const Rgb8Image& image);

}  // namespace gaia::client
