// `gaia-client track FRAMES_DIR --out TRACK.npz` (client/track_command.cc, core/photo/photo_track.h)
// on a rendered sequence: one identity opening and closing its jaw while the camera orbits from
// −15° to +15° yaw, one frame without a face among them. The written track replays (the replay
// reader reads it), follows the commanded jaw (issue 17's target: Pearson r ≥ 0.9) and the turn
// (the head's yaw as its camera saw it, against the orbit's), and holds the frame before where
// there was no face. Bad folders and flags name the problem.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/track_file.h"
#include "core/encode/image_encoder.h"
#include "core/io/file_bytes.h"
#include "core/photo/view_angles.h"
#include "core/render/camera.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/correlation.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

void WriteGreyPng(const fs::path& path) {
  const std::vector<float> grey(256 * 256 * 3, 0.5f);
  std::string png;
  ASSERT_TRUE(ImageEncoder().Encode(grey.data(), 256, 256, {.format = ImageFormat::kPng}, png).ok());
  ASSERT_TRUE(WriteFileAtomically(path.string(), png, "png").ok());
}

CommandResult Track(const std::string& args) { return RunCommand(GAIA_CLIENT_BINARY, "track " + args); }

constexpr int kFrames = 13;
constexpr int kNoFace = 6;  // frame_6.png is grey

TEST(TrackCommand, FollowsTheJawAndTheTurnOfARenderedSequenceAndHoldsAFrameWithoutAFace) {
  std::vector<double> jaw_cmd(kFrames), yaw_cmd(kFrames);
  nlohmann::json set = nlohmann::json::array();
  for (int f = 0; f < kFrames; ++f) {
    jaw_cmd[f] = 0.3 * std::sin(M_PI * f / (kFrames - 1));
    yaw_cmd[f] = (-15.0 + 30.0 * f / (kFrames - 1)) * kDeg;
    if (f == kNoFace) continue;
    set.push_back({{"name", absl::StrCat("frame_", f)}, {"seed", 100}, {"yaw", yaw_cmd[f]},
                   {"params", {{"jaw_pose", {jaw_cmd[f], 0, 0}}}}});
  }
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "set.json") << set.dump();
  const fs::path frames = dir / "frames";
  const CommandResult tool = RunCommand(GAIA_TOOL_BINARY, absl::StrCat("render-set ", (dir / "set.json").string(), " --out ", frames.string()));
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  WriteGreyPng(frames / absl::StrCat("frame_", kNoFace, ".png"));
  // Names are unpadded: natural order puts frame_10 after frame_9, not after frame_1.
  const CommandResult track = Track(absl::StrCat(frames.string(), " --out ", (dir / "track.npz").string()));
  ASSERT_EQ(track.exit_code, 0) << track.output;
  EXPECT_NE(track.output.find("frame_6.png: no face found"), std::string::npos) << track.output;
  EXPECT_NE(track.output.find("tracked 13 images (1 without a usable face"), std::string::npos) << track.output;

  const FlameTrack got = client::ReadFlameTrack((dir / "track.npz").string()).value();
  ASSERT_EQ(got.num_frames(), kFrames);
  EXPECT_EQ(got.shape.size(), 14u);
  EXPECT_TRUE(got.has_eyelids);
  const FlameParams& held = got.frames[kNoFace];
  const FlameParams& before = got.frames[kNoFace - 1];
  EXPECT_EQ(held.expr, before.expr);
  EXPECT_EQ(held.jaw_pose, before.jaw_pose);
  EXPECT_EQ(held.rotation, before.rotation);
  EXPECT_EQ(held.translation, before.translation);

  const Mat3d front = OrbitCamera({}, 1, 1).rotation();
  std::vector<double> jaw_fit, yaw_fit, jaw_want, yaw_want;
  double yaw_error = 0;
  for (int f = 0; f < kFrames; ++f) {
    if (f == kNoFace) continue;
    const FlameParams& p = got.frames[f];
    const Vec3d omega(p.rotation[0], p.rotation[1], p.rotation[2]);
    const Mat3d r = omega.norm() > 0 ? Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix() : Mat3d::Identity();
    const double yaw = ViewAnglesOf(front * r).yaw;  // where the camera sat around the head
    jaw_fit.push_back(p.jaw_pose[0]);
    yaw_fit.push_back(yaw);
    jaw_want.push_back(jaw_cmd[f]);
    yaw_want.push_back(yaw_cmd[f]);
    yaw_error += std::abs(yaw - yaw_cmd[f]) / (kFrames - 1);
    std::printf("frame %2d jaw %.3f (commanded %.3f) yaw %6.2f° (commanded %6.2f°) translation %.3f %.3f %.3f\n", f,
                p.jaw_pose[0], jaw_cmd[f], yaw / kDeg, yaw_cmd[f] / kDeg, p.translation[0], p.translation[1],
                p.translation[2]);
  }
  const double r_jaw = Pearson(jaw_fit, jaw_want), r_yaw = Pearson(yaw_fit, yaw_want);
  std::printf("Pearson r: jaw %.3f, yaw %.3f; yaw MAE %.2f°\n", r_jaw, r_yaw, yaw_error / kDeg);
  EXPECT_GE(r_jaw, 0.9);
  EXPECT_GE(r_yaw, 0.95);
  EXPECT_LT(yaw_error, 6 * kDeg);
}

TEST(TrackCommand, BadFoldersAndFlagsNameTheProblem) {
  const fs::path dir = ScratchDir();
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "faceless");
  WriteGreyPng(dir / "faceless" / "grey.png");
  std::ofstream(dir / "faceless" / "broken.jpg") << "not a jpeg";
  std::ofstream(dir / "faceless" / "notes.txt") << "ignored";
  const std::string out = " --out " + (dir / "t.npz").string();
  const struct {
    std::string args;
    int exit_code;
    std::string message;
  } cases[] = {
      {(dir / "faceless").string(), 2, "--out"},
      {(dir / "faceless").string() + " --out t.json", 2, "--out must be a .npz path"},
      {"--out t.npz", 2, "expected one FRAMES_DIR"},
      {(dir / "missing").string() + out, 1, "FRAMES_DIR: '" + (dir / "missing").string() + "' is not a folder"},
      {(dir / "empty").string() + out, 1, "FRAMES_DIR: no .png, .jpg or .jpeg image in"},
      {(dir / "faceless").string() + out, 1, "FRAMES_DIR: no face found in any of the 2 images"},
      {(dir / "faceless").string() + out + " --face-models " + (dir / "empty").string(), 1, "--face-models"},
      {(dir / "faceless").string() + out + " --head-model nothing.npz", 1, "--head-model"},
  };
  for (const auto& c : cases) {
    const CommandResult r = Track(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  const CommandResult faceless = Track((dir / "faceless").string() + out);
  EXPECT_NE(faceless.output.find("broken.jpg: image:"), std::string::npos) << faceless.output;
  EXPECT_FALSE(fs::exists(dir / "t.npz")) << "nothing is written without a face";
}

}  // namespace GAIA_TEST_FILE
}  // namespace gaia
