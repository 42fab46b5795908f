#include "core/attributes/composition.h"

namespace gaia {

void ComposeAgoraGaussian(const float* a, const float* d, const ActivationConstants& k, int g, LiftedAttributes& out) {
  const Vec3f offset =
      ActivatePositionOffset(a + kAttrPosition, k) + kAgoraDeformPositionScale * ActivatePositionOffset(d + kAttrPosition, k);
  const Vec3f sa = ActivateScale(a + kAttrScale, k), sd = ActivateScale(d + kAttrScale, k);
  const Eigen::Vector4f qa = ActivateRotation(a + kAttrRotation, k), qd = ActivateRotation(d + kAttrRotation, k);
  const Eigen::Quaternionf q =
      (Eigen::Quaternionf(qa[0], qa[1], qa[2], qa[3]) * Eigen::Quaternionf(qd[0], qd[1], qd[2], qd[3])).normalized();
  for (int i = 0; i < 3; ++i) {
    out.offsets[3 * g + i] = offset[i];
    out.scales[3 * g + i] = sa[i] * sd[i];
  }
  float* r = out.rotations.data() + 4 * static_cast<size_t>(g);
  r[0] = q.w();
  r[1] = q.x();
  r[2] = q.y();
  r[3] = q.z();
  out.opacities[g] = ActivateOpacity(a[kAttrOpacity] + d[kAttrOpacity], k);
  ActivateColor(a + kAttrColor, out.sh.data() + kShDegree1Floats * static_cast<size_t>(g), k);
}

}  // namespace gaia
