#include "core/generator/procedural/expression_creases.h"

#include <cmath>

#include "core/generator/procedural/identity_traits.h"
#include "core/generator/procedural/shaped_vertices.h"
#include "core/generator/procedural/texel_surface.h"
#include "core/head/lbs.h"
#include "core/render/sh.h"
#include "core/util/parallel.h"

namespace gaia {
namespace {

float Area(const Eigen::Matrix<float, 3, 2>& j) { return j.col(0).cross(j.col(1)).norm(); }

float Sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

constexpr float kStrainDeadZone = 1e-3f;  // relative area change below which skin is unstrained
}  // namespace

ExpressionCreases::ExpressionCreases(const ProceduralGenerator& generator,
                                     std::shared_ptr<const GeneratedIdentity> identity)
    : generator_(generator), identity_(std::move(identity)) {
  const AvatarRig& rig = generator.rig();
  const HeadModel& head = *rig.head;
  const UvBindings& b = *rig.map_bindings;
  const ActivationConstants& k = generator.activation();
  depth_ = 0.55f + 0.9f * IdentityTraits::FromLatent(identity_->w_s).age;
  const Points3f neutral = ShapedVertices(head, identity_->beta);
  const std::vector<int>& mask = generator.mask_gaussians();
  for (size_t m = 0; m < mask.size(); ++m) {
    const int g = mask[m];
    Texel t;
    t.texel = b.texel[g];
    t.face = b.face[g];
    const float* a = identity_->maps.texel(t.texel);
    for (int c = 0; c < 3; ++c) {
      const float th = std::tanh(a[kAttrColor + c]);
      t.colour[c] = kShC0 * (th * (1.0f + 2.0f * k.color_overshoot) - k.color_overshoot) * (0.5f / kShC0) + 0.5f;
      t.colour_slope[c] = std::max(0.05f, 0.5f * (1.0f + 2.0f * k.color_overshoot) * (1.0f - th * th));
    }
    for (int c = 0; c < 2; ++c) {
      t.scale_slope[c] = std::max(0.05f, Sigmoid(-(a[kAttrScale + c] - k.scale_init) - k.scale_max));
    }
    const Eigen::Matrix<float, 3, 2> j = FaceUvJacobian(head, neutral, t.face);
    t.neutral_area = Area(j);
    t.mouth = rig.masks.mouth[t.texel] != 0;
    const TexelPart part = generator.regions().part[g];
    t.cavity = part == TexelPart::kMouthInterior || part == TexelPart::kTeeth;
    t.first_crease = static_cast<int>(creases_.size());
    t.crease_count = 0;
    // Axis in UV units: the least-squares preimage of the 3D axis, normalized on the neutral head.
    const Eigen::Matrix2f normal_eq = j.transpose() * j;
    if (std::abs(normal_eq.determinant()) > 1e-20f) {
      for (int c = 0; c < generator.crease_counts()[m]; ++c) {
        const CreasePattern& p = generator.creases()[m][c];
        Vec2f axis_uv = normal_eq.inverse() * (j.transpose() * p.axis);
        const float len = (j * axis_uv).norm();
        if (!(len > 1e-9f)) continue;
        creases_.push_back({axis_uv / len, p.profile * p.weight});
        ++t.crease_count;
      }
    }
    texels_.push_back(t);
  }
  for (auto& [m, lid] : ShutLidTexels(generator, *identity_, neutral)) {
    texels_[m].shut_lid = static_cast<int>(shut_lids_.size());
    shut_lids_.push_back(lid);
  }
}

void ExpressionCreases::Generate(const ExpressionInput& input, AttributeMaps& delta) {
  const HeadModel& head = *generator_.rig().head;
  const Points3f& v = input.posed->vertices;
  const float jaw_open = SmoothStep(0.02f, 0.35f, input.jaw_pose[0]);
  const ActivationConstants& k = generator_.activation();
  ForChunks(input.pool, static_cast<int>(texels_.size()), 2048, [&](int begin, int end) {
    for (int n = begin; n < end; ++n) {
      const Texel& t = texels_[n];
      float* d = delta.texel(t.texel);
      for (int c = 0; c < kAttrChannels; ++c) d[c] = 0.0f;
      if (t.neutral_area <= 0) continue;
      const Eigen::Matrix<float, 3, 2> j = FaceUvJacobian(head, v, t.face);
      float shade = 0;  // relative colour change
      for (int c = 0; c < t.crease_count; ++c) {
        const Crease& crease = creases_[t.first_crease + c];
        const float compression = std::max(0.0f, 1.0f - (j * crease.axis_uv).norm());
        shade += 0.4f * depth_ * crease.profile * SmoothStep(0.01f, 0.14f, compression);
      }
      // Area change under 0.1% is rounding (LBS sums the shape blendshapes in another order than
      // the neutral head here), not strain: the neutral frame must equal the identity's lift.
      const float raw_ratio = Area(j) / t.neutral_area;
      const float area_ratio = std::abs(raw_ratio - 1.0f) < kStrainDeadZone ? 1.0f : raw_ratio;
      shade += Clamp(0.25f * (area_ratio - 1.0f), -0.07f, 0.05f);
      if (t.cavity) shade += 0.18f * jaw_open;
      for (int c = 0; c < 3; ++c) d[kAttrColor + c] = shade * t.colour[c] / t.colour_slope[c];
      if (t.shut_lid >= 0) TurnShutLid(shut_lids_[t.shut_lid], input.eyelids, shade, k, d);
      if (t.mouth && area_ratio > 1.0f) {
        const float grow = 0.35f * std::log(std::min(area_ratio, 2.5f));  // per tangent axis
        for (int c = 0; c < 2; ++c) d[kAttrScale + c] = grow / t.scale_slope[c];
      }
    }
  });
}

}  // namespace gaia
