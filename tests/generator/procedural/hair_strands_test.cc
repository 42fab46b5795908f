// The hair's strand pattern (AppearancePainter::Strands): it streaks away from the crown on a
// curved scalp (neighbouring texels along a strand nearly agree, across strands they don't; the
// pattern drifting with the scalp's curvature made rings round the crown), and it keeps only
// the detail the texel spacing resolves.
#include <cmath>
#include <vector>

#include "core/generator/procedural/appearance_painter.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/head/face_anchors.h"
#include "gtest/gtest.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

// A scalp: the sphere of radius R through the crown, centred below it on the crown's axis.
struct Scalp {
  Vec3f crown, axis, round;  // round: a unit direction ⟂ axis
  float radius;
  // The point θ radians from the crown towards `round` (θ·R along the scalp), with its normal.
  TexelSample At(float theta, float spin) const {
    const Vec3f u = std::cos(spin) * round + std::sin(spin) * axis.cross(round);
    const Vec3f n = std::cos(theta) * axis + std::sin(theta) * u;
    TexelSample t;
    t.template_position = crown - radius * axis + radius * n;
    t.lids_closed_position = t.template_position;
    t.normal = n;
    t.tangent = u;
    return t;
  }
};

float Luminance(const Vec3f& rgb) { return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z(); }

struct Fixture {
  FaceAnchors anchors = ComputeFaceAnchors(*ProceduralHeadShared());
  IdentityTraits traits = [] {
    IdentityTraits t = DrawIdentityTraits(7);
    t.hair_style = HairStyle::kShort;
    t.hair = Vec3f(0.35f, 0.22f, 0.12f);
    return t;
  }();
  AppearancePainter painter{anchors, traits};
  // The crown as the painter places it (appearance_painter.cc).
  Scalp scalp{anchors.ears + Vec3f(0, 1.5f, -0.5f) * anchors.unit, Vec3f(0, 1.5f, -0.5f).normalized(),
              Vec3f::UnitX(), 1.5f * anchors.unit};

  float LuminanceAt(TexelSample t, float spacing) const {
    t.spacing = Vec2f::Constant(spacing);
    return Luminance(painter.Paint(t).albedo);
  }
  // The strands' share of the luminance: texels 10 cm apart resolve no strands (the widest
  // are 2/75 ≈ 2.7 cm wide), and the spacing changes nothing else.
  float StrandsAt(const TexelSample& t, float spacing) const {
    return LuminanceAt(t, spacing) - LuminanceAt(t, kNoStrands);
  }
  static constexpr float kNoStrands = 0.1f;
  // Mean |Δ value(at(s))| between consecutive points `step` apart in arc length s, or with
  // `second`, of the second differences (which a slow, smooth trend doesn't reach).
  template <typename Path, typename Value>
  static float MeanStep(Path at, Value value, float step, int count, bool second = false) {
    std::vector<float> y(count + 1);
    for (int i = 0; i <= count; ++i) y[i] = value(at(i * step));
    float sum = 0;
    for (int i = 1; i <= count; ++i) {
      sum += second ? (i < count ? std::abs(y[i + 1] - 2 * y[i] + y[i - 1]) : 0.0f) : std::abs(y[i] - y[i - 1]);
    }
    return sum / (second ? count - 1 : count);
  }
};

TEST(HairStrands, StreakAwayFromTheCrownOnACurvedScalp) {
  const Fixture f;
  const float spacing = 0.003f;  // a 256² map's texels on the scalp
  auto strands = [&](const TexelSample& t) { return f.StrandsAt(t, spacing); };
  const float r = f.scalp.radius;
  for (float spin : {0.4f, 1.9f, 3.5f, 5.0f}) {
    // 12 texels along a strand, from 0.4 rad from the crown on one great circle …
    auto along = [&](float s) { return f.scalp.At(0.4f + s / r, spin); };
    // … and round the crown, across the strands, on the circle 0.5 rad from it.
    auto across = [&](float s) { return f.scalp.At(0.5f, spin + s / (r * std::sin(0.5f))); };
    // Along a strand the pattern only drifts, slowly and smoothly, as strands divide away from
    // the crown (its second differences stay small); across them it changes texel to texel.
    const float along_bend = Fixture::MeanStep(along, strands, spacing, 12, true);
    const float across_bend = Fixture::MeanStep(across, strands, spacing, 12, true);
    EXPECT_GT(Fixture::MeanStep(across, strands, spacing, 12), 1e-3f) << "no strands at spin " << spin;
    EXPECT_LT(along_bend, 0.3f * across_bend) << "the pattern varies along the strands at spin " << spin;
  }
}

TEST(HairStrands, KeepOnlyTheDetailTheTexelsResolve) {
  const Fixture f;
  const float ring = f.scalp.radius * std::sin(0.5f);
  const float step = 0.0005f;
  // The same path round the crown at 0.5 mm steps, painted for texels of various spacings: the
  // finer the texels, the finer the strands; texels 10 cm apart keep only the hair's smooth shading.
  auto detail = [&](float spacing) {
    return Fixture::MeanStep([&](float s) { return f.scalp.At(0.5f, 1.0f + s / ring); },
                             [&](const TexelSample& t) { return f.LuminanceAt(t, spacing); }, step, 60);
  };
  const float fine = detail(0.0004f), medium = detail(0.003f), none = detail(Fixture::kNoStrands);
  EXPECT_GT(fine, 1.5f * medium);
  EXPECT_LT(none, 0.05f * medium);
}

}  // namespace GAIA_TEST_FILE
}  // namespace gaia
