// The skin unit (core/avatar/skin.h), Eq. 10, against its twin SkinReference on the same template
// Gaussians and posed head: positions, orientations (polar factor of the blended transform) and
// rotated SH band 1, with barycentric and nearest-vertex blend weights.
#include "core/avatar/skin.h"

#include "core/avatar/avatar_reference.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Skin, MatchesTheReferenceOnTheSameTemplate) {
  for (const auto& head : {ProceduralHeadShared(), SyntheticFlameHead()}) {
    const TestPipeline p = MakePipeline(head, 48, 8);
    const ComposedFrame c = ComposeRandomFrame(p, 6);
    const FlameParams& frame = c.frame;
    const PosedHead& posed = c.posed;
    const ComposedMaps& composed = c.composed;
    TemplateGaussians templ(*p.identity, *p.rig);
    GaussianCloud cloud(p.rig->size(), 1);
    cloud.scales = p.identity->lifted.scales;
    cloud.opacities = p.identity->lifted.opacities;
    cloud.sh = p.identity->lifted.sh;
    Lift(*p.rig, *p.identity, composed, p.generator->activation(), posed.v_posed, {}, p.pool.get(), templ, cloud);
    GaussianCloud templ_cloud(p.rig->size(), 1);
    templ_cloud.positions = templ.positions;
    templ_cloud.rotations = templ.lifted.rotations;
    templ_cloud.scales = templ.lifted.scales;
    templ_cloud.opacities = templ.lifted.opacities;
    templ_cloud.sh = templ.lifted.sh;
    for (SkinningOptions options : {SkinningOptions{}, SkinningOptions{.nearest_blendweight = true}}) {
      Skin(*p.rig, templ, posed, frame, options, p.pool.get(), cloud);
      const GaussianCloud want = SkinReference(templ_cloud, *head, *p.rig->bindings, posed, frame, options);
      double worst_p = 0, worst_sh = 0, worst_q = 0;
      for (int g = 0; g < want.size(); ++g) {
        for (int i = 0; i < 3; ++i) {
          worst_p = std::max(worst_p, double(std::abs(cloud.positions[3 * g + i] - want.positions[3 * g + i])));
        }
        float dot = 0;
        for (int i = 0; i < 4; ++i) dot += cloud.rotations[4 * g + i] * want.rotations[4 * g + i];
        worst_q = std::max(worst_q, 1.0 - std::abs(dot));
        for (int i = 0; i < kShDegree1Floats; ++i) {
          worst_sh = std::max(worst_sh, double(std::abs(cloud.sh[12 * g + i] - want.sh[12 * g + i])));
        }
        ASSERT_EQ(cloud.scales[3 * g], want.scales[3 * g]) << "scales pass through";
      }
      std::printf("skin vs reference (%s): |Δμ| %.2e, 1−|q·q'| %.2e, SH %.2e\n",
                  options.nearest_blendweight ? "nearest" : "barycentric", worst_p, worst_q, worst_sh);
      // Measured: ≤ 3e-8 m, 1.2e-7, 6e-8 (float against double; Newton against SVD polar factors).
      EXPECT_LT(worst_p, 2e-7);
      EXPECT_LT(worst_q, 1e-6);
      EXPECT_LT(worst_sh, 1e-6);
    }
  }
}

}  // namespace
}  // namespace gaia
