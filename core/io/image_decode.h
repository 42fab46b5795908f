// File: image_decode.h
//
// The decode path of user photos: JPEG or PNG bytes held in memory → 8-bit RGB (row 0 at the
// top), through OpenImageIO reading from a memory proxy. The format is taken from the magic
// bytes (JPEG FF D8 FF, PNG 89 'PNG' 0D 0A 1A 0A), never from a name. Limits are checked before
// any pixel is decoded: at most 10 MiB of bytes and at most 4096 pixels per side (so ≤ 4096²).
// Grey is replicated to RGB; alpha and extra channels are dropped, neither composited nor
// premultiplied (the file's own samples, as a tfjs tensor of pngjs' first three channels);
// 16-bit samples are scaled to 8 bits. An EXIF orientation tag is applied, so the pixels are
// upright the way a browser shows the photo.
// A PNG's chunks must lie inside the bytes up to IEND (a truncated upload says so). Only the
// magic's own OpenImageIO reader runs (no fallback to other formats). Every failure is
// INVALID_ARGUMENT starting "image: " and saying why: empty, too many bytes, not a JPEG or PNG,
// too many pixels, truncated, or corrupt (with the decoder's own message).
//
//   ASSIGN_OR_RETURN(Rgb8Image photo, DecodeImage(bytes));
//   const uint8_t* p = photo.Pixel(x, y);   // p[0..2] = R, G, B
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"

namespace gaia {

struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // [height][width][3], row 0 at the top

  const uint8_t* Pixel(int x, int y) const { return rgb.data() + (static_cast<size_t>(y) * width + x) * 3; }
};

struct ImageDecodeLimits {
  size_t max_bytes = 10 * 1024 * 1024;  // 10 MiB
  int max_side = 4096;                  // pixels, width and height each
};

absl::StatusOr<Rgb8Image> DecodeImage(std::span<const uint8_t> bytes, const ImageDecodeLimits& limits = {});

}  // namespace gaia
