// Tracking on a rendered sequence (issue 17's target: the track vs the commanded jaw and eyelids,
// Pearson r ≥ 0.9): `gaia-tool render-set` renders one identity opening and closing the jaw, then
// closing and opening the eyes; PhotoTracker (what `gaia-client track` runs) fits each frame:
// face-api's landmarks with FitLandmarks (first frame) and FitLandmarksNext (the rest, temporal
// smoothing), each eyelid pulled toward the closure its pixels show (eye_aperture.h). The fitted
// jaw opening and mean eyelid closure are correlated with the commanded ones.
//
// Measured (2026-12-24, seed 100): jaw r 0.993, eyelids r 0.988, the aperture against the
// commanded closure over the blink 0.999. Without the aperture the eyelids' r was −0.70 (−0.77 on
// generator v3): face-api's eye opening shrinks by only 5 % at 0.9 closure, and the fit explained
// that little with ψ. The same sequence on other identities: seeds 110, 112, 113 eyelids r 0.921,
// 0.890, 0.992 (112's open eyes are narrow: its aperture follows the closure with r 0.79).
// Generator v6 (2026-12-25: shut lids that cover the eye, shut_lids.h; kClosedApertureShare
// 0.35 → 0.12): jaw r 0.991, eyelids r 0.984, aperture 0.984 (v5's lids read 0.127 of the eye's
// width at 0.49 closure and the same at 0.89: r 0.894).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/face/face_analysis.h"
#include "core/head/procedural_head.h"
#include "core/io/file_bytes.h"
#include "core/io/image_decode.h"
#include "core/photo/eye_aperture.h"
#include "core/photo/landmark_fit.h"
#include "core/photo/photo_fit.h"
#include "core/photo/photo_track.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/correlation.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

TEST(LandmarkTrackRender, FollowsTheCommandedJawAndEyelids) {
  constexpr int kFrames = 24;
  std::vector<double> jaw_cmd, lid_cmd;
  nlohmann::json set = nlohmann::json::array();
  for (int f = 0; f < kFrames; ++f) {
    const double phase = std::sin(M_PI * (f % 12) / 11.0);  // 0 → 1 → 0 over each half
    const double jaw = f < 12 ? 0.3 * phase : 0.0, lid = f < 12 ? 0.0 : 0.9 * phase;
    jaw_cmd.push_back(jaw);
    lid_cmd.push_back(lid);
    set.push_back({{"name", absl::StrCat("f", f)}, {"seed", 100}, {"yaw", 0.1},
                   {"params", {{"jaw_pose", {jaw, 0, 0}}, {"eyelids", {lid, lid}}}}});
  }
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "set.json") << set.dump();
  const CommandResult tool =
      RunCommand(GAIA_TOOL_BINARY, absl::StrCat("render-set ", (dir / "set.json").string(), " --out ", (dir / "out").string()));
  ASSERT_EQ(tool.exit_code, 0) << tool.output;

  const FaceModels models = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value();
  PhotoTracker tracker(models, ProceduralHead());
  std::vector<double> jaw_fit, lid_fit, aperture;
  std::vector<double> open_detected, open_fitted;  // right eye's opening |p37 − p41|, both sides
  for (int f = 0; f < kFrames; ++f) {
    const std::string name = absl::StrCat("f", f, ".png");
    const std::string bytes = ReadFileBytes((dir / "out" / name).string(), "frame").value();
    const std::span<const uint8_t> span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    const absl::StatusOr<LandmarkFit> fit = tracker.Next(span, name);
    ASSERT_TRUE(fit.ok()) << fit.status();
    const PhotoFit photo = FindPhotoFace(models, span).value();
    const std::array<double, 2> a = MeasureEyeAperture(photo.image, photo.face.landmarks);
    aperture.push_back(0.5 * (a[0] + a[1]));
    open_detected.push_back((photo.face.landmarks[37] - photo.face.landmarks[41]).norm());
    open_fitted.push_back((fit->fitted[37] - fit->fitted[41]).norm());
    jaw_fit.push_back(fit->params.jaw_pose[0]);
    lid_fit.push_back(0.5 * (fit->params.eyelids[0] + fit->params.eyelids[1]));
    std::printf("frame %2d jaw %.3f (cmd %.3f) eyelids %.3f (cmd %.3f) aperture %.3f; eye opening %.2f px (detected %.2f)\n",
                f, jaw_fit.back(), jaw_cmd[f], lid_fit.back(), lid_cmd[f], aperture.back(), open_fitted.back(),
                open_detected.back());
  }
  const double r_jaw = Pearson(jaw_fit, jaw_cmd), r_lid = Pearson(lid_fit, lid_cmd);
  const std::vector<double> lids(lid_cmd.begin() + 12, lid_cmd.end());
  std::vector<double> closing(aperture.begin() + 12, aperture.end());
  for (double& a : closing) a = -a;
  const double r_aperture = Pearson(closing, lids);
  std::printf("Pearson r: jaw %.3f, eyelids %.3f; aperture vs closure over the blink %.3f\n", r_jaw, r_lid, r_aperture);
  EXPECT_GE(r_jaw, 0.9);  // measured 0.998
  EXPECT_GE(r_lid, 0.9);
  EXPECT_GE(r_aperture, 0.9);
}

}  // namespace
}  // namespace gaia
