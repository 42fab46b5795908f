// Runs the real gaia-tool binary: `render` draws a procedural avatar (a head, not the background:
// skin in the middle, more opaque pixels than background), the same seed gives the same PNG and
// another seed another; `export-ply` writes a standard 3DGS .ply that our reader accepts as a
// valid degree-1 cloud; `avatar-sheet` writes the grid; bad flags
// exit 2 naming the flag.
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/ply.h"
#include "core/render/gaussian_cloud.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tools/image_io.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AvatarCommands, RenderDrawsAHeadDeterministically) {
  const auto dir = ScratchDir();
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string(), c = (dir / "c.png").string();
  for (const auto& [out, seed] : {std::pair{a, 5}, {b, 5}, {c, 6}}) {
    const CommandResult r = RunTool("render --seed " + std::to_string(seed) +
                                    " --resolution 128 --uv-resolution 128 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  EXPECT_NE(ReadFile(a), ReadFile(c));
  auto image = ReadImage(a);
  ASSERT_TRUE(image.ok());
  ASSERT_EQ(image->width, 128);
  int covered = 0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) covered += (PixelAt(*image, x, y) - Vec3f::Ones()).norm() > 0.05f;
  }
  EXPECT_GT(covered, 128 * 128 / 5);
  const Vec3f centre = PixelAt(*image, 64, 64);
  EXPECT_GT(centre.x(), centre.z()) << "skin is warmer than the white background";
}

TEST(AvatarCommands, ExportPlyWritesTheAvatarAsStandard3dgs) {
  const auto dir = ScratchDir();
  const std::string params = (dir / "p.json").string(), ply = (dir / "avatar.ply").string();
  std::ofstream(params) << R"({"expr":[0,1.0],"jaw_pose":[0.2,0,0],"rotation":[0,0.3,0]})";
  const CommandResult r = RunTool("export-ply --head-model procedural --seed 3 --uv-resolution 64 --params " +
                                  params + " --out " + ply);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto cloud = ReadGaussianPly(ply);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->sh_degree, 1);
  EXPECT_GT(cloud->size(), 3000);
  EXPECT_TRUE(ValidateGaussianCloud(*cloud).ok());
}

TEST(AvatarCommands, AvatarSheetWritesTheGrid) {
  const auto dir = ScratchDir();
  const std::string out = (dir / "grid.png").string();
  const CommandResult r = RunTool("avatar-sheet --kind grid --resolution 48 --uv-resolution 64 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto image = ReadImage(out);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width, 4 * 48);
  EXPECT_EQ(image->height, 8 * 48);  // 8 identities
}

TEST(AvatarCommands, BadFlagsExitTwoNamingTheFlag) {
  const auto dir = ScratchDir();
  const std::string out = " --out " + (dir / "x.png").string();
  for (const auto& [args, flag] : {std::pair<std::string, std::string>{"render --resolution 5" + out, "--resolution"},
                                   {"render --uv-resolution 2" + out, "--uv-resolution"},
                                   {"render --yaw nan" + out, "--yaw"},
                                   {"render --radius 0" + out, "--radius"},
                                   {"render --background 1,2" + out, "--background"},
                                   {"render --head-model /nonexistent.npz" + out, "/nonexistent.npz"},
                                   {"render --params /nonexistent.json" + out, "/nonexistent.json"},
                                   {"avatar-sheet --kind mosaic" + out, "--kind"},
                                   {"render", "--out"}}) {
    const CommandResult r = RunTool(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(flag)) << args;
  }
}

}  // namespace
}  // namespace gaia
