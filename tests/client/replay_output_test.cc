// Where replay frames go: DIR/000000.jpg ... by sequence, DIR/static.bin and DIR/000000.bin for
// Gaussian streams (checked with the gaussian_buffer decoders), and the contact sheet and GIF.
#include "client/replay_output.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <cstring>
#include <iterator>

#include "client/rgb8_image.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/zstd_frames.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"
#include "tests/avatar/avatar_test_support.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

GaussianCloud SmallCloud() {
  GaussianCloud cloud(3, /*degree=*/0);
  for (int i = 0; i < 3; ++i) {
    cloud.SetPosition(i, {0.1f * i, 0, 0});
    cloud.SetScale(i, {0.01f, 0.01f, 0.01f});
    cloud.SetRotation(i, {1, 0, 0, 0});
    cloud.opacities[i] = 0.5f;
  }
  return cloud;
}

TEST(ClientReplayOutput, WritesGaussianPayloadsAfterCheckingThem) {
  const std::filesystem::path dir = ScratchDir();
  ReplayOutput output({gaia::v1::GAUSSIANS_F16, dir.string(), "", "", 10});
  const GaussianCloud cloud = SmallCloud();
  const std::vector<int> dynamic_index = {1};
  const std::string static_part = EncodeGaussianStatic(cloud, dynamic_index, GaussianDType::kF16);
  const std::string frame3 = EncodeGaussianDynamic(cloud, dynamic_index, 3, GaussianDType::kF16);

  EXPECT_THAT(std::string(output.OnFrame(3, frame3).message()),
              HasSubstr("frame 3: arrived before the gaussian_static part"));
  ASSERT_TRUE(output.OnGaussianStatic(static_part).ok());
  ASSERT_TRUE(output.OnFrame(3, frame3).ok());
  EXPECT_EQ(ReadBytes(dir / "static.bin"), static_part);
  EXPECT_EQ(ReadBytes(dir / "000003.bin"), frame3);

  EXPECT_THAT(std::string(output.OnFrame(4, frame3).message()),
              HasSubstr("frame 4: its Gaussian buffer carries sequence 3"));
  EXPECT_THAT(std::string(output.OnFrame(5, "GAIAGD01 truncated").message()), HasSubstr("frame 5"));
  EXPECT_THAT(std::string(output.OnGaussianStatic("junk").message()), HasSubstr("gaussian_static"));
  EXPECT_TRUE(output.WritePictures(25).ok());  // none asked for
}

TEST(ClientReplayOutput, WritesImageFramesBySequenceAndThePictures) {
  const std::filesystem::path dir = ScratchDir();
  const std::filesystem::path frames = dir / "frames";
  std::filesystem::create_directories(frames);
  ASSERT_TRUE(WritePngImage((dir / "red.png").string(), MakeRgb8Image(64, 64, 255, 0, 0)).ok());
  const std::string png = ReadBytes(dir / "red.png");
  const std::string sheet = (dir / "sheet.png").string();
  const std::string gif = (dir / "replay.gif").string();
  ReplayOutput output({gaia::v1::PNG, frames.string(), sheet, gif, 4});
  for (uint64_t s : {0, 1, 3}) ASSERT_TRUE(output.OnFrame(s, png).ok());
  EXPECT_EQ(ReadBytes(frames / "000001.png"), png);
  EXPECT_TRUE(std::filesystem::exists(frames / "000003.png"));
  EXPECT_FALSE(std::filesystem::exists(frames / "000002.png"));
  ASSERT_TRUE(output.WritePictures(25).ok());

  std::unique_ptr<OIIO::ImageInput> sheet_in = OIIO::ImageInput::open(sheet);
  ASSERT_TRUE(sheet_in);
  EXPECT_EQ(sheet_in->spec().width, 2 * (64 + 4) + 4);  // 3 tiles: 2×2 grid
  std::unique_ptr<OIIO::ImageInput> gif_in = OIIO::ImageInput::open(gif);
  ASSERT_TRUE(gif_in);
  int subimages = 0;
  while (gif_in->seek_subimage(subimages, 0)) ++subimages;
  EXPECT_EQ(subimages, 3);

  ReplayOutput fresh({gaia::v1::PNG, "", sheet, "", 4});
  EXPECT_THAT(std::string(fresh.OnFrame(0, "not a png").message()), HasSubstr("frame 0"));
}

// --render-local: a RIG frame becomes DIR/000000.png drawn here; a frame whose values make no
// valid Gaussians (a ln-scale step of 1e30) is refused naming the frame, and nothing is drawn.
TEST(ClientReplayOutput, RendersRigFramesLocallyAndRefusesInvalidGaussians) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 16, 3);
  const AvatarRig& rig = *p.rig;
  const int e = 4;
  const std::string part = EncodeRigStatic({.head = rig.head.get(),
                                            .beta = p.identity->generated->beta,
                                            .rig = &rig,
                                            .lifted = &p.identity->lifted,
                                            .dynamic_index = rig.expression_gaussians,
                                            .expr_dim = e,
                                            .camera = OrbitCamera({}, 40, 32)});
  std::string frame;
  RigFrameEncoder().Encode(FlameParams{}, e, p.identity->lifted, p.identity->lifted,
                           {rig.bindings->resolution, rig.bindings->texel, rig.expression_gaussians}, 0, frame);
  const std::filesystem::path dir = ScratchDir();
  ReplayOutput output({gaia::v1::RIG, dir.string(), "", "", 2, /*render_local=*/true});
  ASSERT_TRUE(output.OnGaussianStatic(part).ok());
  ASSERT_TRUE(output.OnFrame(0, frame).ok());
  absl::StatusOr<Rgb8Image> image = DecodeImage(ReadBytes(dir / "000000.png"), "frame.png");
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 40);
  EXPECT_EQ(image->height, 32);
  EXPECT_THAT(output.LocalStatsLine(), HasSubstr("local: 1 frames"));

  // Channel 3 (ln s_x) coded with a step of 1e30 and zero code 1; the plane's residuals (all 4,
  // zigzag for +2) give codes above 1, so ln s_x gets changes of 1e30 and more: s_x = ∞.
  std::string bad = frame;
  const size_t steps = 32 + 4 * (e + 20);
  const float huge = 1e30f;
  std::memcpy(bad.data() + steps + 4 * 3, &huge, 4);
  bad[steps + 92 + 3] = 1;
  const uint32_t d = static_cast<uint32_t>(rig.expression_gaussians.size());
  std::memcpy(bad.data() + steps + 115, &d, 4);
  const std::string body(d, '\x04');
  bad.resize(steps + 119);
  std::string packed;
  AppendCompressedAtLevel(reinterpret_cast<const uint8_t*>(body.data()), body.size(), 1, packed);
  bad += packed;
  bad[24] = 1;  // sequence 1
  const absl::Status refused = output.OnFrame(1, bad);
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << refused;
  EXPECT_THAT(refused.message(), HasSubstr("frame 1: gaussian cloud: scales"));
  EXPECT_FALSE(std::filesystem::exists(dir / "000001.png"));
}

TEST(ClientReplayOutput, PicturesNeedAFrame) {
  const std::filesystem::path dir = ScratchDir();
  ReplayOutput output({gaia::v1::JPEG, "", (dir / "s.png").string(), "", 5});
  EXPECT_EQ(output.WritePictures(25).message(), "--contact-sheet: no frame arrived to show");
}

}  // namespace
}  // namespace gaia::client
