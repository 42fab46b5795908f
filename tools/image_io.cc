// File: image_io.cc
//
// OpenImageIO-backed PNG writer and generic reader for RgbImage.
//
//   RETURN_IF_ERROR(WritePng("grid.png", ComposeGrid(tiles, 3, Vec3f::Ones(), 8)));
#include "tools/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>

#include "absl/strings/str_cat.h"

namespace gaia {
namespace {

bool EndsWithPngExtension(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png";
}

bool IsLinearColorSpaceName(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name == "linear" || name == "scene_linear" || name == "lin_rec709" || name == "lin_srgb" ||
         name == "acescg" || name == "aces";
}

absl::Status WritePng8(const std::string& path, const RgbImage& image, bool srgb_encode);

}  // namespace

RgbImage MakeRgbImage(int width, int height, const Vec3f& fill) {
  RgbImage image;
  if (width <= 0 || height <= 0) return image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = fill.x();
    image.rgb[i + 1] = fill.y();
    image.rgb[i + 2] = fill.z();
  }
  return image;
}

float LinearToSrgb(float linear) {
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float SrgbToLinear(float encoded) {
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

absl::Status WritePng(const std::string& path, const RgbImage& image) {
  return WritePng8(path, image, /*srgb_encode=*/true);
}

absl::Status WritePngDisplay(const std::string& path, const RgbImage& image) {
  return WritePng8(path, image, /*srgb_encode=*/false);
}

namespace {

// Both PNG writers: clamp to [0, 1] (NaN → 0), optionally sRGB-encode, round to 8 bits.
absl::Status WritePng8(const std::string& path, const RgbImage& image, bool srgb_encode) {
  if (!EndsWithPngExtension(path)) {
    return absl::InvalidArgumentError(absl::StrCat("WritePng: '", path, "' does not end in .png"));
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("WritePng: image for '", path, "' is ", image.width, "x", image.height,
                     " with ", image.rgb.size(), " floats (need width*height*3 > 0)"));
  }
  std::vector<uint8_t> bytes(image.rgb.size());
  for (size_t i = 0; i < bytes.size(); ++i) {
    const float v = image.rgb[i];
    const float clamped = std::isnan(v) ? 0.0f : Clamp(v, 0.0f, 1.0f);
    bytes[i] = static_cast<uint8_t>(
        std::lround((srgb_encode ? LinearToSrgb(clamped) : clamped) * 255.0f));
  }
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) {
    return absl::InternalError(
        absl::StrCat("WritePng: no PNG writer for '", path, "': ", OIIO::geterror()));
  }
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (!out->open(path, spec)) {
    return absl::InternalError(
        absl::StrCat("WritePng: cannot open '", path, "': ", out->geterror()));
  }
  if (!out->write_image(OIIO::TypeDesc::UINT8, bytes.data())) {
    const std::string error = out->geterror();
    out->close();
    return absl::InternalError(absl::StrCat("WritePng: writing '", path, "' failed: ", error));
  }
  if (!out->close()) {
    return absl::InternalError(
        absl::StrCat("WritePng: closing '", path, "' failed: ", out->geterror()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<RgbImage> ReadImage(const std::string& path) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat("ReadImage: cannot open '", path, "': ", OIIO::geterror()));
  }
  const OIIO::ImageSpec spec = in->spec();
  const int width = spec.width;
  const int height = spec.height;
  const int channels = spec.nchannels;
  if (width <= 0 || height <= 0 || channels <= 0 || spec.depth > 1) {
    return absl::InvalidArgumentError(absl::StrCat("ReadImage: '", path, "' has unsupported size ",
                                                   width, "x", height, "x", spec.depth, " with ",
                                                   channels, " channels"));
  }
  std::vector<float> data(static_cast<size_t>(width) * height * channels);
  if (!in->read_image(/*subimage=*/0, /*miplevel=*/0, /*chbegin=*/0, /*chend=*/channels,
                      OIIO::TypeDesc::FLOAT, data.data())) {
    return absl::DataLossError(
        absl::StrCat("ReadImage: reading '", path, "' failed: ", in->geterror()));
  }
  in->close();

  const bool is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT ||
                        spec.format.basetype == OIIO::TypeDesc::HALF ||
                        spec.format.basetype == OIIO::TypeDesc::DOUBLE;
  const std::string color_space = spec.get_string_attribute("oiio:ColorSpace");
  const bool decode_srgb = !is_float && !IsLinearColorSpaceName(color_space);

  RgbImage image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  const size_t num_pixels = static_cast<size_t>(width) * height;
  for (size_t p = 0; p < num_pixels; ++p) {
    const float* src = data.data() + p * channels;
    for (int c = 0; c < 3; ++c) {
      // Grey (1 or 2 channels: Y or YA) replicates channel 0.
      float v = channels >= 3 ? src[c] : src[0];
      if (decode_srgb) v = SrgbToLinear(v);
      image.rgb[p * 3 + c] = v;
    }
  }
  return image;
}

}  // namespace gaia
