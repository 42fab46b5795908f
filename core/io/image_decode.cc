#include "core/io/image_decode.h"

#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include "OpenImageIO/filesystem.h"
#include "OpenImageIO/imagebuf.h"
#include "OpenImageIO/imagebufalgo.h"
#include "OpenImageIO/imageio.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

absl::Status InvalidImage(const std::string& why) { return absl::InvalidArgumentError(absl::StrCat("image: ", why)); }

bool StartsWith(std::span<const uint8_t> bytes, std::span<const uint8_t> magic) {
  return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
}

struct ImageFormat {
  const char* name;    // for messages
  const char* plugin;  // OpenImageIO's format name
};

constexpr ImageFormat kJpegFormat = {"JPEG", "jpeg"}, kPngFormat = {"PNG", "png"};

// The format of the bytes' magic; null when they are neither JPEG nor PNG.
const ImageFormat* FormatOf(std::span<const uint8_t> bytes) {
  static constexpr std::array<uint8_t, 3> kJpegMagic = {0xFF, 0xD8, 0xFF};
  static constexpr std::array<uint8_t, 8> kPngMagic = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (StartsWith(bytes, kJpegMagic)) return &kJpegFormat;
  if (StartsWith(bytes, kPngMagic)) return &kPngFormat;
  return nullptr;
}

uint32_t BigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

// A PNG's chunks (length, type, data, CRC) must lie inside the bytes up to IEND. libpng would
// otherwise read past the end, and OpenImageIO 2.4's read callback leaks its error message when
// it longjmps out of that short read; a truncated upload gets a clearer message here anyway.
absl::Status CheckPngChunks(std::span<const uint8_t> bytes) {
  size_t offset = 8;
  while (true) {
    if (bytes.size() - offset < 12) {
      return InvalidImage(absl::StrFormat("corrupt PNG: truncated at byte %d (no IEND chunk)", offset));
    }
    const uint32_t length = BigEndian32(&bytes[offset]);
    const std::string type(reinterpret_cast<const char*>(&bytes[offset + 4]), 4);
    if (length > bytes.size() - offset - 12) {
      return InvalidImage(absl::StrFormat("corrupt PNG: truncated: chunk '%s' at byte %d needs %d bytes, %d remain",
                                     absl::CHexEscape(type), offset, uint64_t{length} + 12, bytes.size() - offset));
    }
    if (type == "IEND") return absl::OkStatus();
    offset += uint64_t{length} + 12;
  }
}

std::string FirstBytesHex(std::span<const uint8_t> bytes) {
  std::string hex;
  for (size_t i = 0; i < std::min<size_t>(bytes.size(), 8); ++i) absl::StrAppendFormat(&hex, "%02x", bytes[i]);
  return hex;
}

std::string DecoderError(std::string message) {
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message.empty() ? "the decoder gave no reason" : message;
}

// The first three channels as RGB (one channel replicated to grey; two: grey + alpha).
std::vector<uint8_t> ToRgb(const uint8_t* samples, int channels, size_t pixels) {
  std::vector<uint8_t> rgb(pixels * 3);
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* s = samples + i * channels;
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = channels >= 3 ? s[c] : s[0];
  }
  return rgb;
}

// Applies an EXIF orientation (2..8) with ImageBufAlgo::reorient.
absl::StatusOr<Rgb8Image> Reoriented(Rgb8Image image, int orientation) {
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("Orientation", orientation);
  const OIIO::ImageBuf upright = OIIO::ImageBufAlgo::reorient(OIIO::ImageBuf(spec, image.rgb.data()), 1);
  if (upright.has_error()) return InvalidImage(absl::StrCat("cannot apply the EXIF orientation: ", upright.geterror()));
  Rgb8Image out{upright.spec().width, upright.spec().height, std::vector<uint8_t>(image.rgb.size())};
  if (!upright.get_pixels(upright.roi(), OIIO::TypeDesc::UINT8, out.rgb.data())) {
    return InvalidImage(absl::StrCat("cannot apply the EXIF orientation: ", upright.geterror()));
  }
  return out;
}

}  // namespace

absl::StatusOr<Rgb8Image> DecodeImage(std::span<const uint8_t> bytes, const ImageDecodeLimits& limits) {
  if (bytes.empty()) return InvalidImage("no bytes (empty file)");
  if (bytes.size() > limits.max_bytes) {
    return InvalidImage(absl::StrFormat("%d bytes exceed the limit of %d bytes", bytes.size(), limits.max_bytes));
  }
  const ImageFormat* format = FormatOf(bytes);
  if (format == nullptr) {
    return InvalidImage(absl::StrCat("unsupported format: not a JPEG or PNG (first bytes ", FirstBytesHex(bytes), ")"));
  }
  if (format == &kPngFormat) RETURN_IF_ERROR(CheckPngChunks(bytes));
  OIIO::Filesystem::IOMemReader reader(const_cast<uint8_t*>(bytes.data()), bytes.size());
  OIIO::Filesystem::IOProxy* proxy = &reader;
  OIIO::ImageSpec config;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  config.attribute("oiio:UnassociatedAlpha", 1);  // the file's colour samples, not premultiplied
  // Only the magic's own reader (ImageInput::open would try every other format's on failure).
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(format->plugin, false, &config, proxy);
  OIIO::ImageSpec opened;
  if (in == nullptr || !in->open("photo", opened, config)) {
    return InvalidImage(absl::StrCat("corrupt ", format->name, ": ",
                                DecoderError(in == nullptr ? OIIO::geterror() : in->geterror())));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.nchannels > 4 ||
      !spec.channelformats.empty()) {
    return InvalidImage(absl::StrFormat("corrupt %s: %d×%d pixels, %d channels", format->name, spec.width, spec.height,
                                   spec.nchannels));
  }
  if (spec.width > limits.max_side || spec.height > limits.max_side) {
    return InvalidImage(absl::StrFormat("%d×%d pixels exceed the limit of %d per side", spec.width, spec.height,
                                   limits.max_side));
  }
  const int channels = spec.nchannels;
  const size_t samples = static_cast<size_t>(spec.width) * spec.height * channels;
  // Read in the file's own sample type (asking OpenImageIO to convert, or for a channel subset,
  // costs a 64 MB chunk buffer whatever the image size), then converted to 8 bits; not zeroed:
  // read_image writes every sample or fails (a 100-byte header may claim 4096²).
  const std::unique_ptr<uint8_t[]> native(new uint8_t[samples * spec.format.size()]);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UNKNOWN, native.get())) {
    return InvalidImage(absl::StrCat("corrupt ", format->name, ": ", DecoderError(in->geterror())));
  }
  std::unique_ptr<uint8_t[]> converted;
  if (spec.format != OIIO::TypeDesc::UINT8) {
    converted.reset(new uint8_t[samples]);
    if (!OIIO::convert_pixel_values(spec.format, native.get(), OIIO::TypeDesc::UINT8, converted.get(),
                                    static_cast<int>(samples))) {
      return InvalidImage(absl::StrCat("corrupt ", format->name, ": unsupported sample type ", spec.format.c_str()));
    }
  }
  Rgb8Image image{spec.width, spec.height,
                  ToRgb(converted ? converted.get() : native.get(), channels, samples / channels)};
  const int orientation = spec.get_int_attribute("Orientation", 1);
  if (orientation >= 2 && orientation <= 8) return Reoriented(std::move(image), orientation);
  return image;
}

}  // namespace gaia
