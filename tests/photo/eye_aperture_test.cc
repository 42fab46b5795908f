// MeasureEyeAperture (core/photo/eye_aperture.h): on drawn eyes of known opening, on renders of
// the procedural head closing its eyes (seeds the tracking test does not use) and on a real photo.
#include "core/photo/eye_aperture.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/photo/photo_fit.h"
#include "core/io/file_bytes.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

// Skin-coloured image with, for each eye, a dark band `opening` px high centred on the lid
// points' mean, its landmarks those of an eye `width` px wide (the lid points 2 px apart: what
// the detector says does not decide the reading, the pixels do).
struct DrawnEyes {
  Rgb8Image image;
  Landmarks68 landmarks{};
};

DrawnEyes Draw(double opening, double width) {
  DrawnEyes d;
  d.image.width = d.image.height = 256;
  d.image.rgb.assign(256 * 256 * 3, 0);
  for (size_t i = 0; i < d.image.rgb.size(); i += 3) {
    d.image.rgb[i] = 200, d.image.rgb[i + 1] = 150, d.image.rgb[i + 2] = 120;
  }
  for (int first : {36, 42}) {
    const double cx = first == 36 ? 90 : 166, cy = 100;
    d.landmarks[first] = {cx - width / 2, cy};
    d.landmarks[first + 3] = {cx + width / 2, cy};
    d.landmarks[first + 1] = {cx - width / 6, cy - 1};
    d.landmarks[first + 2] = {cx + width / 6, cy - 1};
    d.landmarks[first + 4] = {cx + width / 6, cy + 1};
    d.landmarks[first + 5] = {cx - width / 6, cy + 1};
    for (int y = 0; y < 256; ++y) {
      for (int x = static_cast<int>(cx - width / 3); x <= cx + width / 3; ++x) {
        if (y >= cy - opening / 2 && y < cy + opening / 2) {
          uint8_t* p = d.image.rgb.data() + (static_cast<size_t>(y) * 256 + x) * 3;
          p[0] = 40, p[1] = 30, p[2] = 25;
        }
      }
    }
  }
  return d;
}

TEST(EyeAperture, ReadsTheOpeningOfDrawnEyes) {
  for (double opening : {2.0, 6.0, 12.0, 16.0}) {
    const DrawnEyes d = Draw(opening, 40);
    const std::array<double, 2> a = MeasureEyeAperture(d.image, d.landmarks);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(a[k] * 40, opening, 1.0) << opening << " eye " << k;
  }
  // Pure skin: nothing dark, a shut eye; an eye at the image's border: its columns leave it.
  DrawnEyes skin = Draw(0, 40);
  EXPECT_EQ(MeasureEyeAperture(skin.image, skin.landmarks)[0], 0.0);
  DrawnEyes edge = Draw(12, 40);
  for (int i = 42; i < 48; ++i) edge.landmarks[i].y() -= 95;
  const std::array<double, 2> a = MeasureEyeAperture(edge.image, edge.landmarks);
  EXPECT_TRUE(std::isnan(a[0]));
  EXPECT_FALSE(std::isnan(a[1]));
  // Corners that are not finite, coincide or lie absurdly far apart: unread, at once.
  for (const Vec2d& corner : {Vec2d(std::nan(""), 100), Vec2d(90 + 20, 100), Vec2d(1e12, 100)}) {
    DrawnEyes odd = Draw(12, 40);
    odd.landmarks[36] = corner;
    odd.landmarks[39] = Vec2d(110, 100);
    EXPECT_TRUE(std::isnan(MeasureEyeAperture(odd.image, odd.landmarks)[1])) << corner.transpose();
  }
}

TEST(EyeAperture, ClosureFromTheOpenAperture) {
  EXPECT_DOUBLE_EQ(EyelidClosureObserved(0.4, 0.4), 0.0);
  EXPECT_DOUBLE_EQ(EyelidClosureObserved(0.5, 0.4), 0.0);  // wider than the open eye: clamped
  EXPECT_NEAR(EyelidClosureObserved(0.4 * kClosedApertureShare, 0.4), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(EyelidClosureObserved(0.0, 0.4), 1.0);
  EXPECT_NEAR(EyelidClosureObserved(0.3, 0.4), 0.25 / (1 - kClosedApertureShare), 1e-12);
  EXPECT_TRUE(std::isnan(EyelidClosureObserved(std::nan(""), 0.4)));
  EXPECT_TRUE(std::isnan(EyelidClosureObserved(0.3, 0.0)));
}

// The widest aperture so far: widened by a wider reading, kept through an unread (NaN) one.
TEST(EyeAperture, TrackKeepsTheWidestApertureThroughUnreadFrames) {
  const double kNaN = std::nan("");
  std::array<double, 2> open = {kNaN, kNaN};
  std::array<double, 2> c = EyelidClosuresObserved({0.4, kNaN}, open);
  EXPECT_EQ(open[0], 0.4);
  EXPECT_TRUE(std::isnan(open[1]));
  EXPECT_EQ(c[0], 0.0);
  EXPECT_TRUE(std::isnan(c[1]));
  c = EyelidClosuresObserved({kNaN, 0.3}, open);  // the left eye unread: its open aperture stays
  EXPECT_EQ(open[0], 0.4);
  EXPECT_EQ(open[1], 0.3);
  EXPECT_TRUE(std::isnan(c[0]));
  c = EyelidClosuresObserved({0.2, 0.5}, open);
  EXPECT_EQ(open[0], 0.4);
  EXPECT_EQ(open[1], 0.5);
  EXPECT_NEAR(c[0], 0.5 / (1 - kClosedApertureShare), 1e-12);
  EXPECT_EQ(c[1], 0.0);
}

// Renders of four identities closing both eyes (seeds the tracking test does not use): each
// identity's aperture shrinks with every step and its closed eye reads well below its open one.
// face-api's detector misses a dark face with its eyes shut (seed 111 at 0.9): such a frame is
// left out, at most one of the sixteen. Measured (2026-12-25, generator v6: shut lids turned and
// relit, shut_lids.h): closed / open 0.07, –, 0.28, 0.11; every step shrinks every identity's
// aperture. Before (v5: the folded lid skin edge-on when shut) 0.58, 0.34, 0.59, 0.30, and seed
// 112 read wider at 0.3 than open.
TEST(EyeAperture, ShrinksAsRenderedEyelidsClose) {
  constexpr double kClosures[] = {0.0, 0.3, 0.6, 0.9};
  constexpr int kFirstSeed = 110, kSeeds = 4;
  nlohmann::json set = nlohmann::json::array();
  for (int seed = kFirstSeed; seed < kFirstSeed + kSeeds; ++seed) {
    for (double e : kClosures) {
      set.push_back({{"name", absl::StrCat("s", seed, "_", static_cast<int>(10 * e))}, {"seed", seed}, {"yaw", 0.1},
                     {"params", {{"eyelids", {e, e}}}}});
    }
  }
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "set.json") << set.dump();
  const CommandResult tool = RunTool(absl::StrCat("render-set ", (dir / "set.json").string(), " --out ", (dir / "out").string()));
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  const FaceModels models = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value();
  int undetected = 0;
  for (int seed = kFirstSeed; seed < kFirstSeed + kSeeds; ++seed) {
    std::vector<double> read;  // NaN: no face found
    for (double e : kClosures) {
      const std::string bytes =
          ReadFileBytes((dir / "out" / absl::StrCat("s", seed, "_", static_cast<int>(10 * e), ".png")).string(), "render").value();
      const absl::StatusOr<PhotoFit> photo = FindPhotoFace(models, {reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
      if (!photo.ok()) {
        ++undetected;
        read.push_back(std::nan(""));
        continue;
      }
      const std::array<double, 2> a = MeasureEyeAperture(photo->image, photo->face.landmarks);
      ASSERT_FALSE(std::isnan(a[0]) || std::isnan(a[1])) << seed << " at " << e;
      read.push_back(0.5 * (a[0] + a[1]));
    }
    std::printf("seed %d apertures %.3f %.3f %.3f %.3f (closed / open %.2f)\n", seed, read[0], read[1], read[2], read[3],
                read[3] / read[0]);
    ASSERT_FALSE(std::isnan(read[0])) << seed << ": the open face is found";
    double previous = read[0];
    for (size_t k = 1; k < read.size(); ++k) {
      if (std::isnan(read[k])) continue;
      EXPECT_LT(read[k], previous - 0.01) << seed << " step " << k;
      previous = read[k];
    }
    if (!std::isnan(read[3])) {
      EXPECT_LT(read[3], 0.5 * read[0]) << seed;
    }
  }
  EXPECT_LE(undetected, 1);
}

// The astronaut looks into the camera with open eyes: both read as open, like each other.
TEST(EyeAperture, OpenEyesOfARealPhoto) {
  const std::string bytes = ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", "photo").value();
  const FaceModels models = LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value();
  const PhotoFit photo = FindPhotoFace(models, {reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}).value();
  const std::array<double, 2> a = MeasureEyeAperture(photo.image, photo.face.landmarks);
  std::printf("astronaut apertures %.3f %.3f\n", a[0], a[1]);
  for (int k = 0; k < 2; ++k) EXPECT_GT(a[k], 0.25) << k;
  EXPECT_NEAR(a[0], a[1], 0.15);
}

}  // namespace
}  // namespace gaia
