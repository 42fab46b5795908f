#include "client/rgb8_image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "absl/strings/str_format.h"

namespace gaia::client {
namespace {

OIIO::ImageSpec Rgb8Spec(int width, int height) {
  return OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8);
}

}  // namespace

Rgb8Image MakeRgb8Image(int width, int height, uint8_t r, uint8_t g, uint8_t b) {
  Rgb8Image image{width, height, {}};
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = r;
    image.rgb[i + 1] = g;
    image.rgb[i + 2] = b;
  }
  return image;
}

absl::StatusOr<Rgb8Image> DecodeImage(std::string_view bytes, const std::string& name_hint) {
  OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(name_hint, nullptr, &memory);
  if (!in) {
    return absl::InvalidArgumentError(absl::StrFormat("cannot decode %s payload of %d bytes: %s",
                                                      name_hint, bytes.size(), OIIO::geterror()));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    return absl::InvalidArgumentError(absl::StrFormat("%s payload: empty image", name_hint));
  }
  const int channels = spec.nchannels;
  std::vector<uint8_t> data(static_cast<size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, data.data())) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s payload: decoding failed: %s", name_hint, in->geterror()));
  }
  Rgb8Image image{spec.width, spec.height, {}};
  image.rgb.resize(static_cast<size_t>(spec.width) * spec.height * 3);
  for (size_t p = 0; p < static_cast<size_t>(spec.width) * spec.height; ++p) {
    for (int c = 0; c < 3; ++c) image.rgb[p * 3 + c] = data[p * channels + (channels >= 3 ? c : 0)];
  }
  return image;
}

Rgb8Image FitWithin(const Rgb8Image& image, int max_side) {
  const int longest = std::max(image.width, image.height);
  if (longest <= max_side) return image;
  const double scale = static_cast<double>(max_side) / longest;
  const int width = std::max(1, static_cast<int>(std::lround(image.width * scale)));
  const int height = std::max(1, static_cast<int>(std::lround(image.height * scale)));
  const OIIO::ImageBuf source(Rgb8Spec(image.width, image.height),
                              const_cast<uint8_t*>(image.rgb.data()));
  const OIIO::ImageBuf scaled =
      OIIO::ImageBufAlgo::resize(source, "", 0, OIIO::ROI(0, width, 0, height, 0, 1, 0, 3));
  Rgb8Image out{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 3)};
  scaled.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::UINT8,
                    out.rgb.data());
  return out;
}

void Paste(const Rgb8Image& tile, int x, int y, Rgb8Image& canvas) {
  for (int row = 0; row < tile.height; ++row) {
    const int cy = y + row;
    if (cy < 0 || cy >= canvas.height) continue;
    const int first = std::max(0, -x);
    const int last = std::min(tile.width, canvas.width - x);
    if (first >= last) continue;
    std::memcpy(&canvas.rgb[(static_cast<size_t>(cy) * canvas.width + x + first) * 3],
                &tile.rgb[(static_cast<size_t>(row) * tile.width + first) * 3],
                static_cast<size_t>(last - first) * 3);
  }
}

absl::Status WritePngImage(const std::string& path, const Rgb8Image& image) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) {
    return absl::InvalidArgumentError(
        absl::StrFormat("'%s': no image writer for this name: %s", path, OIIO::geterror()));
  }
  OIIO::ImageSpec spec = Rgb8Spec(image.width, image.height);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()) ||
      !out->close()) {
    return absl::InternalError(absl::StrFormat("writing '%s' failed: %s", path, out->geterror()));
  }
  return absl::OkStatus();
}

}  // namespace gaia::client
