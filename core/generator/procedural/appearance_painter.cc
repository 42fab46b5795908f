#include "core/generator/procedural/appearance_painter.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace gaia {
namespace {


float Blob(float dx, float dy, float radius_sq) { return std::exp(-(dx * dx + dy * dy) / radius_sq); }

// Piecewise-linear interpolation through (x, y) knots sorted by x.
template <size_t N>
float Knots(const std::array<std::pair<float, float>, N>& k, float x) {
  if (x <= k[0].first) return k[0].second;
  for (size_t i = 1; i < N; ++i) {
    if (x <= k[i].first) {
      const float t = (x - k[i - 1].first) / (k[i].first - k[i - 1].first);
      return k[i - 1].second + t * (k[i].second - k[i - 1].second);
    }
  }
  return k[N - 1].second;
}

Vec3f TangentPart(const Vec3f& v, const Vec3f& n) { return v - n * n.dot(v); }

// Height of the brow's centre line (head units above the eye centres) at t ∈ [0, 1] from its
// inner end to its tail: an arch peaking at t = 0.62, the tail level with the inner end or a
// little above it (a tail that drops reads as a sad brow). At the mean
// arch (0.6) it is the line the procedural head's landmarks 17–26 lie on (procedural_landmarks.cc).
float BrowCentre(float t, float arch) {
  return 0.34f + 0.117f * arch * (1.0f - Square((t - 0.62f) / 0.62f)) + 0.01f * t;
}

}  // namespace

AppearancePainter::AppearancePainter(const FaceAnchors& anchors, const IdentityTraits& traits)
    : anchors_(anchors), traits_(traits), noise_(traits.noise_seed) {
  head_centre_ = Vec3f(anchors.origin.x(), anchors.origin.y(), anchors.ears.z());
  const Vec3f crown_from_ears(0, 1.5f, -0.5f);  // in units
  crown_ = anchors.ears + crown_from_ears * anchors.unit;
  crown_axis_ = crown_from_ears.normalized();
  crown_side_ = crown_axis_.cross(Vec3f::UnitX());
}

PaintedGaussian AppearancePainter::Paint(const TexelSample& texel) const {
  const Vec3f q = anchors_.ToHead(texel.template_position);
  switch (texel.part) {
    case TexelPart::kLeftEyeball: return PaintEyeball(texel, 0);
    case TexelPart::kRightEyeball: return PaintEyeball(texel, 1);
    case TexelPart::kTeeth: return PaintTeeth(texel, q);
    case TexelPart::kMouthInterior: return PaintMouth(q);
    case TexelPart::kHair: { PaintedGaussian none; none.opacity = 0.0f; return none; }
    default: break;
  }
  PaintedGaussian out = PaintSurface(texel, q);
  if (texel.part == TexelPart::kSkin) PaintBrows(texel, q, out);
  if (texel.part == TexelPart::kSkin || texel.part == TexelPart::kNeck) PaintBeard(texel, q, out);
  if (texel.part == TexelPart::kSkin || texel.part == TexelPart::kScalp || texel.part == TexelPart::kNeck || texel.part == TexelPart::kTorso) {
    PaintHair(texel, q, out);
  }
  return out;
}

PaintedGaussian AppearancePainter::PaintSurface(const TexelSample& texel, const Vec3f& q) const {
  const Vec3f& p = texel.template_position;
  const float u = anchors_.unit;
  PaintedGaussian out;
  Vec3f albedo = traits_.skin * (1.0f + 0.07f * noise_.Fbm(p * 35.0f, 3));
  const float front = SmoothStep(-0.2f, 0.4f, texel.normal.z());
  // Redness: cheeks, nose tip, ears.
  const Vec3f nose = anchors_.ToHead(anchors_.nose_tip);
  float red = Blob(std::abs(q.x()) - 0.72f, q.y() + 0.55f, 0.09f) * front +
              0.8f * Blob(q.x() - nose.x(), q.y() - nose.y(), 0.05f) * front;
  if (texel.part == TexelPart::kEar) red = 0.7f;
  albedo = albedo.cwiseProduct(Vec3f::Ones() + traits_.redness * std::min(red, 1.0f) * Vec3f(0.05f, -0.13f, -0.11f));
  // Under-eye shadow, deeper with age.
  const float under_eye = Blob(std::abs(q.x()) - 0.5f, q.y() + 0.3f, 0.025f) * front;
  albedo = albedo.cwiseProduct(Vec3f::Ones() - (0.06f + 0.06f * traits_.age) * under_eye * Vec3f(1.0f, 1.1f, 0.8f));
  // Pores and fine texture on the face.
  albedo *= 1.0f + 0.045f * traits_.pores * noise_.At(p * 1100.0f) * front;
  // Freckles across the nose and cheeks.
  if (traits_.freckles > 0) {
    const float band = Blob(std::abs(q.x()) - 0.4f, q.y() + 0.45f, 0.25f) * front;
    const float spot = noise_.At(p * 900.0f + Vec3f(3.7f, 1.3f, 8.1f));
    const float freckle = SmoothStep(0.62f - 0.4f * traits_.freckles * band, 0.7f - 0.4f * traits_.freckles * band, spot);
    albedo = Lerp(albedo, albedo.cwiseProduct(Vec3f(0.8f, 0.68f, 0.58f)), freckle * band);
  }
  // Beard shadow: upper lip, chin, jaw and under the chin.
  if (traits_.stubble > 0 && texel.part != TexelPart::kEar) {
    const float azimuth = std::abs(std::atan2(p.x() - head_centre_.x(), p.z() - head_centre_.z()));
    const float area = SmoothStep(-0.78f, -1.0f, q.y()) * (1.0f - SmoothStep(1.05f, 1.3f, azimuth)) *
                       (1.0f - SmoothStep(-2.4f, -2.9f, q.y())) *
                       (1.0f - texel.lips_share);
    const float density = traits_.stubble * area * (0.65f + 0.35f * noise_.At(p * 1500.0f));
    albedo = Lerp(albedo, albedo.cwiseProduct(Vec3f(0.55f, 0.55f, 0.6f)) + 0.15f * traits_.hair, 0.6f * density);
  }
  // Lips, with a darker seam along the mouth slit.
  const float lips = SmoothStep(0.2f, 0.8f, texel.lips_share);
  if (lips > 0) {
    const Vec3f lip = traits_.lips * (1.0f + 0.06f * noise_.At(Vec3f(p.x() * 2500.0f, p.y() * 300.0f, p.z() * 300.0f)));
    albedo = Lerp(albedo, lip, lips);
  }
  const Vec3f mouth = anchors_.ToHead(anchors_.mouth);
  const float seam = (1.0f - SmoothStep(0.02f, 0.06f, std::abs(q.y() - mouth.y()))) *
                     (1.0f - SmoothStep(0.9f, 1.1f, std::abs(q.x() - mouth.x()) * u / anchors_.mouth_half_width)) * front;
  albedo *= 1.0f - 0.3f * seam;
  for (int eye = 0; eye < 2; ++eye) albedo *= 1.0f - LashLine(texel, eye);
  // The jaw's shadow on the throat: by position (below the menton, fading down the neck), so it
  // runs continuously across the face, neck and torso texels.
  const float under_jaw = SmoothStep(-1.75f, -2.1f, q.y()) * (1.0f - SmoothStep(-2.6f, -3.3f, q.y())) *
                          SmoothStep(-0.5f, 0.3f, texel.normal.z() + 0.3f);
  albedo *= 1.0f - 0.25f * under_jaw;
  out.albedo = albedo;
  out.sheen = 0.22f;
  // Skin reflects ~3-5 % of the light at its surface whatever its melanin (a white highlight,
  // strongest on the oily T-zone: forehead and nose; the lips are wet). Dark skin shows it most.
  const float t_zone = std::max(Blob(q.x() - nose.x(), q.y() - nose.y() - 0.2f, 0.08f), Blob(q.x(), q.y() - 0.95f, 0.35f));
  out.specular = front * (0.045f + 0.045f * t_zone + 0.05f * lips) * (texel.part == TexelPart::kEar ? 0.5f : 1.0f);
  return out;
}

// Darkening of the lash line of one eye. The lash line is the lid skin that meets its opposite
// lid at the slit when the eyelids close (kLidMeetY below the eye centre): open, that skin lies
// folded on the lid margins and draws the eye's outline; closed, it is one line across the shut
// eye, and the rest of the lid is plain skin. Skin that the lids don't move takes only a faint
// outline of the upper margin.
float AppearancePainter::LashLine(const TexelSample& texel, int eye) const {
  constexpr float kLidMeetY = 0.024f;   // head units below the eye centre (1.5 mm)
  const float u = anchors_.unit;
  const Vec3f& p = texel.template_position;
  const Vec3f d = p - anchors_.eye[eye];
  const float gap = (d.norm() - anchors_.eyeball_radius) / u;
  if (gap > 0.06f || std::abs(d.x()) > 0.26f * u || d.z() < 0) return 0.0f;
  const bool upper = d.y() > -kLidMeetY * u;
  const float lid_travel = (texel.lids_closed_position - p).norm() / u;
  if (lid_travel < 0.005f) return upper ? 0.2f * (1.0f - SmoothStep(0.006f, 0.025f, gap)) : 0.0f;
  const float closed_y = (texel.lids_closed_position.y() - anchors_.eye[eye].y()) / u;
  const float line = 1.0f - SmoothStep(upper ? 0.012f : 0.006f, upper ? 0.03f : 0.018f, std::abs(closed_y + kLidMeetY));
  return (upper ? 0.85f : 0.35f) * line;
}

void AppearancePainter::PaintBrows(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const {
  if (texel.normal.z() < 0.15f) return;
  const float x = std::abs(q.x());
  if (x < 0.05f || x > 1.05f) return;
  const float t = (x - 0.13f) / 0.8f;  // 0 at the inner end, 1 at the tail
  const float centre = BrowCentre(t, traits_.brow_arch) + traits_.brow_tilt * (t - 0.5f);
  const float width = traits_.brow_thickness * (1.15f - 0.65f * Clamp(t, 0.0f, 1.0f));
  const float along = SmoothStep(-0.05f, 0.06f, t) *
                      (1.0f - SmoothStep(traits_.brow_length - 0.1f, traits_.brow_length + 0.02f, t));
  float density = (1.0f - SmoothStep(0.55f * width, width, std::abs(q.y() - centre))) * along;
  if (density <= 0) return;
  const Vec3f& p = texel.template_position;
  const float strands = noise_.At(Vec3f(p.x() * 300.0f, p.y() * 1400.0f, p.z() * 1400.0f));
  density *= Clamp(0.7f + 0.5f * strands, 0.0f, 1.0f);
  out.albedo = Lerp(out.albedo, traits_.brow * (0.85f + 0.3f * strands), 0.9f * density);
  out.specular *= 1.0f - density;
  // Hairs run outward along the brow, rising at the inner end.
  const float side = q.x() > 0 ? 1.0f : -1.0f;
  const Vec3f direction = TangentPart(Vec3f(side, 0.25f * (1.0f - t), 0.0f), texel.normal);
  if (direction.norm() > 1e-6f && density > 0.3f) {
    out.first_axis = direction.normalized();
    out.scale_factor = Vec3f(2.2f, 1.0f, 0.4f);
  }
  out.offset += texel.normal * (0.0007f * density);
}

// How much of the grown facial hair of the identity's beard style covers head-frame point q:
// a moustache over the upper lip (down past the lip corners), a goatee on the chin below the
// lower lip, a full beard over the jaw, chin, cheeks below the cheekbones and under the chin.
float AppearancePainter::BeardCoverage(const TexelSample& texel, const Vec3f& q) const {
  if (traits_.beard == BeardStyle::kNone || traits_.beard == BeardStyle::kStubble) return 0.0f;
  const Vec3f mouth = anchors_.ToHead(anchors_.mouth);
  const float half_width = anchors_.mouth_half_width / anchors_.unit;
  const float nose_base = (anchors_.nose_base_y - anchors_.origin.y()) / anchors_.unit;
  const float dx = std::abs(q.x() - mouth.x()) / half_width;
  const float dy = q.y() - mouth.y();
  const float front = SmoothStep(-0.1f, 0.3f, texel.normal.z());
  // Moustache: from just above the lip line to below the nose, its ends drooping past the corners.
  const float droop = 0.12f * SmoothStep(0.6f, 1.25f, dx);
  const float moustache = SmoothStep(0.06f - droop, 0.1f - droop, dy) *
                          (1.0f - SmoothStep(nose_base - mouth.y() - 0.07f, nose_base - mouth.y() - 0.02f, dy)) *
                          (1.0f - SmoothStep(1.15f, 1.4f, dx)) * front;
  const float goatee = SmoothStep(-0.1f, -0.16f, dy) * (1.0f - SmoothStep(0.9f, 1.2f, dx)) *
                       (1.0f - SmoothStep(-0.95f, -1.15f, dy));
  if (traits_.beard == BeardStyle::kMoustache) return moustache;
  if (traits_.beard == BeardStyle::kGoatee) return std::max(moustache, goatee * front);
  const Vec3f& p = texel.template_position;
  const float azimuth = std::abs(std::atan2(p.x() - head_centre_.x(), p.z() - head_centre_.z()));
  const float full = SmoothStep(-0.62f, -0.85f, q.y()) * (1.0f - SmoothStep(1.1f, 1.35f, azimuth)) *
                     (1.0f - SmoothStep(-2.2f, -2.6f, q.y())) *
                     std::max(SmoothStep(1.1f, 1.5f, dx), SmoothStep(-0.08f, -0.14f, dy));  // beside or below the mouth
  return std::max({moustache, goatee, full});
}

void AppearancePainter::PaintBeard(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const {
  float coverage = BeardCoverage(texel, q) * (1.0f - texel.lips_share);
  if (coverage <= 0.02f) return;
  const Vec3f& p = texel.template_position;
  const float strands = noise_.At(Vec3f(p.x() * 900.0f, p.y() * 250.0f, p.z() * 900.0f));
  coverage *= Clamp(0.8f + 0.4f * strands, 0.0f, 1.0f);
  out.albedo = Lerp(out.albedo, traits_.hair * (0.75f + 0.4f * strands), 0.95f * coverage);
  out.specular *= 1.0f - coverage;
  // Hairs hang down and a little forward; the grown hair stands off the skin.
  const Vec3f down = TangentPart(Vec3f(0.0f, -1.0f, 0.25f), texel.normal);
  out.offset += texel.normal * (traits_.beard_length * coverage) + down * (0.15f * traits_.beard_length * coverage);
  if (coverage > 0.4f && down.norm() > 1e-6f) {
    out.first_axis = down.normalized();
    out.scale_factor = Vec3f(2.4f, 1.1f, 0.45f);
  }
  out.sheen = 0.3f;
}

float AppearancePainter::HairlineHeight(float azimuth, const Vec3f& p) const {
  const float recess = traits_.hair_style == HairStyle::kReceding ? 0.4f : 0.06f;
  const float hl = traits_.hairline;
  const std::array<std::pair<float, float>, 10> knots = {{
      {0.0f, hl}, {0.4f, hl + 0.5f * recess}, {0.7f, hl + recess}, {0.95f, hl - 0.12f}, {1.15f, -0.05f},
      {1.32f, -0.45f}, {1.42f, 0.3f}, {1.75f, 0.3f}, {2.05f, traits_.nape + 0.5f}, {3.1416f, traits_.nape}}};
  return Knots(knots, azimuth) + 0.06f * noise_.At(p * 180.0f);
}

float AppearancePainter::Strands(const Vec3f& p, float spacing) const {
  // Strands run away from the crown: noise on the direction round the crown's axis (so it
  // varies across the strands) and 0.08 × the distance r from the crown (hardly along them).
  // Round the crown at a frequency A, the strands are r/A wide; A doubles with r in steps
  // (rings of radius r_j = 2^j·r₀, A_j = f·r_j, cross-faded in log r, as hair divides), so that
  // octave f's strands stay 1/(2f) to 2/f wide; they fade out within r₀ of the crown, where
  // they converge. Each term is kept only where the texels resolve its width r/A_j: at least
  // two texels in full, faded out at one; finer would alias.
  const Vec3f d = p - crown_;
  const Vec3f round = d - crown_axis_ * crown_axis_.dot(d);
  if (round.norm() < 1e-6f) return 0.0f;
  const Vec2f direction = Vec2f(round.x(), round.dot(crown_side_)).normalized();
  const float r0 = 0.25f * anchors_.unit;
  const float r = d.norm();
  const float level = std::log2(std::max(r, r0) / r0);
  const int k = static_cast<int>(level);
  const float t = level - static_cast<float>(k);
  float sum = 0, weight = 0;
  float f = 600.0f;
  for (int octave = 0; octave < 4; ++octave, f *= 0.5f) {
    for (int j = k; j <= k + 1; ++j) {
      const float across = f * r0 * std::exp2(static_cast<float>(j));
      const float w = (j == k ? 1.0f - t : t) * (1.0f - SmoothStep(0.5f, 1.0f, spacing * across / r));
      if (w <= 0) continue;
      const float z = 0.08f * f * r + 17.0f * static_cast<float>(octave) + 31.0f * static_cast<float>(j);
      sum += w * noise_.At(Vec3f(across * direction.x(), across * direction.y(), z));
      weight += w;
    }
  }
  // Normalized while a term's worth resolves, fading out with the last one.
  return SmoothStep(0.5f * r0, r0, r) * sum / std::max(weight, 1.0f);
}

void AppearancePainter::PaintHair(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const {
  const Vec3f& p = texel.template_position;
  const float azimuth = std::abs(std::atan2(p.x() - head_centre_.x(), p.z() - head_centre_.z()));
  const float line = HairlineHeight(azimuth, p);
  float coverage = SmoothStep(line - 0.04f, line + 0.04f, q.y());
  if (traits_.hair_style == HairStyle::kReceding) {
    coverage *= 0.15f + 0.85f * SmoothStep(0.7f, 1.1f, (p - crown_).norm() / anchors_.unit);  // thin crown
  }
  if (traits_.hair_style == HairStyle::kBald) {
    // A fringe round the back and sides, below the temples' height: the top and front are bare.
    coverage *= (1.0f - SmoothStep(0.35f, 0.6f, q.y() - 0.25f * SmoothStep(1.6f, 3.0f, azimuth))) *
                SmoothStep(1.0f, 1.3f, azimuth);
  }
  if (coverage <= 0) return;
  // Flow: away from the crown, and away from the parting on the front of the head.
  Vec3f flow = p - crown_;
  if (traits_.hair_style == HairStyle::kSidePart && q.y() > 0.5f && q.z() > -1.8f) {
    const float part_x = 0.35f * traits_.part_side;
    flow += Vec3f((q.x() > part_x ? 1.0f : -1.0f) * 0.05f, 0, 0.02f);
  }
  flow = TangentPart(flow, texel.normal);
  flow = flow.norm() > 1e-6f ? flow.normalized() : texel.tangent;
  const float strands = Strands(p, std::max(texel.spacing.x(), texel.spacing.y()));
  const float sun = SmoothStep(0.4f, 1.3f, q.y());
  Vec3f hair = traits_.hair * (0.72f + 0.38f * strands) * (1.0f + 0.18f * sun);
  const bool buzz = traits_.hair_style == HairStyle::kBuzz;
  out.albedo = Lerp(out.albedo, hair, coverage * (buzz ? 0.7f : 0.97f));
  out.specular *= 1.0f - coverage;
  const float thickness = traits_.hair_volume * SmoothStep(line, line + 0.5f, q.y()) *
                          (0.2f + 0.8f * SmoothStep(0.0f, 1.3f, q.y()));
  out.offset = texel.normal * thickness + flow * (0.2f * thickness);
  const float spread = 1.0f + thickness / (1.2f * anchors_.unit);
  // Strands elongate along the flow, except at the crown where the flow turns.
  const float elongation = 1.0f + 1.6f * SmoothStep(0.15f, 0.5f, (p - crown_).norm() / anchors_.unit);
  if (coverage > 0.5f) {
    out.first_axis = flow;
    out.scale_factor = buzz ? Vec3f(1.6f, 1.2f, 0.4f) : Vec3f(elongation * spread, 1.15f * spread, 0.5f);
    out.max_scale = 0.1f * anchors_.unit;
  }
  out.sheen = 0.3f;
}

PaintedGaussian AppearancePainter::PaintEyeball(const TexelSample& texel, int eye) const {
  PaintedGaussian out;
  const Vec3f d = (texel.template_position - anchors_.eye[eye]).normalized();
  const float theta = std::acos(Clamp(d.z(), -1.0f, 1.0f));
  const float alpha = std::atan2(d.y(), d.x());
  const float r = anchors_.eyeball_radius;
  const float theta_iris = std::asin(std::min(0.95f, 0.093f * anchors_.unit / r));
  const float theta_pupil = std::asin(std::min(0.9f, 0.027f * anchors_.unit / r));
  Vec3f sclera = Vec3f(0.93f, 0.9f, 0.87f) * (1.0f - 0.08f * SmoothStep(0.8f, 1.5f, theta));
  sclera = sclera.cwiseProduct(Vec3f(1.0f, 0.97f, 0.96f));
  const float fibres = noise_.At(Vec3f(std::cos(alpha) * 14.0f, std::sin(alpha) * 14.0f, theta * 30.0f));
  Vec3f iris = traits_.iris * (0.8f + 0.4f * fibres);
  iris = Lerp(iris, traits_.iris * 1.5f, 0.35f * (1.0f - SmoothStep(0.0f, 0.12f, std::abs(theta - 1.7f * theta_pupil))));
  iris *= 1.0f - 0.6f * SmoothStep(theta_iris - 0.1f, theta_iris, theta);
  Vec3f colour = Lerp(iris, sclera, SmoothStep(theta_iris - 0.02f, theta_iris + 0.03f, theta));
  colour = Lerp(Vec3f(0.02f, 0.02f, 0.025f), colour, SmoothStep(theta_pupil - 0.02f, theta_pupil + 0.02f, theta));
  const Vec3f catchlight = Vec3f(0.3f, 0.35f, 1.0f).normalized();
  colour = Lerp(colour, Vec3f::Constant(0.97f), 1.0f - SmoothStep(0.05f, 0.09f, std::acos(Clamp(d.dot(catchlight), -1.0f, 1.0f))));
  colour *= 1.0f - 0.3f * SmoothStep(0.2f, 0.75f, d.y());  // the upper lid's shadow
  out.albedo = colour;
  // Thin along the normal: a closed lid lies less than a millimetre in front of the cornea.
  out.scale_factor = Vec3f(1.3f, 1.3f, 0.1f);
  // The back of the eyeball is never seen; its sparse texels would grow into splats that poke
  // out beside the lids in turned views.
  out.max_scale = 0.03f * anchors_.unit;
  if (theta > 1.45f) out.opacity = 0.0f;
  out.sheen = 0.08f;
  out.shading = 0.45f;
  return out;
}

PaintedGaussian AppearancePainter::PaintTeeth(const TexelSample& texel, const Vec3f& q) const {
  PaintedGaussian out;
  const Vec3f& p = texel.template_position;
  const Vec3f arch = anchors_.mouth - Vec3f(0, 0, 0.45f * anchors_.unit);
  const float phi = std::atan2(p.x() - arch.x(), p.z() - arch.z());
  const float tooth = phi / 0.2f + 0.5f;
  const float gap = 1.0f - SmoothStep(0.03f, 0.1f, std::abs(tooth - std::round(tooth)));
  Vec3f colour = Vec3f(0.84f, 0.8f, 0.7f) * (1.0f - 0.45f * SmoothStep(0.3f, 1.2f, std::abs(phi)));
  colour *= 1.0f - 0.45f * gap;
  const Vec3f mouth = anchors_.ToHead(anchors_.mouth);
  const float gum = SmoothStep(0.1f, 0.14f, std::abs(q.y() - mouth.y()));
  out.albedo = Lerp(colour, Vec3f(0.72f, 0.38f, 0.4f), gum);
  out.scale_factor = Vec3f(1.3f, 1.3f, 0.3f);
  // The teeth's texels are coarse: uncapped, a Gaussian of the box's bottom face reaches past
  // its front and shows through the lips or chin.
  out.max_scale = 0.03f * anchors_.unit;
  out.sheen = 0.2f;
  out.specular = 0.06f;
  out.shading = 0.9f;
  return out;
}

PaintedGaussian AppearancePainter::PaintMouth(const Vec3f& q) const {
  PaintedGaussian out;
  const Vec3f mouth = anchors_.ToHead(anchors_.mouth);
  const float depth = mouth.z() - q.z();
  Vec3f colour = Lerp(Vec3f(0.5f, 0.22f, 0.23f), Vec3f(0.16f, 0.04f, 0.05f), SmoothStep(0.05f, 0.6f, depth));
  if (q.y() < mouth.y() - 0.08f && depth > 0.12f) {
    const Vec3f tongue = Vec3f(0.62f, 0.3f, 0.3f) * (1.0f - 0.55f * SmoothStep(0.2f, 0.9f, depth));
    colour = Lerp(colour, tongue, 0.85f);
  }
  out.albedo = colour;
  out.scale_factor = Vec3f(1.35f, 1.35f, 0.35f);
  out.sheen = 0.1f;
  out.shading = 0.5f;
  return out;
}

}  // namespace gaia
