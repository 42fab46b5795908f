// The lift unit (core/avatar/lift.h), Eq. 7–9 with I'(V_T), against its twin LiftReference, and
// its re-lift bookkeeping: a frame's Gaussians do not depend on the frames before it.
#include "core/avatar/lift.h"

#include <cstring>

#include "core/avatar/avatar_reference.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Lift, TemplateGaussiansMatchTheReference) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 64, 6);
  const ComposedFrame c = ComposeRandomFrame(p, 4);
  const AttributeMaps& delta = c.delta;
  const AttributeMaps& mean = p.identity->generated->maps;
  const ComposedMaps& composed = c.composed;
  const PosedHead& posed = c.posed;
  TemplateGaussians templ(*p.identity, *p.rig);
  GaussianCloud cloud(p.rig->size(), 1);  // as the avatar starts it: the identity's s, o, SH
  cloud.scales = p.identity->lifted.scales;
  cloud.opacities = p.identity->lifted.opacities;
  cloud.sh = p.identity->lifted.sh;
  Lift(*p.rig, *p.identity, composed, p.generator->activation(), posed.v_posed, SkinningOptions{.rotate_sh = false},
       p.pool.get(), templ, cloud);
  const GaussianCloud want = LiftReference(ComposeMapsReference(mean, delta, p.rig->masks), *p.rig->bindings,
                                           posed.v_posed, p.generator->activation());
  double worst_p = 0, worst_s = 0, worst_q = 0, worst_o = 0, worst_sh = 0;
  for (int g = 0; g < want.size(); ++g) {
    for (int i = 0; i < 3; ++i) {
      worst_p = std::max(worst_p, double(std::abs(templ.positions[3 * g + i] - want.positions[3 * g + i])));
      worst_s = std::max(worst_s, std::abs(templ.lifted.scales[3 * g + i] - want.scales[3 * g + i]) /
                                      double(want.scales[3 * g + i]));
    }
    for (int i = 0; i < 4; ++i) {
      worst_q = std::max(worst_q, double(std::abs(templ.lifted.rotations[4 * g + i] - want.rotations[4 * g + i])));
    }
    worst_o = std::max(worst_o, double(std::abs(templ.lifted.opacities[g] - want.opacities[g])));
    for (int i = 0; i < kShDegree1Floats; ++i) {
      worst_sh = std::max(worst_sh, double(std::abs(templ.lifted.sh[12 * g + i] - want.sh[12 * g + i])));
      // What skinning passes through went into the frame's cloud too (SH: not rotated here).
      ASSERT_EQ(cloud.sh[12 * g + i], templ.lifted.sh[12 * g + i]) << g;
    }
    ASSERT_EQ(cloud.opacities[g], templ.lifted.opacities[g]) << g;
  }
  std::printf("lift vs reference: |Δμ_T| %.2e, scale %.2e, |Δq| %.2e, opacity %.2e, SH %.2e\n", worst_p, worst_s,
              worst_q, worst_o, worst_sh);
  // Measured: 1.5e-8 m, 0, 1.2e-7, 0, 0 (the same float activations; μ_T in double there).
  EXPECT_LT(worst_p, 1e-7);
  EXPECT_LT(worst_s, 1e-6);
  EXPECT_LT(worst_q, 1e-6);
  EXPECT_LT(worst_o, 1e-6);
  EXPECT_LT(worst_sh, 1e-6);
}

TEST(Lift, AFrameIsTheSameWhateverCameBefore) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 64, 7);
  SplitMix64 rng(5);
  FlameParams smile, neutral, other = RandomFrame(rng, *p.rig->head);
  smile.expr = {0, 1.3f, 0, 0.8f};
  smile.jaw_pose = {0.3f, 0, 0};
  for (SkinningOptions options : {SkinningOptions{}, SkinningOptions{.rotate_sh = false}}) {
    auto running = p.NewAvatar(options);
    for (const FlameParams* frame : {&smile, &neutral, &other, &neutral, &smile, &other}) {
      const GaussianCloud& got = running->Animate(*frame);
      const auto fresh_avatar = p.NewAvatar(options);
      const GaussianCloud& fresh = fresh_avatar->Animate(*frame);
      for (auto [x, y] : {std::pair{&got.positions, &fresh.positions}, {&got.rotations, &fresh.rotations},
                          {&got.scales, &fresh.scales}, {&got.opacities, &fresh.opacities}, {&got.sh, &fresh.sh}}) {
        ASSERT_EQ(std::memcmp(x->data(), y->data(), x->size() * sizeof(float)), 0);
      }
    }
  }
}

}  // namespace
}  // namespace gaia
