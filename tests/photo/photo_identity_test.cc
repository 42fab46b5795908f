// FitPhoto and CreatePhotoIdentity on real photos (skimage) with face-api's installed nets: the
// astronaut gives a frontal smiling fit and a photo identity (deterministic to the bit, the
// fitted β, Ā changed only in colour); camera.png's face is below the 64 px limit; a face-less image,
// corrupt bytes and a non-image are INVALID_ARGUMENT naming the field and the reason.
#include "core/photo/photo_identity.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "core/uv/avatar_rig.h"
#include "core/encode/image_encoder.h"
#include "core/generator/procedural_generator.h"
#include "core/head/procedural_head.h"
#include "core/io/file_bytes.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kDeg = M_PI / 180.0;

std::string Skimage(const std::string& name) {
  return ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/" + name, "test").value();
}

std::span<const uint8_t> Bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

const FaceModels& Models() {
  static const FaceModels* models = new FaceModels(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value());
  return *models;
}

TEST(FitPhoto, AstronautIsAFrontalSmilingFace) {
  const std::string astronaut = Skimage("astronaut.png");
  const absl::StatusOr<PhotoFit> fit = FitPhoto(Models(), ProceduralHead(), Bytes(astronaut));
  ASSERT_TRUE(fit.ok()) << fit.status();
  EXPECT_EQ(fit->image.width, 512);
  EXPECT_GT(fit->face.detection.score, 0.9);
  EXPECT_LT(std::abs(fit->fit.view.yaw), 10 * kDeg);    // she faces the camera
  EXPECT_LT(std::abs(fit->fit.view.pitch), 15 * kDeg);
  EXPECT_LT(fit->fit.rms_inner_px, 3.0);                 // of a 83×102 px face box
  ASSERT_GE(fit->fit.params.expr.size(), 2u);
  EXPECT_GT(fit->fit.params.expr[1], 0.3);               // ψ₁ smile
}

TEST(FitPhoto, RejectsSmallFacesNoFacesAndBadBytes) {
  const std::string camera = Skimage("camera.png");
  EXPECT_EQ(FitPhoto(Models(), ProceduralHead(), Bytes(camera), "spec.photo").status().message(),
            "spec.photo: the face is 53 px, at least 64 px are needed");
  const std::vector<float> grey(256 * 256 * 3, 0.5f);
  std::string png;
  ASSERT_TRUE(ImageEncoder().Encode(grey.data(), 256, 256, {.format = ImageFormat::kPng}, png).ok());
  EXPECT_EQ(FitPhoto(Models(), ProceduralHead(), Bytes(png), "spec.photo").status().message(),
            "spec.photo: no face found");
  const absl::Status corrupt = FitPhoto(Models(), ProceduralHead(), Bytes(camera.substr(0, 300)), "spec.photo").status();
  EXPECT_EQ(corrupt.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(corrupt.message(), "spec.photo: image: ")) << corrupt.message();
  const absl::Status text = FitPhoto(Models(), ProceduralHead(), Bytes(std::string("hello, not an image")), "spec.photo").status();
  EXPECT_EQ(text.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(text.message(), "spec.photo: image: ")) << text.message();
}

TEST(CreatePhotoIdentity, DeterministicWithTheFittedShapeAndOnlyColourChanged) {
  auto rig = BuildAvatarRig(std::make_shared<HeadModel>(ProceduralHead()), 128, 128).value();
  ProceduralGenerator generator(rig);
  const std::string astronaut = Skimage("astronaut.png");
  const PhotoIdentity a = CreatePhotoIdentity(*rig, generator, Models(), Bytes(astronaut), {.seed = 4}, nullptr).value();
  const PhotoIdentity b = CreatePhotoIdentity(*rig, generator, Models(), Bytes(astronaut), {.seed = 4}, nullptr).value();
  EXPECT_EQ(a.identity->generated->maps.values, b.identity->generated->maps.values);
  EXPECT_EQ(a.identity->lifted.sh, b.identity->lifted.sh);
  // The identity carries the fitted β alone (no shape drawn from the seed) and nothing of the
  // expression (that is the stream's).
  const std::vector<float>& beta = a.identity->generated->beta;
  for (size_t l = 0; l < beta.size(); ++l) {
    EXPECT_EQ(beta[l], l < a.fit.fit.params.shape.size() ? a.fit.fit.params.shape[l] : 0.0f) << "beta[" << l << "]";
  }
  EXPECT_GT(a.texture.seen_texels, 1000);
  // Ā differs from the plain procedural identity's only in colour.
  const GeneratedIdentity plain = generator.GenerateIdentity({.seed = 4, .beta = beta, .draw_shape = false}, nullptr).value();
  ASSERT_EQ(plain.maps.values.size(), a.identity->generated->maps.values.size());
  size_t colour_changed = 0;
  for (size_t i = 0; i < plain.maps.values.size(); ++i) {
    const int channel = static_cast<int>(i % kAttrChannels);
    const bool colour = channel >= kAttrColor && channel < kAttrColor + kAttrColorChannels;
    if (!colour) {
      ASSERT_EQ(plain.maps.values[i], a.identity->generated->maps.values[i]) << "channel " << channel;
    } else if (plain.maps.values[i] != a.identity->generated->maps.values[i]) {
      ++colour_changed;
    }
  }
  EXPECT_GT(colour_changed, 1000u);
}

}  // namespace
}  // namespace gaia
