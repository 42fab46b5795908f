#include "core/avatar/compose.h"

#include "core/avatar/gaussian_chunk.h"

namespace gaia {
namespace {

// The first channel δA may change at a texel of M: every channel in the mouth, from the
// rotation on elsewhere (position and scale offsets are the mouth's only, Sec. 3.4.1–3.4.2).
int FirstComposedChannel(bool mouth) { return mouth ? 0 : kAttrRotation; }

}  // namespace

ComposedMaps::ComposedMaps(const AvatarRig& rig)
    : values(rig.mask_texels.size() * kAttrChannels), groups(rig.mask_texels.size()) {}

void ComposeMaps(const AttributeMaps& mean, const AttributeMaps& delta, const AvatarRig& rig, ThreadPool* pool,
                 ComposedMaps& out) {
  const std::vector<int>& texels = rig.mask_texels;
  const int n = static_cast<int>(texels.size());
  ForChunks(pool, n, kGaussianChunk, [&](int begin, int end) {
    for (int m = begin; m < end; ++m) {
      const int t = texels[m];
      const float* base = mean.texel(t);
      const float* d = delta.texel(t);
      float* a = out.values.data() + static_cast<size_t>(m) * kAttrChannels;
      const int first = FirstComposedChannel(rig.masks.mouth[t]);
      unsigned changed = 0;
      for (int c = 0; c < first; ++c) a[c] = base[c];
      for (int c = first; c < kAttrChannels; ++c) {
        a[c] = base[c] + d[c];
        if (d[c] != 0.0f) changed |= GroupOfChannel(c);
      }
      out.groups[m] = static_cast<uint8_t>(changed);
    }
  });
}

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

void ComposeAgora(const AttributeMaps& mean, const AttributeMaps& delta, const AvatarRig& rig,
                  const ActivationConstants& k, ThreadPool* pool, LiftedAttributes& out) {
  ForChunks(pool, rig.size(), kGaussianChunk, [&](int begin, int end) {
    float a[kAttrChannels], d[kAttrChannels];
    for (int g = begin; g < end; ++g) {
      SampleTaps(mean, rig.taps[g], a);
      SampleTaps(delta, rig.taps[g], d);
      ComposeAgoraGaussian(a, d, k, g, out);
    }
  });
}

}  // namespace gaia
