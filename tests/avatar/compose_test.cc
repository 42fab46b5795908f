// The compose unit (core/avatar/compose.h), Eq. 6, against its twin ComposeMapsReference: the
// composed texels of M equal the reference maps bit for bit, and each texel's groups are those
// δA changed there.
#include "core/avatar/compose.h"

#include "core/avatar/avatar_reference.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Compose, MaskTexelsEqualTheReferenceMapsBitForBit) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 64, 5);
  const ComposedFrame c = ComposeRandomFrame(p, 3);
  const AttributeMaps& delta = c.delta;
  const AttributeMaps& mean = p.identity->generated->maps;
  const ComposedMaps& composed = c.composed;
  const AttributeMaps want = ComposeMapsReference(mean, delta, p.rig->masks);

  ASSERT_FALSE(p.rig->mask_texels.empty());
  int changed_texels = 0;
  for (size_t m = 0; m < p.rig->mask_texels.size(); ++m) {
    const int t = p.rig->mask_texels[m];
    ASSERT_EQ(p.rig->mask_slot[t], static_cast<int>(m));
    unsigned groups = 0;
    for (int c = 0; c < kAttrChannels; ++c) {
      ASSERT_EQ(composed.values[m * kAttrChannels + c], want.texel(t)[c]) << "texel " << t << " channel " << c;
      const bool allowed = c >= kAttrRotation || p.rig->masks.mouth[t];
      if (allowed && delta.texel(t)[c] != 0.0f) groups |= GroupOfChannel(c);
    }
    ASSERT_EQ(composed.groups[m], groups) << "texel " << t;
    changed_texels += groups != 0;
  }
  EXPECT_GT(changed_texels, 0) << "the expression branch changed nothing";
  for (int t = 0; t < mean.resolution * mean.resolution; ++t) {
    EXPECT_EQ(p.rig->mask_slot[t] >= 0, p.rig->masks.face[t] != 0) << t;
  }
}

}  // namespace
}  // namespace gaia
