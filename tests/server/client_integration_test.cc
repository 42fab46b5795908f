// The real gaia-client against the real gaia-server on loopback: the command forms scripts
// depend on (create-identity prints the id; replay writes DIR/000000.jpg … and a stats line;
// gaussians-f16 writes static.bin + per-frame buffers that decode; a contact sheet and a GIF).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "core/encode/gaussian_buffer.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"
#include "tests/uv/uv_test_support.h"
#include "tools/image_io.h"

namespace gaia {
namespace GAIA_TEST_FILE {

CommandResult RunClient(const std::string& args) { return RunCommand(GAIA_CLIENT_BINARY, args, false); }

TEST(ClientIntegration, CreateIdentityPrintsTheContentAddress) {
  auto server = ServerProcess::Start({"--uv-resolution", "64"});
  ASSERT_NE(server, nullptr);
  const std::string s = "--server " + server->address();
  const CommandResult a = RunClient(s + " create-identity --seed 5 --shape 0.5,0.25");
  const CommandResult b = RunClient(s + " create-identity --seed 5 --shape 0.5,0.25,0");
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_TRUE(std::regex_match(a.output, std::regex("[0-9a-f]{64}\n"))) << a.output;
  EXPECT_EQ(a.output, b.output);
  EXPECT_NE(RunClient(s + " create-identity --seed 6").output, a.output);
}

TEST(ClientIntegration, ReplayWritesNumberedFramesPicturesAndStats) {
  auto server = ServerProcess::Start({"--uv-resolution", "64"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string s = "--server " + server->address();
  ASSERT_EQ(RunClient("make-demo-track " + (dir / "track.npz").string() + " --seconds 1").exit_code, 0);
  const CommandResult r = RunClient(s + " replay " + (dir / "track.npz").string() + " --out " + (dir / "frames").string() +
                                    " --resolution 96 --fps 0 --policy lossless --contact-sheet " +
                                    (dir / "sheet.png").string() + " --gif " + (dir / "replay.gif").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("stats frames=(\\d+) sent=(\\d+) dropped=(\\d+) fps=")))
      << r.output;
  EXPECT_EQ(m[1], "25");
  EXPECT_EQ(m[2], "25");
  EXPECT_EQ(m[3], "0");
  for (int i : {0, 24}) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.jpg", i);
    auto image = ReadImage((dir / "frames" / name).string());
    ASSERT_TRUE(image.ok()) << name;
    EXPECT_EQ(image->width, 96);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "000025.jpg"));
  EXPECT_TRUE(ReadImage((dir / "sheet.png").string()).ok());
  EXPECT_GT(std::filesystem::file_size(dir / "replay.gif"), 1000u);
}

TEST(ClientIntegration, GaussianReplayWritesDecodableBuffers) {
  auto server = ServerProcess::Start({"--uv-resolution", "64"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string s = "--server " + server->address();
  ASSERT_EQ(RunClient("make-demo-track " + (dir / "track.npz").string() + " --seconds 0.4").exit_code, 0);
  const CommandResult r = RunClient(s + " replay " + (dir / "track.npz").string() + " --seed 2 --out " +
                                    (dir / "g").string() + " --format gaussians-f16 --fps 0 --policy lossless");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto part = DecodeGaussianStatic(ReadBytes(dir / "g" / "static.bin"));
  ASSERT_TRUE(part.ok()) << part.status();
  auto seq = ApplyGaussianDynamic(ReadBytes(dir / "g" / "000003.bin"), part->dynamic_index, part->cloud);
  ASSERT_TRUE(seq.ok()) << seq.status();
  EXPECT_EQ(*seq, 3u);
  EXPECT_TRUE(ValidateGaussianCloud(part->cloud).ok());
}

// replay --format rig --render-local: the client animates and draws each frame itself, and its
// pictures are the server's PNGs of the same track within 45 dB PSNR (the 8-bit change of the
// expression's colour is all that differs); the local rate is reported.
TEST(ClientIntegration, RigReplayRendersLocallyWhatTheServerDraws) {
  auto server = ServerProcess::Start({"--uv-resolution", "64"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string s = "--server " + server->address();
  const std::string track = (dir / "track.npz").string();
  ASSERT_EQ(RunClient("make-demo-track " + track + " --seconds 0.4").exit_code, 0);
  const std::string common = " --seed 4 --resolution 96 --fps 0 --policy lossless --out ";
  const CommandResult local = RunClient(s + " replay " + track + common + (dir / "local").string() +
                                        " --format rig --render-local --contact-sheet " + (dir / "sheet.png").string());
  ASSERT_EQ(local.exit_code, 0) << local.output;
  EXPECT_THAT(local.output, ::testing::ContainsRegex("local: 10 frames, animate [0-9.]+ ms, render [0-9.]+ ms"));
  const CommandResult served = RunClient(s + " replay " + track + common + (dir / "server").string() + " --format png");
  ASSERT_EQ(served.exit_code, 0) << served.output;
  for (const char* name : {"000000.png", "000006.png"}) {
    SCOPED_TRACE(name);
    auto a = ReadImage((dir / "local" / name).string());
    auto b = ReadImage((dir / "server" / name).string());
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->rgb.size(), b->rgb.size());
    double sum = 0;
    for (size_t i = 0; i < a->rgb.size(); ++i) sum += std::pow(a->rgb[i] - b->rgb[i], 2);
    EXPECT_GE(10 * std::log10(a->rgb.size() / std::max(sum, 1e-12)), 45.0);
  }
  EXPECT_TRUE(ReadImage((dir / "sheet.png").string()).ok());
}

TEST(ClientIntegration, BadFlagsAndUnreachableServersFailClearly) {
  const CommandResult bad = RunClient("replay /nonexistent.npz --policy sometimes");
  EXPECT_EQ(bad.exit_code, 2);
  const CommandResult down = RunClient("--server 127.0.0.1:1 create-identity --seed 1");
  EXPECT_NE(down.exit_code, 0);
}

}  // namespace
}  // namespace gaia
