#include "core/avatar/lift.h"

#include "core/avatar/gaussian_chunk.h"

namespace gaia {
namespace {

// a = I(A, t) for the 22 raw channels (Eq. 7), with A the composed value on the texels of M and
// Ā elsewhere; returns the attribute groups δA changed under the taps.
unsigned SampleComposed(const AttributeMaps& mean, const ComposedMaps& composed, const std::vector<int>& mask_slot,
                        const BilinearTaps& taps, float* a) {
  for (int c = 0; c < kAttrChannels; ++c) a[c] = 0.0f;
  unsigned changed = 0;
  for (int t = 0; t < 4; ++t) {
    const float w = taps.weight[t];
    if (w == 0.0f) continue;
    const int slot = mask_slot[taps.texel[t]];
    const float* texel = mean.texel(taps.texel[t]);
    if (slot >= 0) {
      texel = composed.values.data() + static_cast<size_t>(slot) * kAttrChannels;
      changed |= composed.groups[slot];
    }
    for (int c = 0; c < kAttrChannels; ++c) a[c] += w * texel[c];
  }
  return changed;
}

// The groups of slot g that skinning passes through unchanged, from the template to the frame.
void PassThrough(const LiftedAttributes& lifted, unsigned groups, bool sh, int g, GaussianCloud& cloud) {
  if (groups & kGroupScale) {
    for (int i = 0; i < 3; ++i) cloud.scales[3 * g + i] = lifted.scales[3 * g + i];
  }
  if (groups & kGroupOpacity) cloud.opacities[g] = lifted.opacities[g];
  if (sh && (groups & (kGroupColorDc | kGroupColorRest))) {
    for (int i = 0; i < kShDegree1Floats; ++i) cloud.sh[12 * g + i] = lifted.sh[12 * g + i];
  }
}

}  // namespace

TemplateGaussians::TemplateGaussians(const Identity& identity, const AvatarRig& rig)
    : positions(3 * static_cast<size_t>(rig.size())),
      lifted(identity.lifted),
      relifted(rig.expression_gaussians.size(), 0) {}

TemplateGaussians::TemplateGaussians(const LiftedAttributes& lift)
    : positions(3 * static_cast<size_t>(lift.size())), lifted(lift) {}

void Lift(const AvatarRig& rig, const Identity& identity, const ComposedMaps& composed, const ActivationConstants& k,
          const Points3f& v_t, const SkinningOptions& skinning, ThreadPool* pool, TemplateGaussians& templ,
          GaussianCloud& cloud) {
  // Eq. 7–8 (and 9's offset) where A differs from Ā.
  const AttributeMaps& mean = identity.generated->maps;
  const std::vector<int>& list = rig.expression_gaussians;
  ForChunks(pool, static_cast<int>(list.size()), kGaussianChunk, [&](int begin, int end) {
    float a[kAttrChannels];
    for (int n = begin; n < end; ++n) {
      const int g = list[n];
      const unsigned changed = SampleComposed(mean, composed, rig.mask_slot, rig.taps[g], a);
      const unsigned restored = templ.relifted[n] & ~changed;
      ActivateGroups(a, k, changed, g, templ.lifted);
      CopyGroups(identity.lifted, restored, g, templ.lifted);
      PassThrough(templ.lifted, changed | restored, !skinning.rotate_sh, g, cloud);
      templ.relifted[n] = static_cast<uint8_t>(changed);
    }
  });
  // Eq. 9: μ_T = I'(V_T) + γ_p·tanh(I(A_p, t)), every Gaussian.
  TemplatePositions(*rig.bindings, v_t, templ.lifted.offsets, pool, templ.positions);
}

void TemplatePositions(const UvBindings& b, const Points3f& v_t, const std::vector<float>& offsets, ThreadPool* pool,
                       std::vector<float>& positions) {
  ForChunks(pool, b.size(), kGaussianChunk, [&](int begin, int end) {
    for (int g = begin; g < end; ++g) {
      const Eigen::Vector3i& v = b.vertices[g];
      const Vec3f& w = b.bary[g];
      const Vec3f mu_t = w[0] * v_t.row(v[0]).transpose() + w[1] * v_t.row(v[1]).transpose() +
                         w[2] * v_t.row(v[2]).transpose() + Eigen::Map<const Vec3f>(offsets.data() + 3 * g);
      for (int i = 0; i < 3; ++i) positions[3 * g + i] = mu_t[i];
    }
  });
}

}  // namespace gaia
