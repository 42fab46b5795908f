// File: appearance_painter.h
//
// AppearancePainter: what the procedural identity looks like at one texel — albedo, opacity,
// Gaussian size and orientation in the surface frame, a canonical position offset (hair
// volume), and how much baked shading it takes. Features: skin tone with low-frequency
// variation and the skin's own white specular sheen (strongest on the T-zone and the wet lips),
// redness on cheeks, nose and ears, pores, freckles, beard shadow, grown facial hair
// (moustache, goatee, full beard: hair Gaussians standing off the skin), lips with a darker
// seam, eyebrows and lash lines, hair (colour, style, hairline, coverage, strands, volume through
// offsets and elongated Gaussians along the hair flow), eyeballs (sclera, iris with radial
// fibres, limbal ring, pupil, catchlight), teeth with gaps and gums, and the mouth cavity with
// a tongue. Positions are head-frame coordinates (face_anchors.h) of the template surface, so an
// identity's look does not slide when β changes its shape.
#pragma once

#include "core/head/face_anchors.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/generator/procedural/texel_regions.h"
#include "core/generator/procedural/value_noise.h"
#include "core/util/math.h"

namespace gaia {

struct PaintedGaussian {
  Vec3f albedo = Vec3f::Constant(0.5f);  // display RGB, before baked shading
  float opacity = 0.97f;
  Vec3f scale_factor = Vec3f(1.25f, 1.25f, 0.3f);  // × texel spacing along (first axis, second, normal)
  Vec3f first_axis = Vec3f::Zero();      // unit tangent for the first scale axis; zero = the u tangent
  Vec3f offset = Vec3f::Zero();          // canonical position offset, model units
  float max_scale = 1.0f;                // cap on each scale, model units
  float sheen = 0.22f;                   // strength of the view-facing (SH band 1) term, × albedo
  float specular = 0.0f;                 // white view-facing term: the surface's own reflection
  float shading = 1.0f;                  // how much of the baked light it takes (0 = unlit)
};

struct TexelSample {
  TexelPart part = TexelPart::kSkin;
  float lips_share = 0;
  Vec3f template_position = Vec3f::Zero();  // on the neutral template (noise, placement)
  Vec3f lids_closed_position = Vec3f::Zero();  // the same texel with both eyelids closed
  Vec3f normal = Vec3f::UnitZ();            // of the identity's shaped surface
  Vec3f tangent = Vec3f::UnitX();
  float occlusion = 1.0f;                   // cavity term of the template, 0 … 1
  Vec2f spacing = Vec2f::Zero();            // on the shaped surface (along u, along v), model units
};

class AppearancePainter {
 public:
  AppearancePainter(const FaceAnchors& anchors, const IdentityTraits& traits);
  PaintedGaussian Paint(const TexelSample& texel) const;

 private:
  PaintedGaussian PaintSurface(const TexelSample& texel, const Vec3f& q) const;
  float LashLine(const TexelSample& texel, int eye) const;
  void PaintBrows(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const;
  void PaintHair(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const;
  // Strand noise in [−1, 1] at p, streaked away from the crown, band-limited to `spacing`.
  float Strands(const Vec3f& p, float spacing) const;
  float BeardCoverage(const TexelSample& texel, const Vec3f& q) const;
  void PaintBeard(const TexelSample& texel, const Vec3f& q, PaintedGaussian& out) const;
  PaintedGaussian PaintEyeball(const TexelSample& texel, int eye) const;
  PaintedGaussian PaintTeeth(const TexelSample& texel, const Vec3f& q) const;
  PaintedGaussian PaintMouth(const Vec3f& q) const;
  float HairlineHeight(float azimuth, const Vec3f& p) const;

  FaceAnchors anchors_;
  IdentityTraits traits_;
  ValueNoise noise_;
  Vec3f head_centre_;   // between the ears at eye height, model units
  Vec3f crown_;         // where the hair flow starts
  Vec3f crown_axis_;    // unit, out of the head at the crown
  Vec3f crown_side_;    // unit, ⟂ the axis and +x: with +x, the plane round the crown (Strands)
};

}  // namespace gaia
