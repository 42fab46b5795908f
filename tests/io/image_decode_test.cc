// The photo decode path: PNG and JPEG bytes (written here with OpenImageIO) → RGB8, channel
// handling, the EXIF orientation, and an INVALID_ARGUMENT with a reason for every bad input.
#include "core/io/image_decode.h"

#include <cstring>
#include <filesystem>

#include "OpenImageIO/imageio.h"
#include "core/io/file_bytes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// Writes a width×height image of `channels` samples of `type` with OpenImageIO and returns the
// file's bytes; `attributes` go into the spec (e.g. Orientation).
std::string Encode(const std::string& name, int width, int height, int channels, OIIO::TypeDesc type,
                   const void* pixels, int orientation = 0) {
  const std::string path = (ScratchDir() / name).string();
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, channels, type);
  if (orientation != 0) spec.attribute("Orientation", orientation);
  if (channels == 2 || channels == 4) spec.attribute("oiio:UnassociatedAlpha", 1);  // write samples as given
  if (name.ends_with(".jpg")) spec.attribute("CompressionQuality", 100);
  EXPECT_TRUE(out->open(path, spec)) << out->geterror();
  EXPECT_TRUE(out->write_image(type, pixels)) << out->geterror();
  out->close();
  return ReadFileBytes(path, "test").value();
}

std::span<const uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

std::vector<uint8_t> Gradient(int width, int height, int channels) {
  std::vector<uint8_t> p(static_cast<size_t>(width) * height * channels);
  for (size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>((i * 7 + i / 13) % 256);
  return p;
}

TEST(ImageDecode, PngRgbRoundTripsExactly) {
  const std::vector<uint8_t> rgb = Gradient(37, 21, 3);
  absl::StatusOr<Rgb8Image> image = DecodeImage(Bytes(Encode("a.png", 37, 21, 3, OIIO::TypeDesc::UINT8, rgb.data())));
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 37);
  EXPECT_EQ(image->height, 21);
  EXPECT_EQ(image->rgb, rgb);
  EXPECT_EQ(image->Pixel(5, 3)[1], rgb[(3 * 37 + 5) * 3 + 1]);
}

// Alpha is dropped, and the colour samples are the file's own (not premultiplied by alpha, which
// OpenImageIO would do by default): what pngjs hands tfjs.
TEST(ImageDecode, GreyIsReplicatedAndAlphaDropped) {
  const std::vector<uint8_t> grey = Gradient(9, 4, 1);
  absl::StatusOr<Rgb8Image> g = DecodeImage(Bytes(Encode("g.png", 9, 4, 1, OIIO::TypeDesc::UINT8, grey.data())));
  ASSERT_TRUE(g.ok()) << g.status();
  for (size_t i = 0; i < grey.size(); ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(g->rgb[i * 3 + c], grey[i]);
  }
  const std::vector<uint8_t> grey_alpha = Gradient(9, 4, 2);
  absl::StatusOr<Rgb8Image> ga = DecodeImage(Bytes(Encode("ga.png", 9, 4, 2, OIIO::TypeDesc::UINT8, grey_alpha.data())));
  ASSERT_TRUE(ga.ok()) << ga.status();
  for (size_t i = 0; i < 36; ++i) ASSERT_EQ(ga->rgb[i * 3 + 2], grey_alpha[i * 2]);
  const std::vector<uint8_t> rgba = Gradient(9, 4, 4);
  absl::StatusOr<Rgb8Image> a = DecodeImage(Bytes(Encode("a.png", 9, 4, 4, OIIO::TypeDesc::UINT8, rgba.data())));
  ASSERT_TRUE(a.ok()) << a.status();
  for (size_t i = 0; i < 36; ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a->rgb[i * 3 + c], rgba[i * 4 + c]);
  }
}

TEST(ImageDecode, SixteenBitSamplesScaleToEightBits) {
  const std::vector<uint16_t> rgb = {0, 65535, 257 * 128, 257 * 3, 257 * 200, 65535};
  absl::StatusOr<Rgb8Image> image = DecodeImage(Bytes(Encode("w.png", 2, 1, 3, OIIO::TypeDesc::UINT16, rgb.data())));
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->rgb, (std::vector<uint8_t>{0, 255, 128, 3, 200, 255}));
}

TEST(ImageDecode, JpegDecodesCloseToItsSource) {
  std::vector<uint8_t> rgb(64 * 48 * 3);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      uint8_t* p = &rgb[(y * 64 + x) * 3];
      p[0] = static_cast<uint8_t>(x * 4), p[1] = static_cast<uint8_t>(y * 5), p[2] = 128;
    }
  }
  absl::StatusOr<Rgb8Image> image = DecodeImage(Bytes(Encode("s.jpg", 64, 48, 3, OIIO::TypeDesc::UINT8, rgb.data())));
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_EQ(image->width, 64);
  ASSERT_EQ(image->height, 48);
  double error = 0;
  for (size_t i = 0; i < rgb.size(); ++i) error += std::abs(image->rgb[i] - rgb[i]);
  EXPECT_LT(error / rgb.size(), 3.0);
}

TEST(ImageDecode, ExifOrientationIsApplied) {
  // 32×16 stored, the left 8 columns red; Orientation 6 (the stored rows are the visual right
  // side: rotate 90° clockwise to view) → 16×32 upright, the top 8 rows red.
  std::vector<uint8_t> rgb(32 * 16 * 3, 0);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 8; ++x) rgb[(y * 32 + x) * 3] = 255;
  }
  absl::StatusOr<Rgb8Image> image =
      DecodeImage(Bytes(Encode("o.jpg", 32, 16, 3, OIIO::TypeDesc::UINT8, rgb.data(), /*orientation=*/6)));
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_EQ(image->width, 16);
  ASSERT_EQ(image->height, 32);
  EXPECT_GT(image->Pixel(8, 2)[0], 200);
  EXPECT_LT(image->Pixel(8, 28)[0], 40);
  EXPECT_LT(image->Pixel(8, 2)[1], 40);
}

void ExpectInvalid(std::span<const uint8_t> bytes, const std::string& reason, const ImageDecodeLimits& limits = {}) {
  const absl::Status s = DecodeImage(bytes, limits).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_THAT(s.message(), HasSubstr("image: "));
  EXPECT_THAT(s.message(), HasSubstr(reason));
}

TEST(ImageDecode, BadInputIsInvalidArgumentWithTheReason) {
  ExpectInvalid({}, "no bytes");
  ExpectInvalid(Bytes("GIF89a........"), "unsupported format: not a JPEG or PNG (first bytes 4749463839612e2e)");
  ExpectInvalid(Bytes(std::string("\x89PNG\r\n\x1a\n", 8) + "garbage"),
                "corrupt PNG: truncated at byte 8 (no IEND chunk)");
  ExpectInvalid(Bytes(std::string("\xff\xd8\xff\xe0", 4)), "corrupt JPEG");
  const std::vector<uint8_t> rgb = Gradient(40, 30, 3);
  const std::string png = Encode("t.png", 40, 30, 3, OIIO::TypeDesc::UINT8, rgb.data());
  ExpectInvalid(Bytes(png.substr(0, png.size() / 2)), "corrupt PNG: truncated: chunk 'IDAT' at byte ");
  // Whole chunks, damaged pixel data: libpng's own error.
  std::string damaged = png;
  damaged[damaged.find("IDAT") + 12] ^= 0x5a;
  ExpectInvalid(Bytes(damaged), "corrupt PNG: ");
  ExpectInvalid(Bytes(png), std::to_string(png.size()) + " bytes exceed the limit of 100 bytes", {.max_bytes = 100});
  ExpectInvalid(Bytes(png), "40×30 pixels exceed the limit of 32 per side", {.max_side = 32});
}

TEST(ImageDecode, DefaultLimitsAreTenMebibytesAndFourThousandNinetySixPerSide) {
  EXPECT_EQ(ImageDecodeLimits().max_bytes, 10u * 1024 * 1024);
  EXPECT_EQ(ImageDecodeLimits().max_side, 4096);
  std::string too_big(10 * 1024 * 1024 + 1, '\0');
  std::memcpy(too_big.data(), "\x89PNG\r\n\x1a\n", 8);
  ExpectInvalid(Bytes(too_big), "10485761 bytes exceed the limit of 10485760 bytes");
  // A valid 4097×1 PNG is refused from its header.
  const std::vector<uint8_t> wide(4097 * 3, 90);
  ExpectInvalid(Bytes(Encode("wide.png", 4097, 1, 3, OIIO::TypeDesc::UINT8, wide.data())),
                "4097×1 pixels exceed the limit of 4096 per side");
  const std::vector<uint8_t> ok(4096 * 3, 90);
  EXPECT_TRUE(DecodeImage(Bytes(Encode("ok.png", 4096, 1, 3, OIIO::TypeDesc::UINT8, ok.data()))).ok());
}

}  // namespace
}  // namespace gaia
