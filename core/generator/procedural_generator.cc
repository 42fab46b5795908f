#include "core/generator/procedural_generator.h"

#include <cmath>
#include <cstring>

#include "absl/strings/str_format.h"
#include "core/generator/procedural/appearance_painter.h"
#include "core/generator/procedural/baked_light.h"
#include "core/generator/procedural/expression_creases.h"
#include "core/generator/procedural/identity_shape.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/generator/procedural/lid_edges.h"
#include "core/generator/procedural/shaped_vertices.h"
#include "core/head/flame_params.h"
#include "core/render/sh.h"
#include "core/util/parallel.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

// Texels an eyelid moves further than this (head units, ≈ 0.5 mm) are the shut lid's.
constexpr float kShutLidTravel = 0.008f;
// A shut-lid Gaussian's extent across its lid (σ along the v-axis) is at most this share of its
// distance to the lid's free edge on the shut head, and at least kShutLidMinFactor texels.
constexpr float kLidEdgeClearance = 0.4f;
constexpr float kShutLidMinFactor = 0.5f;

std::vector<float> TexelOcclusion(const UvBindings& b, const std::vector<float>& vertex_occlusion) {
  std::vector<float> out(b.size());
  for (int g = 0; g < b.size(); ++g) {
    float o = 0;
    for (int k = 0; k < 3; ++k) o += b.bary[g][k] * vertex_occlusion[b.vertices[g][k]];
    out[g] = o;
  }
  return out;
}

// Painted attributes → the 22 raw channels of attribute_maps.h.
void WriteRaw(const PaintedGaussian& paint, const TexelSample& texel, const Vec2f& spacing,
              const ActivationConstants& k, float* raw) {
  const Vec3f& n = texel.normal;
  const float light = 1.0f + paint.shading * (BakedLight(n) * texel.occlusion - 1.0f);
  const Vec3f lit = paint.albedo * light;
  // SH band 1 adds −h·(d·n): brighter where the surface faces the camera (d = view direction);
  // the albedo's sheen plus the surface's white reflection of the same light.
  const Vec3f h = paint.sheen * lit + Vec3f::Constant(paint.specular * light);
  const Vec3f dc = lit - 0.6f * h;
  for (int c = 0; c < 3; ++c) {
    raw[kAttrColor + c] = InverseColorDc(dc[c], k);
    raw[kAttrColor + 3 + c] = InverseColorCoefficient(h[c] * n.y() / kShC1, k);
    raw[kAttrColor + 6 + c] = InverseColorCoefficient(-h[c] * n.z() / kShC1, k);
    raw[kAttrColor + 9 + c] = InverseColorCoefficient(h[c] * n.x() / kShC1, k);
  }
  const bool custom_axis = paint.first_axis.squaredNorm() > 0;
  const Vec3f a1 = custom_axis ? paint.first_axis : texel.tangent;
  const Vec3f a2 = n.cross(a1).normalized();
  const float s1 = custom_axis ? spacing.maxCoeff() : spacing.x();
  const float s2 = custom_axis ? spacing.maxCoeff() : spacing.y();
  const float limit = std::min(paint.max_scale, 0.9f * std::exp(-k.scale_max));
  const Vec3f scale(std::min(limit, paint.scale_factor.x() * s1), std::min(limit, paint.scale_factor.y() * s2),
                    std::min(limit, paint.scale_factor.z() * spacing.minCoeff()));
  Mat3f frame;
  frame << a1, a2, n;
  const Vec3f rotation = InverseRotation(Eigen::Quaternionf(frame), k);
  for (int i = 0; i < 3; ++i) {
    raw[kAttrPosition + i] = InversePositionOffset(paint.offset[i], k);
    raw[kAttrScale + i] = InverseScale(std::max(scale[i], 1e-6f), k);
    raw[kAttrRotation + i] = rotation[i];
  }
  raw[kAttrOpacity] = InverseOpacity(paint.opacity, k);
}

uint64_t SeedOfLatent(const std::vector<float>& z) {
  uint64_t h = 0xC0FFEEull;
  for (float v : z) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof(bits));
    h = (h ^ bits) * 0x100000001B3ull;
  }
  return h;
}

absl::Status ValidateSpec(const IdentitySpec& spec, const HeadModel& head) {
  if (static_cast<int>(spec.beta.size()) > head.n_shape) {
    return absl::InvalidArgumentError(
        absl::StrFormat("beta: %d values, the model has at most %d", spec.beta.size(), head.n_shape));
  }
  for (size_t i = 0; i < spec.beta.size(); ++i) {
    if (!std::isfinite(spec.beta[i]) || std::abs(spec.beta[i]) > kMaxCoefficient) {
      return absl::InvalidArgumentError(
          absl::StrFormat("beta[%d]: must be finite with |value| ≤ %g", i, kMaxCoefficient));
    }
  }
  for (size_t i = 0; i < spec.z.size(); ++i) {
    if (!std::isfinite(spec.z[i])) return absl::InvalidArgumentError(absl::StrFormat("z[%d]: not finite", i));
  }
  return absl::OkStatus();
}

}  // namespace

ProceduralGenerator::ProceduralGenerator(std::shared_ptr<const AvatarRig> rig) : rig_(std::move(rig)) {
  const HeadModel& head = *rig_->head;
  const UvBindings& b = *rig_->map_bindings;
  anchors_ = ComputeFaceAnchors(head);
  regions_ = ClassifyTexels(head, b);
  template_surface_ = ComputeTexelSurface(head, b, head.v_template);
  const Points3f shut = head.has_eyelids() ? Points3f(head.v_template + head.l_eyelid + head.r_eyelid) : head.v_template;
  lids_closed_ = ComputeTexelSurface(head, b, shut).position;
  occlusion_ = TexelOcclusion(b, VertexOcclusion(head, head.v_template));
  shut_occlusion_ = TexelOcclusion(b, VertexOcclusion(head, shut));
  shut_lid_.resize(b.size());
  for (int g = 0; g < b.size(); ++g) {
    shut_lid_[g] = (lids_closed_[g] - template_surface_.position[g]).norm() > kShutLidTravel * anchors_.unit;
  }
  shut_edge_distance_ = LidEdgeDistances(head, shut, lids_closed_);
  for (int g = 0; g < b.size(); ++g) {
    if (!rig_->masks.face[b.texel[g]]) continue;
    mask_gaussians_.push_back(g);
    std::array<CreasePattern, kMaxCreases> patterns;
    crease_counts_.push_back(CreasesAt(anchors_, template_surface_.position[g], template_surface_.normal[g],
                                       regions_.part[g] == TexelPart::kLips, patterns));
    creases_.push_back(patterns);
  }
}

IdentityTraits WithPhotoAppearance(IdentityTraits t, const std::optional<IdentitySpec::PhotoAppearance>& photo) {
  if (!photo) return t;
  t.skin = Vec3f(photo->skin[0], photo->skin[1], photo->skin[2]);
  if (photo->hair_seen) {
    t.hair = Vec3f(photo->hair[0], photo->hair[1], photo->hair[2]);
    t.brow = 0.8f * t.hair;
    if (t.hair_style == HairStyle::kReceding) t.hairline -= kRecedingHairlineRise;
    if (t.hair_style == HairStyle::kReceding || t.hair_style == HairStyle::kBald) t.hair_style = HairStyle::kShort;
  }
  t.beard = BeardStyle::kNone;
  t.stubble = 0;
  return t;
}

absl::StatusOr<GeneratedIdentity> ProceduralGenerator::GenerateIdentity(const IdentitySpec& spec,
                                                                        ThreadPool* pool) const {
  const HeadModel& head = *rig_->head;
  RETURN_IF_ERROR(ValidateSpec(spec, head));
  const uint64_t seed = spec.z.empty() ? spec.seed : SeedOfLatent(spec.z);
  const IdentityTraits traits = WithPhotoAppearance(DrawIdentityTraits(seed), spec.photo_appearance);
  GeneratedIdentity out;
  // The seed's face, moved by the spec's β; or the spec's β alone (a photo's fitted shape).
  out.beta = spec.draw_shape ? DrawIdentityShape(head, traits, seed) : std::vector<float>(head.n_shape, 0.0f);
  for (size_t k = 0; k < spec.beta.size(); ++k) {
    out.beta[k] = Clamp(out.beta[k] + spec.beta[k], -kMaxCoefficient, kMaxCoefficient);
  }
  out.w_s = traits.ToLatent();
  const UvBindings& b = *rig_->map_bindings;
  const Points3f shaped = ShapedVertices(head, out.beta);
  TexelSurface surface = ComputeTexelSurface(head, b, shaped);
  UseTriangleFrames(head, b, shaped, shut_lid_, surface);
  // The shut lid's Gaussians are sized for the shut surface (shut_lids.h).
  const Points3f shut = head.has_eyelids() ? Points3f(shaped + head.l_eyelid + head.r_eyelid) : shaped;
  const AppearancePainter painter(anchors_, traits);
  // Static (identity) creases: the expression lines an older face keeps at rest.
  std::vector<float> rest_crease(b.size(), 0.0f);
  for (size_t m = 0; m < mask_gaussians_.size(); ++m) {
    for (int c = 0; c < crease_counts_[m]; ++c) {
      rest_crease[mask_gaussians_[m]] += creases_[m][c].profile * creases_[m][c].weight;
    }
  }
  out.maps = AttributeMaps(b.resolution);
  ForChunks(pool, b.size(), 1024, [&](int begin, int end) {
    for (int g = begin; g < end; ++g) {
      TexelSample texel;
      texel.part = regions_.part[g];
      texel.lips_share = regions_.lips_share[g];
      texel.template_position = template_surface_.position[g];
      texel.lids_closed_position = lids_closed_[g];
      texel.normal = surface.normal[g];
      texel.tangent = surface.tangent[g];
      texel.occlusion = occlusion_[g];
      texel.spacing = surface.spacing[g];
      PaintedGaussian paint = painter.Paint(texel);
      paint.albedo *= 1.0f + 0.2f * traits.age * traits.age * rest_crease[g];
      const Vec2f spacing = shut_lid_[g] ? TexelSpacing(head, b, shut, g) : surface.spacing[g];
      if (shut_lid_[g] && spacing.y() > 0) {
        const float edge = kLidEdgeClearance * shut_edge_distance_[g] / spacing.y();
        paint.scale_factor.y() = std::min(paint.scale_factor.y(), std::max(edge, kShutLidMinFactor));
      }
      WriteRaw(paint, texel, spacing, activation_, out.maps.texel(b.texel[g]));
    }
  });
  return out;
}

std::unique_ptr<ExpressionBranch> ProceduralGenerator::NewExpressionBranch(
    std::shared_ptr<const GeneratedIdentity> identity) const {
  return std::make_unique<ExpressionCreases>(*this, std::move(identity));
}

}  // namespace gaia
