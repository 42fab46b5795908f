// The population the procedural generator draws from seeds (issue 16): skin across the six
// Fitzpatrick types, not clustered; facial hair on male-typical faces only, in every style,
// each style covering its region of the face; drawn shapes spread wide within the plausible
// range, the chin never set back far enough to bare the teeth.
#include <array>
#include <cmath>

#include "core/generator/procedural/appearance_painter.h"
#include "core/generator/procedural/identity_shape.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/head/face_anchors.h"
#include "core/head/procedural_head.h"
#include "gtest/gtest.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kSeeds = 3000;

float Luminance(const Vec3f& rgb) { return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z(); }

TEST(IdentityPopulation, SkinCoversTheSixFitzpatrickTypes) {
  // Reference luminances of types I … VI (display RGB of typical skin: pale, fair, light
  // olive, moderate brown, dark brown, deeply pigmented): each seed counts for the nearest.
  const std::array<float, 6> type_luminance = {0.86f, 0.78f, 0.66f, 0.52f, 0.36f, 0.21f};
  std::array<int, 6> count{};
  for (int seed = 0; seed < kSeeds; ++seed) {
    const float y = Luminance(DrawIdentityTraits(seed).skin);
    int nearest = 0;
    for (int k = 1; k < 6; ++k) {
      if (std::abs(y - type_luminance[k]) < std::abs(y - type_luminance[nearest])) nearest = k;
    }
    ++count[nearest];
  }
  for (int k = 0; k < 6; ++k) {
    // The two extreme types take the half of the axis beyond their neighbours' midpoints (≈ 10 %),
    // the four inner ones ≈ 20 % each.
    EXPECT_GT(count[k], kSeeds * 6 / 100) << "type " << k + 1 << " is rare";
    EXPECT_LT(count[k], kSeeds * 30 / 100) << "type " << k + 1 << " dominates";
  }
}

TEST(IdentityPopulation, FacialHairOnMaleTypicalFacesInEveryStyle) {
  std::array<int, static_cast<int>(BeardStyle::kCount)> count{};
  int male = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const IdentityTraits t = DrawIdentityTraits(seed);
    if (t.sex < 0.5f) {
      EXPECT_EQ(t.beard, BeardStyle::kNone) << seed;
      EXPECT_EQ(t.stubble, 0.0f) << seed;
      continue;
    }
    ++male;
    ++count[static_cast<int>(t.beard)];
    if (t.beard != BeardStyle::kNone) {
      EXPECT_GT(t.stubble, 0.0f) << "grown hair without its shadow, seed " << seed;
    }
  }
  ASSERT_GT(male, kSeeds / 3);
  for (int s = 0; s < static_cast<int>(BeardStyle::kCount); ++s) {
    EXPECT_GT(count[s], male / 20) << "beard style " << s << " is rare";
  }
}

// The painter's position offset along the normal at head-frame point q of the face (skin texel
// facing forward) for an identity with `style`.
float BeardOffset(const FaceAnchors& anchors, BeardStyle style, const Vec3f& q) {
  IdentityTraits t;
  t.beard = style;
  t.stubble = 0.5f;
  t.beard_length = 0.005f;
  const AppearancePainter painter(anchors, t);
  TexelSample texel;
  texel.template_position = anchors.origin + anchors.unit * q;
  texel.template_position.z() = anchors.mouth.z();
  texel.lids_closed_position = texel.template_position;
  texel.normal = Vec3f::UnitZ();
  return painter.Paint(texel).offset.dot(texel.normal);
}

TEST(IdentityPopulation, EachBeardStyleGrowsHairWhereItBelongs) {
  const FaceAnchors anchors = ComputeFaceAnchors(*ProceduralHeadShared());
  const Vec3f mouth = anchors.ToHead(anchors.mouth);
  const float nose_base = (anchors.nose_base_y - anchors.origin.y()) / anchors.unit;
  const float lip_x = anchors.mouth_half_width / anchors.unit;
  const Vec3f upper_lip(mouth.x(), 0.5f * (mouth.y() + nose_base), 0);
  const Vec3f chin(mouth.x(), mouth.y() - 0.55f, 0);
  const Vec3f jaw_side(mouth.x() + 1.8f * lip_x, mouth.y() - 0.3f, 0);
  const Vec3f upper_cheek(0.7f, -0.35f, 0);  // below the eye, above any beard
  const float grown = 0.5f * 0.005f;  // at least half the beard length
  struct Case {
    BeardStyle style;
    bool upper_lip, chin, jaw_side;
  };
  for (const Case& c : {Case{BeardStyle::kNone, false, false, false}, Case{BeardStyle::kStubble, false, false, false},
                        Case{BeardStyle::kMoustache, true, false, false}, Case{BeardStyle::kGoatee, true, true, false},
                        Case{BeardStyle::kFull, true, true, true}}) {
    const int s = static_cast<int>(c.style);
    EXPECT_EQ(BeardOffset(anchors, c.style, upper_lip) > grown, c.upper_lip) << "upper lip, style " << s;
    EXPECT_EQ(BeardOffset(anchors, c.style, chin) > grown, c.chin) << "chin, style " << s;
    EXPECT_EQ(BeardOffset(anchors, c.style, jaw_side) > grown, c.jaw_side) << "jaw side, style " << s;
    EXPECT_LT(BeardOffset(anchors, c.style, upper_cheek), 1e-6f) << "upper cheek, style " << s;
  }
}

TEST(IdentityPopulation, ShapesSpreadWideWithinThePlausibleRangeAndKeepTheChinForward) {
  const HeadModel& head = *ProceduralHeadShared();
  constexpr int kShapes = 400;
  double sum = 0, sum_sq = 0;
  for (int seed = 0; seed < kShapes; ++seed) {
    const std::vector<float> beta = DrawIdentityShape(head, DrawIdentityTraits(seed), seed);
    for (int k = 0; k < kProceduralNumSemanticShape; ++k) {
      ASSERT_LE(std::abs(beta[k]), kMaxDrawnBeta) << "component " << k << ", seed " << seed;
    }
    EXPECT_GE(beta[kShapeChin], -0.5f) << seed;
    sum += beta[kShapeEyeSize];
    sum_sq += beta[kShapeEyeSize] * beta[kShapeEyeSize];
  }
  const double mean = sum / kShapes;
  const double sd = std::sqrt(sum_sq / kShapes - mean * mean);
  // N(0, (1.6 · 1.25)²) clipped at ±2.5 has a standard deviation of about 1.5; the sex cue adds.
  EXPECT_GT(sd, 1.3) << "the eye size barely varies";
}

}  // namespace
}  // namespace gaia
