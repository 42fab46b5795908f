// The procedural two-branch generator: deterministic identities, distinct seeds, spec
// validation, the expression branch's contract (δA for every texel of M, nothing else read) and
// that its creases respond to the expressions that cause them.
#include "core/generator/procedural_generator.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/generator/procedural/identity_traits.h"
#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ProceduralGenerator, SameSpecRegeneratesBitIdenticallyAndSeedsDiffer) {
  const TestPipeline a = MakePipeline(ProceduralHeadShared(), 64, 42, 1);
  const TestPipeline b = MakePipeline(ProceduralHeadShared(), 64, 42, 2);
  const TestPipeline c = MakePipeline(ProceduralHeadShared(), 64, 43, 2);
  const auto& ma = a.identity->generated->maps.values;
  const auto& mb = b.identity->generated->maps.values;
  const auto& mc = c.identity->generated->maps.values;
  EXPECT_EQ(std::memcmp(ma.data(), mb.data(), ma.size() * sizeof(float)), 0);
  EXPECT_EQ(a.identity->generated->w_s, b.identity->generated->w_s);
  int differ = 0;
  for (size_t i = 0; i < ma.size(); ++i) differ += ma[i] != mc[i];
  EXPECT_GT(differ, static_cast<int>(ma.size() / 10)) << "another seed should be another person";
}

TEST(ProceduralGenerator, ExplicitLatentSelectsTheIdentity) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 32, 0);
  IdentitySpec spec;
  spec.z = {0.5f, -1.25f, 3.0f};
  auto x = p.generator->GenerateIdentity(spec, nullptr);
  auto y = p.generator->GenerateIdentity(spec, nullptr);
  spec.z[1] = -1.0f;
  auto z = p.generator->GenerateIdentity(spec, nullptr);
  ASSERT_TRUE(x.ok() && y.ok() && z.ok());
  EXPECT_EQ(x->maps.values, y->maps.values);
  EXPECT_NE(x->maps.values, z->maps.values);
}

// A seed identity's β is its drawn shape plus the spec's; with draw_shape off (a photo identity)
// it is the spec's β alone, zero-padded, while the paint still follows the seed.
TEST(ProceduralGenerator, DrawShapeOffKeepsTheSpecsBetaAlone) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 32, 0);
  const IdentitySpec drawn{.seed = 7, .beta = {0.5f, -0.25f}};
  IdentitySpec alone = drawn;
  alone.draw_shape = false;
  const GeneratedIdentity a = p.generator->GenerateIdentity(drawn, nullptr).value();
  const GeneratedIdentity b = p.generator->GenerateIdentity(alone, nullptr).value();
  ASSERT_EQ(b.beta.size(), static_cast<size_t>(p.rig->head->n_shape));
  for (size_t l = 0; l < b.beta.size(); ++l) EXPECT_EQ(b.beta[l], l < 2 ? drawn.beta[l] : 0.0f) << l;
  EXPECT_NE(a.beta, b.beta) << "seed 7 should draw a shape of its own";
  EXPECT_EQ(a.w_s, b.w_s);
}

TEST(ProceduralGenerator, RejectsMalformedSpecsNamingTheField) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 32, 0);
  IdentitySpec too_long;
  too_long.beta.assign(301, 0.0f);
  IdentitySpec nan_beta;
  nan_beta.beta = {0.0f, std::numeric_limits<float>::quiet_NaN()};
  IdentitySpec inf_z;
  inf_z.z = {std::numeric_limits<float>::infinity()};
  for (const auto& [spec, field] : {std::pair{too_long, "beta"}, {nan_beta, "beta[1]"}, {inf_z, "z[0]"}}) {
    auto r = p.generator->GenerateIdentity(spec, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(field), std::string::npos) << r.status();
  }
}

TEST(ProceduralGenerator, IdentityNeedsTheRigsMapResolution) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 32, 0);
  auto other = BuildAvatarRig(ProceduralHeadShared(), 64, 64);
  ASSERT_TRUE(other.ok());
  auto identity = CreateIdentity(**other, *p.generator, IdentitySpec{}, nullptr);
  ASSERT_FALSE(identity.ok());
  EXPECT_EQ(identity.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ProceduralGenerator, TraitsSurviveTheLatentRoundTrip) {
  for (uint64_t seed : {0ull, 1ull, 0xFFFFFFFFFFFFFFFFull}) {
    const IdentityTraits t = DrawIdentityTraits(seed);
    const IdentityTraits back = IdentityTraits::FromLatent(t.ToLatent());
    EXPECT_EQ(back.ToLatent(), t.ToLatent());
    EXPECT_EQ(back.noise_seed, t.noise_seed);
  }
}

// Runs the branch on `frame` with δA prefilled with NaN.
AttributeMaps BranchOutput(const TestPipeline& p, const FlameParams& frame) {
  FlameParams params = frame;
  params.shape = p.identity->generated->beta;
  LbsEngine lbs(*p.rig->head);
  PosedHead posed;
  lbs.Pose(params, posed);
  return RunExpressionBranch(p, params, posed, std::numeric_limits<float>::quiet_NaN());
}

TEST(ProceduralExpressionBranch, WritesEveryTexelOfTheMaskAndNothingElse) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 64, 1);
  FlameParams smile;
  smile.expr = {0, 1.0f};
  const AttributeMaps delta = BranchOutput(p, smile);
  int inside = 0;
  for (int t = 0; t < 64 * 64; ++t) {
    for (int c = 0; c < kAttrChannels; ++c) {
      if (p.rig->masks.face[t]) {
        ASSERT_TRUE(std::isfinite(delta.texel(t)[c])) << t;
      } else {
        ASSERT_TRUE(std::isnan(delta.texel(t)[c])) << "wrote outside M at texel " << t;
      }
    }
    inside += p.rig->masks.face[t];
  }
  EXPECT_GT(inside, 500);
}

// Mean colour offset (raw DC, green channel) over M's texels of one crease region.
double MeanCreaseShade(const TestPipeline& p, const AttributeMaps& delta, float y_lo, float y_hi, float x_max) {
  const FaceAnchors& a = p.generator->anchors();
  const UvBindings& b = *p.rig->map_bindings;
  double sum = 0;
  int n = 0;
  for (int g = 0; g < b.size(); ++g) {
    if (!p.rig->masks.face[b.texel[g]]) continue;
    const Vec3f q = a.ToHead(p.generator->template_positions()[g]);
    if (q.y() < y_lo || q.y() > y_hi || std::abs(q.x()) > x_max || q.z() < 0) continue;
    sum += std::min(0.0f, delta.texel(b.texel[g])[kAttrColor + 1]);
    ++n;
  }
  return n ? sum / n : 0.0;
}

TEST(ProceduralExpressionBranch, ForeheadLinesAppearWhenTheBrowsRise) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 128, 2);
  FlameParams raised;
  raised.expr.assign(kProceduralNumSemanticExpr, 0.0f);
  raised.expr[kExprBrowRaise] = 1.5f;
  const double neutral = MeanCreaseShade(p, BranchOutput(p, FlameParams{}), 0.5f, 0.9f, 0.5f);
  const double brows = MeanCreaseShade(p, BranchOutput(p, raised), 0.5f, 0.9f, 0.5f);
  EXPECT_GT(neutral, -1e-3);
  EXPECT_LT(brows, 5 * neutral - 0.01) << "creases darken the forehead";
}

TEST(ProceduralExpressionBranch, NasolabialFoldsDeepenWithASmile) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 128, 2);
  FlameParams smile;
  smile.expr.assign(kProceduralNumSemanticExpr, 0.0f);
  smile.expr[kExprSmile] = 1.5f;
  const double neutral = MeanCreaseShade(p, BranchOutput(p, FlameParams{}), -1.5f, -0.8f, 1.0f);
  const double smiling = MeanCreaseShade(p, BranchOutput(p, smile), -1.5f, -0.8f, 1.0f);
  EXPECT_LT(smiling, neutral - 0.005);
}

}  // namespace
}  // namespace gaia
