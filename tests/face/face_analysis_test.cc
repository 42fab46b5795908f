// The face API: loading (and each way the models folder can be wrong), bad images, boxes and
// options, the largest-face helper, the fast path against the reference path on whole nets,
// thread counts, and concurrent calls.
#include "core/face/face_analysis.h"

#include <filesystem>
#include <fstream>
#include <thread>

#include "core/face/face_input.h"
#include "core/io/file_bytes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

Rgb8Image Astronaut() {
  const std::string bytes =
      ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", "test").value();
  return DecodeImage({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}).value();
}

const FaceModels& Models() {
  static const FaceModels* models = new FaceModels(LoadFaceModels(kDefaultFaceModelsDir).value());
  return *models;
}

TEST(FaceModels, DefaultFolderIsWhereDeployPutsTheWeights) {
  EXPECT_STREQ(kDefaultFaceModelsDir, "/usr/local/share/gaia/face-models");
  const std::string script = ReadFileBytes(std::string(GAIA_SOURCE_DIR) + "/deploy/fetch-face-models.sh", "test").value();
  EXPECT_THAT(script, HasSubstr(kDefaultFaceModelsDir));
  EXPECT_EQ(Models().dir(), kDefaultFaceModelsDir);
}

TEST(FaceModels, AMissingOrWrongFolderNamesTheFolderAndWhatIsMissing) {
  const fs::path dir = ScratchDir();
  const absl::Status missing = LoadFaceModels((dir / "nope").string()).status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("folder '" + (dir / "nope").string() + "' does not exist"));
  EXPECT_THAT(missing.message(), HasSubstr("ssd_mobilenetv1_model-weights_manifest.json"));
  EXPECT_THAT(missing.message(), HasSubstr("deploy/fetch-face-models.sh"));

  std::ofstream(dir / "file") << "x";
  EXPECT_THAT(LoadFaceModels((dir / "file").string()).status().message(), HasSubstr("is not a folder"));

  const absl::Status empty = LoadFaceModels(dir.string()).status();
  EXPECT_EQ(empty.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(empty.message(), HasSubstr("has no ssd_mobilenetv1_model-weights_manifest.json and "
                                         "face_landmark_68_model-weights_manifest.json"));

  for (const char* model : {kFaceDetectorModel, kFaceLandmarkModel}) {
    fs::copy_file(fs::path(kDefaultFaceModelsDir) / (std::string(model) + "-weights_manifest.json"),
                  dir / (std::string(model) + "-weights_manifest.json"));
  }
  const absl::Status no_shard = LoadFaceModels(dir.string()).status();
  EXPECT_EQ(no_shard.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(no_shard.message(), HasSubstr("face models: "));
  EXPECT_THAT(no_shard.message(), HasSubstr((dir / "ssd_mobilenetv1_model.bin").string()));

  // The landmark net's shard where the detector's belongs: the first tensor it cannot fill is named.
  fs::copy_file(fs::path(kDefaultFaceModelsDir) / "face_landmark_68_model.bin", dir / "ssd_mobilenetv1_model.bin");
  const absl::Status wrong = LoadFaceModels(dir.string()).status();
  EXPECT_EQ(wrong.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong.message(), HasSubstr((dir / "ssd_mobilenetv1_model-weights_manifest.json").string()));
  EXPECT_THAT(wrong.message(), HasSubstr("tensor '"));
}

TEST(FaceAnalysis, BadImagesBoxesAndOptionsAreInvalidArgument) {
  const Rgb8Image astronaut = Astronaut();
  const auto expect_invalid = [](const absl::Status& s, const std::string& text) {
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_THAT(s.message(), HasSubstr(text));
  };
  expect_invalid(DetectFaces(Models(), Rgb8Image{}).status(), "image: empty (0×0 pixels)");
  expect_invalid(DetectFaces(Models(), Rgb8Image{4, 4, std::vector<uint8_t>(47)}).status(),
                 "47 bytes of RGB for 4×4 pixels (48 expected)");
  expect_invalid(DetectFaces(Models(), astronaut, {.min_confidence = 1}).status(), "min_confidence 1 is not in (0, 1)");
  expect_invalid(DetectFaces(Models(), astronaut, {.max_results = 0}).status(), "max_results 0 is below 1");
  expect_invalid(DetectLandmarks68(Models(), astronaut, {600, 10, 50, 50}).status(),
                 "leaves no whole pixel inside the 512×512 image");
  expect_invalid(DetectLandmarks68(Models(), astronaut, {10, 10, 0.5, 50}).status(), "leaves no whole pixel");
  expect_invalid(DetectLandmarks68(Models(), astronaut, {std::nan(""), 10, 50, 50}).status(), "must be finite");
  expect_invalid(DetectLandmarks68(Models(), astronaut, {1e300, 10, 50, 50}).status(), "must be finite");
}

TEST(FaceAnalysis, NoFaceInAFlatImageAndTheLargestFaceHelper) {
  absl::StatusOr<std::vector<FaceAnalysis>> none =
      AnalyzeFace(Models(), Rgb8Image{300, 200, std::vector<uint8_t>(300 * 200 * 3, 128)});
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_TRUE(none->empty());
  EXPECT_EQ(LargestFace(std::span<const FaceAnalysis>(*none)), nullptr);
  // A side that rounds to 0 of 512 (face-api would divide by it): no face, and no NaN box.
  absl::StatusOr<std::vector<FaceDetection>> thin =
      DetectFaces(Models(), Rgb8Image{2000, 1, std::vector<uint8_t>(2000 * 3, 200)}, {.min_confidence = 0.01});
  ASSERT_TRUE(thin.ok()) << thin.status();
  for (const FaceDetection& f : *thin) EXPECT_TRUE(std::isfinite(f.box.height)) << f.box.height;
  const std::vector<FaceDetection> faces = {{0.9, {0, 0, 10, 10}}, {0.6, {5, 5, 20, 8}}, {0.7, {1, 1, 8, 20}}};
  EXPECT_EQ(LargestFace(faces), &faces[1]);  // 160 px² beats 100 and 160 (the first of equals)
}

TEST(FaceAnalysis, AnalyzeFaceIsDetectionThenLandmarksOfEachBox) {
  const Rgb8Image astronaut = Astronaut();
  absl::StatusOr<std::vector<FaceAnalysis>> faces = AnalyzeFace(Models(), astronaut);
  ASSERT_TRUE(faces.ok()) << faces.status();
  ASSERT_EQ(faces->size(), 1u);
  const FaceAnalysis& face = (*faces)[0];
  EXPECT_GT(face.detection.score, 0.9);
  absl::StatusOr<std::vector<FaceDetection>> detections = DetectFaces(Models(), astronaut);
  ASSERT_TRUE(detections.ok()) << detections.status();
  ASSERT_EQ(detections->size(), 1u);
  EXPECT_EQ((*detections)[0].box.x, face.detection.box.x);
  absl::StatusOr<Landmarks68> landmarks = DetectLandmarks68(Models(), astronaut, face.detection.box);
  ASSERT_TRUE(landmarks.ok()) << landmarks.status();
  EXPECT_EQ(*landmarks, face.landmarks);
  // iBUG-68 layout sanity on a frontal face: jaw 0 left of jaw 16, eyes above the mouth, nose
  // tip (30) between the eyes' outer corners (36, 45), all inside a slightly grown box.
  const Landmarks68& p = face.landmarks;
  EXPECT_LT(p[0].x(), p[16].x());
  EXPECT_LT(p[36].y(), p[51].y());
  EXPECT_LT(p[36].x(), p[30].x());
  EXPECT_LT(p[30].x(), p[45].x());
  const FaceBox& b = face.detection.box;
  for (const Vec2d& q : p) {
    EXPECT_GT(q.x(), b.x - 0.2 * b.width);
    EXPECT_LT(q.x(), b.right() + 0.2 * b.width);
    EXPECT_GT(q.y(), b.y - 0.2 * b.height);
    EXPECT_LT(q.y(), b.bottom() + 0.2 * b.height);
  }
}

// The fast path (oneDNN, folded batch norms) against the reference path on the whole nets:
// raw outputs within float32 noise, far inside the golden tolerances.
TEST(FaceAnalysis, FastPathMatchesReferencePathOnWholeNets) {
  const Rgb8Image astronaut = Astronaut();
  FeatureMap ssd_input = ToBatchTensor(astronaut, {0, 0, 512, 512}, 512, false);
  NormaliseSsdInput(ssd_input);
  const SsdOutputs fast = Models().detector().Run(ssd_input, NetPath::kFast);
  const SsdOutputs reference = Models().detector().Run(ssd_input, NetPath::kReference);
  ASSERT_EQ(fast.box_encodings.size(), 5118u * 4);
  ASSERT_EQ(fast.class_logits.size(), 5118u * 3);
  double box_error = 0, logit_error = 0, logit_range = 0;
  for (size_t i = 0; i < fast.box_encodings.size(); ++i) {
    box_error = std::max(box_error, std::abs(double(fast.box_encodings[i]) - reference.box_encodings[i]));
  }
  for (size_t i = 0; i < fast.class_logits.size(); ++i) {
    logit_error = std::max(logit_error, std::abs(double(fast.class_logits[i]) - reference.class_logits[i]));
    logit_range = std::max(logit_range, std::abs(double(reference.class_logits[i])));
  }
  EXPECT_LT(box_error, 2e-3);
  EXPECT_LT(logit_error, 2e-3);
  EXPECT_GT(logit_range, 1.0);

  FeatureMap crop = ToBatchTensor(astronaut, {181, 72, 83, 101}, 112, true);
  NormaliseLandmarkInput(crop);
  const std::vector<float> a = Models().landmark_net().Run(crop, NetPath::kFast);
  const std::vector<float> b = Models().landmark_net().Run(crop, NetPath::kReference);
  ASSERT_EQ(a.size(), 136u);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5) << i;  // ×112 px: < 0.002 px
}

TEST(FaceAnalysis, ThreadCountsAndConcurrentCallsGiveTheSameFaces) {
  const Rgb8Image astronaut = Astronaut();
  const FaceModels one_thread = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value();
  const FaceModels two_threads = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 2}).value();
  EXPECT_EQ(one_thread.threads(), 1);
  EXPECT_EQ(two_threads.threads(), 2);
  EXPECT_EQ(LoadFaceModels(kDefaultFaceModelsDir, {.threads = -1}).status().code(), absl::StatusCode::kInvalidArgument);
  const std::vector<FaceAnalysis> one = AnalyzeFace(one_thread, astronaut).value();
  const std::vector<FaceAnalysis> two = AnalyzeFace(two_threads, astronaut).value();
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_NEAR(one[0].detection.box.x, two[0].detection.box.x, 1e-3);
  for (int i = 0; i < 68; ++i) EXPECT_LT((one[0].landmarks[i] - two[0].landmarks[i]).norm(), 1e-3);
  std::vector<std::vector<FaceAnalysis>> results(3);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&] { r = AnalyzeFace(one_thread, astronaut).value(); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].detection.box.x, one[0].detection.box.x);
    EXPECT_EQ(r[0].landmarks, one[0].landmarks);
  }
}

}  // namespace
}  // namespace gaia
