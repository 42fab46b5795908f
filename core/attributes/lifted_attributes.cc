#include "core/attributes/lifted_attributes.h"

#include <algorithm>

namespace gaia {

unsigned GroupOfChannel(int c) {
  if (c < kAttrScale) return kGroupPosition;
  if (c < kAttrRotation) return kGroupScale;
  if (c < kAttrColor) return kGroupRotation;
  if (c < kAttrColor + 3) return kGroupColorDc;
  if (c < kAttrOpacity) return kGroupColorRest;
  return kGroupOpacity;
}

void ActivateGroups(const float* a, const ActivationConstants& k, unsigned groups, int g, LiftedAttributes& out) {
  if (groups & kGroupPosition) {
    const Vec3f offset = ActivatePositionOffset(a + kAttrPosition, k);
    for (int i = 0; i < 3; ++i) out.offsets[3 * g + i] = offset[i];
  }
  if (groups & kGroupScale) {
    const Vec3f scale = ActivateScale(a + kAttrScale, k);
    for (int i = 0; i < 3; ++i) out.scales[3 * g + i] = scale[i];
  }
  if (groups & kGroupRotation) {
    const Eigen::Vector4f q = ActivateRotation(a + kAttrRotation, k);
    for (int i = 0; i < 4; ++i) out.rotations[4 * g + i] = q[i];
  }
  float* sh = out.sh.data() + kShDegree1Floats * static_cast<size_t>(g);
  if (groups & kGroupColorDc) ActivateColor(a + kAttrColor, sh, 0, 3, k);
  if (groups & kGroupColorRest) ActivateColor(a + kAttrColor, sh, 3, 9, k);
  if (groups & kGroupOpacity) out.opacities[g] = ActivateOpacity(a[kAttrOpacity], k);
}

void CopyGroups(const LiftedAttributes& from, unsigned groups, int g, LiftedAttributes& to) {
  auto copy = [g](const std::vector<float>& src, std::vector<float>& dst, int stride, int first, int count) {
    std::copy_n(src.begin() + static_cast<ptrdiff_t>(g) * stride + first, count,
                dst.begin() + static_cast<ptrdiff_t>(g) * stride + first);
  };
  if (groups & kGroupPosition) copy(from.offsets, to.offsets, 3, 0, 3);
  if (groups & kGroupScale) copy(from.scales, to.scales, 3, 0, 3);
  if (groups & kGroupRotation) copy(from.rotations, to.rotations, 4, 0, 4);
  if (groups & kGroupColorDc) copy(from.sh, to.sh, kShDegree1Floats, 0, 3);
  if (groups & kGroupColorRest) copy(from.sh, to.sh, kShDegree1Floats, 3, 9);
  if (groups & kGroupOpacity) to.opacities[g] = from.opacities[g];
}

void SampleTaps(const AttributeMaps& maps, const BilinearTaps& taps, float* a) {
  for (int c = 0; c < kAttrChannels; ++c) a[c] = 0.0f;
  for (int t = 0; t < 4; ++t) {
    const float w = taps.weight[t];
    if (w == 0.0f) continue;
    const float* texel = maps.texel(taps.texel[t]);
    for (int c = 0; c < kAttrChannels; ++c) a[c] += w * texel[c];
  }
}

}  // namespace gaia
