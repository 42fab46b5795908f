// The procedural head's landmark embedding agrees with face-api's nets where it follows them
// (core/head/procedural/landmark_detector_offsets.h): on frontal renders of seeds the table was
// not measured on (119–126), face-api's landmarks are compared, in metres at the head's depth,
// with the embedding's projected landmarks (renders.json's `landmarks_2d`).
//
// Measured (2026-12-24), about the inner points' common translation: the shifted landmarks' mean
// offset 1.25 mm, at most 3.6 mm (8 seeds: mostly their spread); with the construction alone 4.30
// mm, at most 10.8 mm (the brows' inner ends). The jaw line, kept, sits 9.9 mm from where face-api
// reads it (10.7 mm before).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/face/face_analysis.h"
#include "core/head/landmark_embedding.h"
#include "core/head/procedural/landmark_detector_offsets.h"
#include "core/io/file_bytes.h"
#include "core/io/image_decode.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

bool Shifted(int i) {
  const auto [dx, dy] = procedural::kDetectorOffset[i];
  return dx != 0 || dy != 0;
}

TEST(LandmarkDetector, EmbeddingFollowsFaceApiOnUnseenSeeds) {
  constexpr int kFirstSeed = 119, kSeeds = 8;
  nlohmann::json set = nlohmann::json::array();
  for (int s = kFirstSeed; s < kFirstSeed + kSeeds; ++s) {
    set.push_back({{"name", absl::StrCat("s", s)}, {"seed", s}, {"yaw", 0.0}, {"pitch", 0.0}});
  }
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "set.json") << set.dump();
  const CommandResult tool = RunTool(absl::StrCat("render-set ", (dir / "set.json").string(), " --out ", (dir / "out").string()));
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  std::ifstream in(dir / "out" / "renders.json");
  const nlohmann::json renders = nlohmann::json::parse(in)["renders"];

  const FaceModels models = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value();
  std::vector<Vec2d> mean(kNumLandmarks, Vec2d::Zero());  // head frame, metres
  for (const nlohmann::json& r : renders) {
    const std::string bytes = ReadFileBytes((dir / "out" / r["image"].get<std::string>()).string(), "render").value();
    const Rgb8Image image = DecodeImage({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}).value();
    const std::vector<FaceAnalysis> faces = AnalyzeFace(models, image).value();
    const FaceAnalysis* face = LargestFace(faces);
    ASSERT_NE(face, nullptr) << r["name"];
    const double metres_per_px = r["camera"]["world_to_camera"][11].get<double>() / r["camera"]["fx"].get<double>();
    for (int i = 0; i < kNumLandmarks; ++i) {
      const Vec2d embedded(r["landmarks_2d"][i][0].get<double>(), r["landmarks_2d"][i][1].get<double>());
      const Vec2d d = (face->landmarks[i].cast<double>() - embedded) * metres_per_px;
      mean[i] += Vec2d(d.x(), -d.y()) / kSeeds;  // the image's y runs down
    }
  }
  // A common translation is the fit's to absorb: offsets are taken about the inner points' mean.
  Vec2d shift = Vec2d::Zero();
  for (int i = kFirstInnerLandmark; i < kNumLandmarks; ++i) shift += mean[i] / kNumInnerLandmarks;
  double shifted_sum = 0, shifted_max = 0, jaw_sum = 0;
  int n_shifted = 0;
  for (int i = 0; i < kNumLandmarks; ++i) {
    const double off = (mean[i] - shift).norm();
    if (Shifted(i)) {
      shifted_sum += off;
      shifted_max = std::max(shifted_max, off);
      ++n_shifted;
    }
    if (i < 17) jaw_sum += off / 17;
  }
  ASSERT_GT(n_shifted, 30);
  const double shifted_mean = shifted_sum / n_shifted;
  std::printf("face-api vs embedding: shifted landmarks mean %.2f mm, max %.2f mm; jaw line (kept) mean %.2f mm\n",
              1e3 * shifted_mean, 1e3 * shifted_max, 1e3 * jaw_sum);
  EXPECT_LT(shifted_mean, 2e-3);  // the construction alone: 4.30 mm
  EXPECT_LT(shifted_max, 5e-3);   // the construction alone: 10.8 mm
  // Control: the kept jaw line shows what an uncorrected convention looks like to this check.
  EXPECT_GT(jaw_sum, 5e-3);
}

}  // namespace
}  // namespace gaia
