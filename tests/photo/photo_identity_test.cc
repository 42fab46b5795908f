// FitPhoto and CreatePhotoIdentity on real photos (skimage) with face-api's installed nets: the
// astronaut gives a frontal smiling fit and a photo identity (deterministic to the bit, the
// fitted β, Ā changed only in colour from the procedural identity painted in the photo's skin and
// hair colours); camera.png's face is below the 64 px limit; a face-less image, corrupt bytes and
// a non-image are INVALID_ARGUMENT naming the field and the reason. MeasurePhotoAppearance reads
// the colours at the places the landmarks name (synthetic photos), and the procedural generator
// paints them.
#include "core/photo/photo_identity.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "core/uv/avatar_rig.h"
#include "core/encode/image_encoder.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/generator/procedural_generator.h"
#include "core/head/procedural_head.h"
#include "core/io/file_bytes.h"
#include "core/photo/photo_appearance.h"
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
  EXPECT_TRUE(a.appearance.hair_seen);
  const GeneratedIdentity plain =
      generator
          .GenerateIdentity({.seed = 4, .beta = beta, .draw_shape = false, .photo_appearance = a.appearance}, nullptr)
          .value();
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

// A synthetic photo: `skin` below the brows, `hair` from 40 px above them (up to `background`
// from 60 px above them, where given), landmarks of a face of ~100 px whose brows sit at y = brow_y.
struct SyntheticPhoto {
  Rgb8Image image;
  Landmarks68 landmarks;
};
SyntheticPhoto PaintedPhoto(std::array<uint8_t, 3> skin, std::array<uint8_t, 3> hair, double brow_y,
                            std::optional<std::array<uint8_t, 3>> background = std::nullopt) {
  SyntheticPhoto p;
  p.image.width = p.image.height = 256;
  p.image.rgb.resize(256 * 256 * 3);
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      const auto& c = background && y < brow_y - 60 ? *background : y < brow_y - 40 ? hair : skin;
      std::copy(c.begin(), c.end(), p.image.rgb.begin() + (y * 256 + x) * 3);
    }
  }
  for (Vec2d& l : p.landmarks) l = Vec2d(128, brow_y + 50);
  p.landmarks[36] = Vec2d(98, brow_y + 15);
  p.landmarks[45] = Vec2d(158, brow_y + 15);
  p.landmarks[18] = Vec2d(103, brow_y);
  p.landmarks[19] = Vec2d(108, brow_y);
  p.landmarks[24] = Vec2d(148, brow_y);
  p.landmarks[25] = Vec2d(153, brow_y);
  p.landmarks[30] = Vec2d(128, brow_y + 45);
  p.landmarks[2] = Vec2d(80, brow_y + 50);
  p.landmarks[14] = Vec2d(176, brow_y + 50);
  p.landmarks[8] = Vec2d(128, brow_y + 100);
  return p;
}

TEST(PhotoAppearance, ReadsTheSkinOnTheCheeksAndTheHairAboveTheBrows) {
  const SyntheticPhoto p = PaintedPhoto({200, 150, 120}, {60, 40, 20}, 120);
  const IdentitySpec::PhotoAppearance a = MeasurePhotoAppearance(p.image, p.landmarks);
  const std::array<float, 3> skin = {200, 150, 120}, hair = {60, 40, 20};
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(a.skin[k], skin[k] / 255.0f) << k;
    EXPECT_FLOAT_EQ(a.hair[k], hair[k] / 255.0f) << k;
  }
  EXPECT_TRUE(a.hair_seen);
  // Hair the colour of the skin (a bald head, a forehead): not seen as hair.
  EXPECT_FALSE(MeasurePhotoAppearance(PaintedPhoto({200, 150, 120}, {205, 155, 125}, 120).image, p.landmarks).hair_seen);
  // The brows near the top: the disk above them leaves the photo.
  const SyntheticPhoto top = PaintedPhoto({200, 150, 120}, {60, 40, 20}, 45);
  EXPECT_FALSE(MeasurePhotoAppearance(top.image, top.landmarks).hair_seen);
}

TEST(PhotoAppearance, ReadsTheHairAtTheHairlineNotTheBackgroundAboveIt) {
  // Short hair, 20 px of it, under a light wall: the band above the hairline holds only hair.
  const SyntheticPhoto p = PaintedPhoto({200, 150, 120}, {110, 80, 45}, 120, std::array<uint8_t, 3>{205, 200, 190});
  const IdentitySpec::PhotoAppearance a = MeasurePhotoAppearance(p.image, p.landmarks);
  EXPECT_TRUE(a.hair_seen);
  const std::array<float, 3> hair = {110, 80, 45};
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(a.hair[k], hair[k] / 255.0f) << k;
  // A bald head under the same wall: the forehead runs into the scalp, never the hair.
  const SyntheticPhoto bald = PaintedPhoto({200, 150, 120}, {203, 152, 122}, 120, std::array<uint8_t, 3>{205, 200, 190});
  EXPECT_FALSE(MeasurePhotoAppearance(bald.image, bald.landmarks).hair_seen);
}

TEST(PhotoAppearance, HairSeenInThePhotoTurnsABaldOrRecedingSeedShortHaired) {
  int changed = 0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const IdentityTraits drawn = DrawIdentityTraits(seed);
    IdentitySpec::PhotoAppearance photo{.skin = {0.8f, 0.6f, 0.5f}, .hair = {0.4f, 0.3f, 0.2f}, .hair_seen = true};
    const IdentityTraits seen = WithPhotoAppearance(drawn, photo);
    photo.hair_seen = false;
    const IdentityTraits unseen = WithPhotoAppearance(drawn, photo);
    EXPECT_EQ(unseen.hair_style, drawn.hair_style) << seed;  // no hair to go by: the seed's style
    EXPECT_EQ(unseen.hairline, drawn.hairline) << seed;
    EXPECT_EQ(seen.hair_volume, drawn.hair_volume) << seed;
    if (drawn.hair_style == HairStyle::kBald || drawn.hair_style == HairStyle::kReceding) {
      ++changed;
      EXPECT_EQ(seen.hair_style, HairStyle::kShort) << seed;
      const float rise = drawn.hair_style == HairStyle::kReceding ? kRecedingHairlineRise : 0.0f;
      EXPECT_EQ(seen.hairline, drawn.hairline - rise) << seed;
    } else {
      EXPECT_EQ(seen.hair_style, drawn.hair_style) << seed;
      EXPECT_EQ(seen.hairline, drawn.hairline) << seed;
    }
  }
  EXPECT_GT(changed, 20);  // male-typical seeds draw the two styles
}

TEST(PhotoAppearance, TheProceduralGeneratorPaintsThePhotosColours) {
  auto rig = BuildAvatarRig(std::make_shared<HeadModel>(ProceduralHead()), 64, 64).value();
  ProceduralGenerator generator(rig);
  IdentitySpec spec{.seed = 4};
  GeneratedIdentity drawn = generator.GenerateIdentity(spec, nullptr).value();
  spec.photo_appearance = IdentitySpec::PhotoAppearance{.skin = {0.9f, 0.1f, 0.1f}, .hair = {0.1f, 0.9f, 0.1f},
                                                        .hair_seen = true};
  GeneratedIdentity painted = generator.GenerateIdentity(spec, nullptr).value();
  EXPECT_EQ(painted.beta, drawn.beta);  // the seed's shape
  // The DC colour channels moved toward red on the face (a skin of red, the painter's detail on it).
  double red_minus_green_drawn = 0, red_minus_green_painted = 0;
  const ActivationConstants& k = generator.activation();
  for (int texel = 0; texel < painted.maps.resolution * painted.maps.resolution; ++texel) {
    if (!rig->masks.face[texel]) continue;
    float a[kAttrColorChannels], b[kAttrColorChannels];
    ActivateColor(drawn.maps.texel(texel) + kAttrColor, a, k);
    ActivateColor(painted.maps.texel(texel) + kAttrColor, b, k);
    red_minus_green_drawn += a[0] - a[1];
    red_minus_green_painted += b[0] - b[1];
  }
  EXPECT_GT(red_minus_green_painted, red_minus_green_drawn + 100);
}

}  // namespace
}  // namespace gaia
