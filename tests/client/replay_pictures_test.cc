// The pictures of a replay: which frames the contact sheet and the GIF keep (with dropped
// frames), the sheet's grid, decoding payloads from memory, and the GIF file itself.
#include "client/replay_pictures.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "client/animated_gif.h"
#include "client/rgb8_image.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The bytes of `image` encoded as `name` (".jpg" or ".png") by OpenImageIO.
std::string Encode(const Rgb8Image& image, const std::string& name) {
  const std::filesystem::path path = ScratchDir() / name;
  EXPECT_TRUE(WritePngImage(path.string(), image).ok());  // the writer follows the extension
  return ReadBytes(path);
}

Rgb8Image Gradient(int width, int height) {
  Rgb8Image image = MakeRgb8Image(width, height, 0, 0, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.rgb[(y * width + x) * 3] = static_cast<uint8_t>(x * 255 / (width - 1));
      image.rgb[(y * width + x) * 3 + 1] = static_cast<uint8_t>(y * 255 / (height - 1));
    }
  }
  return image;
}

TEST(ClientPictures, ContactSheetPicksSixteenEvenlySpacedFrames) {
  ContactSheetFrames sheet(151);
  std::vector<uint64_t> kept;
  for (uint64_t s = 0; s < 151; ++s) {
    if (!sheet.Wants(s)) continue;
    kept.push_back(s);
    sheet.Add(s, MakeRgb8Image(8, 8, 0, 0, 0));
  }
  EXPECT_EQ(kept, (std::vector<uint64_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130,
                                         140, 150}));
  const Rgb8Image composed = sheet.Compose();
  EXPECT_EQ(composed.width, 4 * (8 + 4) + 4);
  EXPECT_EQ(composed.height, 4 * (8 + 4) + 4);
  EXPECT_EQ(composed.rgb[0], 255);                           // the white gutter
  EXPECT_EQ(composed.rgb[(4 * composed.width + 4) * 3], 0);  // the first tile
}

TEST(ClientPictures, ContactSheetToleratesDroppedFramesAndShortTracks) {
  ContactSheetFrames sheet(151);
  int tiles = 0;
  for (uint64_t s = 0; s < 151; s += 25) {  // most frames dropped
    if (sheet.Wants(s)) {
      sheet.Add(s, MakeRgb8Image(4, 4, 0, 0, 0));
      ++tiles;
    }
  }
  EXPECT_EQ(tiles, 7);  // each received frame fills the picks up to it: 0, 10–20, 30–50, ...
  ContactSheetFrames three(3);
  for (uint64_t s = 0; s < 3; ++s) {
    EXPECT_TRUE(three.Wants(s));
    three.Add(s, MakeRgb8Image(4, 2, 0, 0, 0));
  }
  const Rgb8Image composed = three.Compose();
  EXPECT_EQ(composed.width, 2 * (4 + 4) + 4);  // 2 columns, 2 rows for 3 tiles
  EXPECT_EQ(composed.height, 2 * (2 + 4) + 4);
}

TEST(ClientPictures, GifKeepsEveryFrameOrOnePerWindowOfLongTracks) {
  GifFrames short_track(150);
  for (uint64_t s = 0; s < 150; ++s) {
    ASSERT_TRUE(short_track.Wants(s));
    short_track.Add(s, MakeRgb8Image(2, 2, 0, 0, 0));
  }
  EXPECT_EQ(short_track.frames().size(), 150u);
  EXPECT_DOUBLE_EQ(short_track.FrameRate(25), 25);

  GifFrames long_track(1200);  // stride 3
  for (uint64_t s = 0; s < 1200; ++s) {
    if (s % 3 == 0 && s % 2 == 0) continue;  // a drop at some window starts
    if (long_track.Wants(s)) long_track.Add(s, MakeRgb8Image(2, 2, 0, 0, 0));
  }
  EXPECT_EQ(long_track.frames().size(), 400u);
  EXPECT_LE(long_track.frames().size(), static_cast<size_t>(kMaxGifFrames));
  EXPECT_DOUBLE_EQ(long_track.FrameRate(30), 10);
}

TEST(ClientPictures, DecodesJpegAndPngPayloadsAndScalesThemDown) {
  const Rgb8Image source = Gradient(320, 200);
  for (const char* name : {"frame.jpg", "frame.png"}) {
    SCOPED_TRACE(name);
    absl::StatusOr<Rgb8Image> decoded = DecodeImage(Encode(source, name), name);
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    EXPECT_EQ(decoded->width, 320);
    EXPECT_EQ(decoded->height, 200);
    EXPECT_NEAR(decoded->rgb[(100 * 320 + 319) * 3], 255, 6);
    const Rgb8Image thumb = FitWithin(*decoded, 160);
    EXPECT_EQ(thumb.width, 160);
    EXPECT_EQ(thumb.height, 100);
    EXPECT_NEAR(thumb.rgb[(50 * 160 + 80) * 3], 128, 8);
  }
  EXPECT_EQ(FitWithin(source, 512).width, 320);  // never scaled up
  EXPECT_FALSE(DecodeImage("not an image", "frame.jpg").ok());
}

TEST(ClientPictures, WritesAnAnimatedGifWithOneSubimagePerFrame) {
  const std::string path = (ScratchDir() / "replay.gif").string();
  std::vector<Rgb8Image> frames;
  for (int i = 0; i < 5; ++i) {
    frames.push_back(MakeRgb8Image(48, 32, static_cast<uint8_t>(i * 60), 0, 0));
  }
  ASSERT_TRUE(WriteAnimatedGif(path, frames, 25).ok());
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 48);
  EXPECT_EQ(in->spec().height, 32);
  int subimages = 0;
  while (in->seek_subimage(subimages, 0)) ++subimages;
  EXPECT_EQ(subimages, 5);
  // GIF's graphic control extension: the delay of 1/25 s is 4 centiseconds.
  const std::string bytes = ReadBytes(path);
  const size_t control = bytes.find("\x21\xF9\x04");
  ASSERT_NE(control, std::string::npos);
  EXPECT_EQ(static_cast<uint8_t>(bytes[control + 4]), 4);

  frames.push_back(MakeRgb8Image(10, 10, 0, 0, 0));
  EXPECT_FALSE(WriteAnimatedGif(path, frames, 25).ok());
  EXPECT_FALSE(WriteAnimatedGif(path, {}, 25).ok());
}

}  // namespace
}  // namespace gaia::client
