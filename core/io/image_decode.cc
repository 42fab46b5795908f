#include "core/io/image_decode.h"

#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include "OpenImageIO/filesystem.h"
#include "OpenImageIO/imagebuf.h"
#include "OpenImageIO/imagebufalgo.h"
#include "OpenImageIO/imageio.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gaia {
namespace {

absl::Status Invalid(const std::string& why) { return absl::InvalidArgumentError(absl::StrCat("image: ", why)); }

bool StartsWith(std::span<const uint8_t> bytes, std::span<const uint8_t> magic) {
  return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
}

// The OpenImageIO plugin for the bytes' magic, as the file name it picks plugins by; null when
// the bytes are neither JPEG nor PNG.
const char* PluginFileName(std::span<const uint8_t> bytes) {
  static constexpr std::array<uint8_t, 3> kJpeg = {0xFF, 0xD8, 0xFF};
  static constexpr std::array<uint8_t, 8> kPng = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (StartsWith(bytes, kJpeg)) return "photo.jpg";
  if (StartsWith(bytes, kPng)) return "photo.png";
  return nullptr;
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
std::vector<uint8_t> ToRgb(const std::vector<uint8_t>& samples, int channels, size_t pixels) {
  std::vector<uint8_t> rgb(pixels * 3);
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* s = samples.data() + i * channels;
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = channels >= 3 ? s[c] : s[0];
  }
  return rgb;
}

// Applies an EXIF orientation (2..8) with ImageBufAlgo::reorient.
absl::StatusOr<Rgb8Image> Reoriented(Rgb8Image image, int orientation) {
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("Orientation", orientation);
  const OIIO::ImageBuf upright = OIIO::ImageBufAlgo::reorient(OIIO::ImageBuf(spec, image.rgb.data()), 1);
  if (upright.has_error()) return Invalid(absl::StrCat("cannot apply the EXIF orientation: ", upright.geterror()));
  Rgb8Image out{upright.spec().width, upright.spec().height, std::vector<uint8_t>(image.rgb.size())};
  if (!upright.get_pixels(upright.roi(), OIIO::TypeDesc::UINT8, out.rgb.data())) {
    return Invalid(absl::StrCat("cannot apply the EXIF orientation: ", upright.geterror()));
  }
  return out;
}

}  // namespace

absl::StatusOr<Rgb8Image> DecodeImage(std::span<const uint8_t> bytes, const ImageDecodeLimits& limits) {
  if (bytes.empty()) return Invalid("no bytes (empty file)");
  if (bytes.size() > limits.max_bytes) {
    return Invalid(absl::StrFormat("%d bytes exceed the limit of %d bytes", bytes.size(), limits.max_bytes));
  }
  const char* plugin = PluginFileName(bytes);
  if (plugin == nullptr) {
    return Invalid(absl::StrCat("unsupported format: not a JPEG or PNG (first bytes ", FirstBytesHex(bytes), ")"));
  }
  const std::string format = std::string(plugin) == "photo.jpg" ? "JPEG" : "PNG";
  OIIO::Filesystem::IOMemReader reader(const_cast<uint8_t*>(bytes.data()), bytes.size());
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the file's colour samples, not premultiplied
  OIIO::Filesystem::IOProxy* proxy = &reader;     // with a config, OIIO takes the proxy from it
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(plugin, &config, &reader);
  if (in == nullptr) return Invalid(absl::StrCat("corrupt ", format, ": ", DecoderError(OIIO::geterror())));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    return Invalid(absl::StrFormat("corrupt %s: %d×%d pixels, %d channels", format, spec.width, spec.height,
                                   spec.nchannels));
  }
  if (spec.width > limits.max_side || spec.height > limits.max_side) {
    return Invalid(absl::StrFormat("%d×%d pixels exceed the limit of %d per side", spec.width, spec.height,
                                   limits.max_side));
  }
  const int channels = std::min(spec.nchannels, 3);
  const size_t pixels = static_cast<size_t>(spec.width) * spec.height;
  std::vector<uint8_t> samples(pixels * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, samples.data())) {
    return Invalid(absl::StrCat("corrupt ", format, ": ", DecoderError(in->geterror())));
  }
  Rgb8Image image{spec.width, spec.height, ToRgb(samples, channels, pixels)};
  const int orientation = spec.get_int_attribute("Orientation", 1);
  if (orientation >= 2 && orientation <= 8) return Reoriented(std::move(image), orientation);
  return image;
}

}  // namespace gaia
