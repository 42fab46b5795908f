// File: neural_tool_test.cc
//
// `--generator neural --weights FILE` end to end with random weights (the images are noise):
// gaia-tool random-weights / render / export-ply, gaia-server with a neural model (identities,
// a replayed stream through the expression branch, ids that depend on the weight file), and
// the flag and weight-file errors.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

std::string RandomWeights(const std::filesystem::path& dir, const std::string& name, const std::string& args) {
  const std::string path = (dir / name).string();
  const CommandResult r = RunTool("random-weights --uv-resolution 32 " + args + " --out " + path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return path;
}

TEST(NeuralTool, RendersAndExportsWithRandomWeights) {
  const auto dir = ScratchDir();
  for (const std::string mode : {"none", "full", "fork"}) {
    const std::string w = RandomWeights(dir, mode + ".safetensors", "--expression " + mode);
    const std::string png = (dir / (mode + ".png")).string();
    const CommandResult r = RunTool("render --generator neural --weights " + w + " --uv-resolution 32 --resolution 64 --out " + png);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GT(std::filesystem::file_size(png), 100u);
    const std::string ply = (dir / (mode + ".ply")).string();
    ASSERT_EQ(RunTool("export-ply --generator neural --weights " + w + " --uv-resolution 32 --seed 3 --out " + ply).exit_code, 0);
    EXPECT_GT(std::filesystem::file_size(ply), 1000u);
  }
}

// AGORA's layout through the tool: the golden DGGHEAD state_dict (T=32) converted with
// --layout agora; gaia-tool builds D(β) from --head-model's own UV bindings and β.
TEST(NeuralTool, RendersAgoraWeightsWithTheHeadsUvDisplacement) {
  const auto dir = ScratchDir();
  const CommandResult golden =
      RunCommand(std::string("OMP_NUM_THREADS=2 ") + GAIA_PYTHON,
                 std::string(GAIA_SOURCE_DIR) + "/tests/reference/stylegan2_golden.py agora --out " + dir.string());
  ASSERT_EQ(golden.exit_code, 0) << golden.output;
  const std::string w = (dir / "agora.safetensors").string();
  const CommandResult convert = RunCommand(GAIA_PYTHON, std::string(GAIA_SOURCE_DIR) + "/tools/convert_stylegan_checkpoint.py " +
                                                            (dir / "agora.pt").string() + " " + w + " --layout agora");
  ASSERT_EQ(convert.exit_code, 0) << convert.output;
  const std::string params = (dir / "params.json").string();
  std::ofstream(params) << R"({"shape": [0.8, -0.5, 0.3], "expr": [0.5, -0.2], "jaw_pose": [0.1, 0, 0]})";
  const std::string png = (dir / "agora.png").string();
  const CommandResult r = RunTool("render --head-model procedural --generator neural --weights " + w +
                                  " --uv-resolution 32 --resolution 64 --seed 3 --params " + params + " --out " + png);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(png), 100u);
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// oneDNN threads with OpenMP: the same identity from 1 and 2 OpenMP threads is bit-identical.
TEST(NeuralTool, IdentityIsBitIdenticalOverThreadCounts) {
  const auto dir = ScratchDir();
  const std::string w = RandomWeights(dir, "w.safetensors", "--expression fork");
  std::string ply[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const std::string out = (dir / absl::StrCat("t", threads, ".ply")).string();
    const CommandResult r = RunCommand(absl::StrCat("OMP_NUM_THREADS=", threads, " ", GAIA_TOOL_BINARY),
                                       "export-ply --generator neural --weights " + w + " --uv-resolution 32 --seed 9 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ply[threads - 1] = FileBytes(out);
  }
  EXPECT_FALSE(ply[0].empty());
  EXPECT_EQ(ply[0], ply[1]);
}

TEST(NeuralTool, RejectsBadFlagsAndWeightFiles) {
  const auto dir = ScratchDir();
  const std::string w = RandomWeights(dir, "w.safetensors", "");
  const std::string out = " --out " + (dir / "x.png").string();
  auto error = [&](const std::string& args) {
    const CommandResult r = RunTool("render " + args + out);
    EXPECT_NE(r.exit_code, 0) << args;
    return r.output;
  };
  EXPECT_NE(error("--generator neural").find("--weights: the neural generator needs a weight file"), std::string::npos);
  EXPECT_NE(error("--generator gan --weights " + w).find("--generator: 'gan', must be procedural or neural"), std::string::npos);
  EXPECT_NE(error("--weights " + w).find("--weights: the procedural generator takes no weights"), std::string::npos);
  EXPECT_NE(error("--generator neural --weights " + w + " --uv-resolution 64").find("--uv-resolution: 64, but the weights write 32² maps"),
            std::string::npos);
  const std::string bad = (dir / "bad.safetensors").string();
  std::ofstream(bad) << "not a safetensors file";
  const std::string e = error("--generator neural --weights " + bad + " --uv-resolution 32");
  EXPECT_NE(e.find("safetensors: header length"), std::string::npos) << e;
  EXPECT_NE(e.find(bad), std::string::npos) << e;
  EXPECT_NE(RunTool("random-weights --expression half --out " + (dir / "y").string()).output.find("--expression: 'half'"),
            std::string::npos);
}

TEST(NeuralServer, ServesNeuralIdentitiesWithIdsFromTheWeightFile) {
  const auto dir = ScratchDir();
  const std::string w0 = RandomWeights(dir, "w0.safetensors", "--expression fork --seed 0");
  const std::string w1 = RandomWeights(dir, "w1.safetensors", "--expression fork --seed 1");
  std::string ids[2];
  for (int i = 0; i < 2; ++i) {
    auto server = ServerProcess::Start({"--uv-resolution", "32", "--generator", "neural", "--weights", i == 0 ? w0 : w1});
    ASSERT_NE(server, nullptr);
    const std::string s = "--server " + server->address();
    const CommandResult info = RunCommand(GAIA_CLIENT_BINARY, s + " info", false);
    EXPECT_NE(info.output.find("generators: neural"), std::string::npos) << info.output;
    const CommandResult id = RunCommand(GAIA_CLIENT_BINARY, s + " create-identity --seed 5", false);
    ASSERT_EQ(id.exit_code, 0) << id.output;
    EXPECT_TRUE(std::regex_match(id.output, std::regex("[0-9a-f]{64}\n"))) << id.output;
    ids[i] = id.output;
    if (i == 0) {
      ASSERT_EQ(RunCommand(GAIA_CLIENT_BINARY, "make-demo-track " + (dir / "track.npz").string() + " --seconds 1", false).exit_code, 0);
      const CommandResult replay = RunCommand(GAIA_CLIENT_BINARY, s + " replay " + (dir / "track.npz").string() + " --out " +
                                                                     (dir / "frames").string() + " --seed 5 --resolution 64 --fps 0 --policy lossless", false);
      ASSERT_EQ(replay.exit_code, 0) << replay.output;
      EXPECT_NE(replay.output.find("stats frames=25 sent=25 dropped=0"), std::string::npos) << replay.output;
      EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "000000.jpg"));
    }
  }
  EXPECT_NE(ids[0], ids[1]);  // same spec, different weights: different ids
  const CommandResult r = RunCommand(GAIA_SERVER_BINARY, "--port 0 --generator neural --uv-resolution 32");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--weights: the neural generator needs a weight file"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gaia
