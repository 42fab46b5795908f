// Golden test of core/face against face-api itself: tests/reference/face_api_reference.js runs
// face-api 1.7.15 on tfjs 4.22 (wasm backend) in Node with the same weight files (packages from
// eval/install.sh), on the skimage portraits (astronaut, camera), two avatar renders of
// gaia-tool (512², and 384² turned 0.3 rad, which the detector resizes) and two non-square crops
// of the astronaut (padded to a square on either axis). Both paths must agree with it: boxes
// within 1 px per edge, landmarks within 0.5 px (Euclidean), scores within 1e-3, the same faces in
// the same order; the nets' inputs (padded, resized crops) must equal tfjs' to the bit. A
// negative control shows the tolerances catch real bugs of a pixel and under. Needs node and
// the npm packages of eval/package-lock.json; without them the test fails.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "OpenImageIO/imageio.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/face/face_analysis.h"
#include "core/face/face_input.h"
#include "core/io/file_bytes.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

constexpr double kBoxTolerancePx = 1.0;
constexpr double kLandmarkTolerancePx = 0.5;
constexpr double kScoreTolerance = 1e-3;

struct ReferenceFace {
  double score;
  FaceBox box;
  Landmarks68 landmarks;
};

struct ReferenceImage {
  int width, height;
  uint32_t fnv1a;
  std::vector<ReferenceFace> faces;
};

uint32_t Fnv1a(const std::vector<uint8_t>& bytes) {
  uint32_t h = 0x811c9dc5u;
  for (const uint8_t b : bytes) h = (h ^ b) * 0x01000193u;
  return h;
}

Rgb8Image Decode(const fs::path& png) {
  const std::string bytes = ReadFileBytes(png.string(), "test").value();
  return DecodeImage({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}).value();
}

void WritePng(const fs::path& path, const Rgb8Image& image) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()));
  out->close();
}

Rgb8Image Crop(const Rgb8Image& image, int x0, int y0, int width, int height) {
  Rgb8Image out{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 3)};
  for (int y = 0; y < height; ++y) std::memcpy(&out.rgb[y * width * 3], image.Pixel(x0, y0 + y), width * 3);
  return out;
}

std::vector<float> ReadFloats(const fs::path& path) {
  const std::string bytes = ReadFileBytes(path.string(), "test").value();
  std::vector<float> v(bytes.size() / 4);
  std::memcpy(v.data(), bytes.data(), v.size() * 4);
  return v;
}

ReferenceImage ParseReference(const nlohmann::json& j) {
  ReferenceImage r{j["width"].get<int>(), j["height"].get<int>(), j["fnv1a"].get<uint32_t>(), {}};
  for (const auto& f : j["faces"]) {
    const auto& b = f["box"];
    ReferenceFace face{f["score"].get<double>(),
                       {b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>()},
                       {}};
    for (int i = 0; i < 68; ++i) {
      face.landmarks[i] = Vec2d(f["landmarks"][i][0].get<double>(), f["landmarks"][i][1].get<double>());
    }
    r.faces.push_back(face);
  }
  return r;
}

struct Agreement {
  double box_px = 0, landmark_px = 0, score = 0;
};

double BoxError(const FaceBox& a, const FaceBox& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.right() - b.right()),
                   std::abs(a.bottom() - b.bottom())});
}

double LandmarkError(const Landmarks68& a, const Landmarks68& b) {
  double e = 0;
  for (int i = 0; i < 68; ++i) e = std::max(e, (a[i] - b[i]).norm());
  return e;
}

Agreement Compare(const std::vector<FaceAnalysis>& got, const ReferenceImage& want) {
  Agreement a;
  EXPECT_EQ(got.size(), want.faces.size());
  for (size_t i = 0; i < std::min(got.size(), want.faces.size()); ++i) {
    a.score = std::max(a.score, std::abs(got[i].detection.score - want.faces[i].score));
    a.box_px = std::max(a.box_px, BoxError(got[i].detection.box, want.faces[i].box));
    a.landmark_px = std::max(a.landmark_px, LandmarkError(got[i].landmarks, want.faces[i].landmarks));
  }
  return a;
}

// Builds the test images and runs face-api on them once for the whole suite.
class FaceGolden : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, possibly at once: one folder per process.
    dir_ = new fs::path(fs::path(GAIA_TEST_TMPDIR) / absl::StrCat("FaceGolden.", getpid()));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_ / "dump");
    const CommandResult install = RunCommand("bash", absl::StrCat(GAIA_SOURCE_DIR, "/eval/install.sh"));
    ASSERT_EQ(install.exit_code, 0) << install.output;
    const fs::path skimage = "/usr/lib/python3/dist-packages/skimage/data";
    fs::copy_file(skimage / "astronaut.png", *dir_ / "astronaut.png");
    fs::copy_file(skimage / "camera.png", *dir_ / "camera.png");
    for (const auto& [name, args] : std::vector<std::pair<std::string, std::string>>{
             {"render_seed3", "--seed 3"}, {"render_seed11_384_yaw", "--seed 11 --resolution 384 --yaw 0.3"}}) {
      const CommandResult r = RunTool(absl::StrCat("render ", args, " --out ", (*dir_ / absl::StrCat(name, ".png")).string()));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    const Rgb8Image astronaut = Decode(*dir_ / "astronaut.png");
    WritePng(*dir_ / "astronaut_wide.png", Crop(astronaut, 0, 20, 512, 333));
    WritePng(*dir_ / "astronaut_tall.png", Crop(astronaut, 101, 0, 267, 512));
    std::string images;
    for (const char* name : kImages) absl::StrAppend(&images, " ", (*dir_ / absl::StrCat(name, ".png")).string());
    const CommandResult node = RunCommand(
        "node", absl::StrCat(GAIA_SOURCE_DIR, "/tests/reference/face_api_reference.js ", kDefaultFaceModelsDir,
                             " 0.5 ", (*dir_ / "dump").string(), images),
        /*with_stderr=*/false);
    ASSERT_EQ(node.exit_code, 0) << node.output;
    references_ = new std::map<std::string, ReferenceImage>;
    std::istringstream lines(node.output);
    for (const char* name : kImages) {
      std::string line;
      ASSERT_TRUE(std::getline(lines, line)) << node.output;
      (*references_)[name] = ParseReference(nlohmann::json::parse(line));
    }
    models_ = new FaceModels(LoadFaceModels(kDefaultFaceModelsDir).value());
  }

  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  void SetUp() override { ASSERT_NE(models_, nullptr) << "the suite's set-up failed"; }

  static constexpr const char* kImages[] = {"astronaut",    "camera",         "render_seed3", "render_seed11_384_yaw",
                                            "astronaut_wide", "astronaut_tall"};
  static fs::path* dir_;
  static std::map<std::string, ReferenceImage>* references_;
  static FaceModels* models_;
};

fs::path* FaceGolden::dir_ = nullptr;
std::map<std::string, ReferenceImage>* FaceGolden::references_ = nullptr;
FaceModels* FaceGolden::models_ = nullptr;

TEST_F(FaceGolden, NetInputsEqualTfjsToTheBit) {
  for (const char* name : kImages) {
    SCOPED_TRACE(name);
    const Rgb8Image image = Decode(*dir_ / absl::StrCat(name, ".png"));
    const ReferenceImage& ref = references_->at(name);
    ASSERT_EQ(image.width, ref.width);
    ASSERT_EQ(image.height, ref.height);
    ASSERT_EQ(Fnv1a(image.rgb), ref.fnv1a) << "pngjs and DecodeImage decoded different pixels";
    const FeatureMap ssd = ToBatchTensor(image, {0, 0, image.width, image.height}, 512, /*centered=*/false);
    EXPECT_EQ(std::vector<float>(ssd.values.begin(), ssd.values.end()), ReadFloats(*dir_ / "dump" / absl::StrCat(name, ".ssd_input.f32")));
    for (size_t i = 0; i < ref.faces.size(); ++i) {
      const PixelRect crop = ClipAtImageBorders(ref.faces[i].box, image.width, image.height);
      const FeatureMap face = ToBatchTensor(image, crop, 112, /*centered=*/true);
      EXPECT_EQ(std::vector<float>(face.values.begin(), face.values.end()),
                ReadFloats(*dir_ / "dump" / absl::StrCat(name, ".landmark_input_", i, ".f32")))
          << "face " << i << ", crop " << crop.x << "," << crop.y << " " << crop.width << "×" << crop.height;
    }
  }
}

TEST_F(FaceGolden, BoxesAndLandmarksAgreeWithFaceApiOnBothPaths) {
  int faces = 0;
  for (const char* name : kImages) {
    const Rgb8Image image = Decode(*dir_ / absl::StrCat(name, ".png"));
    const ReferenceImage& ref = references_->at(name);
    faces += static_cast<int>(ref.faces.size());
    for (const NetPath path : {NetPath::kFast, NetPath::kReference}) {
      const char* path_name = path == NetPath::kFast ? "fast" : "reference";
      SCOPED_TRACE(absl::StrCat(name, ", ", path_name));
      absl::StatusOr<std::vector<FaceAnalysis>> got = AnalyzeFace(*models_, image, {}, {.path = path});
      ASSERT_TRUE(got.ok()) << got.status();
      const Agreement a = Compare(*got, ref);
      std::cout << absl::StrFormat("%-22s %-9s faces %d  max |Δscore| %.1e  box %.1e px  landmarks %.1e px\n", name,
                                   path_name, got->size(), a.score, a.box_px, a.landmark_px);
      EXPECT_LT(a.score, kScoreTolerance);
      EXPECT_LT(a.box_px, kBoxTolerancePx);
      EXPECT_LT(a.landmark_px, kLandmarkTolerancePx);
    }
  }
  EXPECT_GE(faces, 6) << "every image should show its face";
}

// The tolerances are tight enough to catch real bugs: (1) landmarks shifted by the floored crop
// corner instead of face-api's unfloored box corner (a sub-pixel convention slip: 0.86 px on the
// astronaut, whose box starts at y = 72.86); (2) boxes mapped back from the padded 512² square
// without face-api's pad factor (512 / reshaped size), on the wide crop.
TEST_F(FaceGolden, NegativeControlTolerancesCatchSubPixelAndMappingBugs) {
  const Rgb8Image astronaut = Decode(*dir_ / "astronaut.png");
  const ReferenceFace& ref = references_->at("astronaut").faces.at(0);
  FaceBox floored = ref.box;
  floored.x = std::floor(floored.x);
  floored.y = std::floor(floored.y);
  absl::StatusOr<Landmarks68> shifted = DetectLandmarks68(*models_, astronaut, floored);
  ASSERT_TRUE(shifted.ok()) << shifted.status();
  std::cout << "floored corner: landmarks off by " << LandmarkError(*shifted, ref.landmarks) << " px\n";
  EXPECT_GT(LandmarkError(*shifted, ref.landmarks), kLandmarkTolerancePx);
  absl::StatusOr<Landmarks68> right = DetectLandmarks68(*models_, astronaut, ref.box);
  ASSERT_TRUE(right.ok()) << right.status();
  EXPECT_LT(LandmarkError(*right, ref.landmarks), kLandmarkTolerancePx);

  const Rgb8Image wide = Decode(*dir_ / "astronaut_wide.png");
  absl::StatusOr<std::vector<FaceDetection>> boxes = DetectFaces(*models_, wide);
  ASSERT_TRUE(boxes.ok()) << boxes.status();
  ASSERT_EQ(boxes->size(), 1u);
  const FaceBox& want = references_->at("astronaut_wide").faces.at(0).box;
  EXPECT_LT(BoxError((*boxes)[0].box, want), kBoxTolerancePx);
  const double pad_y = 512.0 / std::round(wide.height * 512.0 / wide.width);
  FaceBox unpadded = (*boxes)[0].box;
  unpadded.y /= pad_y;
  unpadded.height /= pad_y;
  std::cout << "no pad factor: box off by " << BoxError(unpadded, want) << " px\n";
  EXPECT_GT(BoxError(unpadded, want), kBoxTolerancePx);
}

}  // namespace
}  // namespace gaia
