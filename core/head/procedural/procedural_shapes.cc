// The procedural head's semantic shape components β_0..β_44 (docs/procedural-head.md): head and
// face proportions, nose, eyes, lips, chin and jaw, cheeks, neck and shoulders, and the soft
// tissue that changes with age. Each is a displacement field per unit coefficient; rigid parts
// sample it at their anchor (procedural_blendshapes.cc). Fields near the eyes move the upper and
// lower lid alike (x scaling, rotation and depth about the eye centre), so that the eyelid
// blendshapes still close the lids of every shape; fields at the mouth move the two edges of the
// slit alike (its duplicated vertices), so that no shape parts or crosses the lips at rest.
#include <algorithm>
#include <cmath>

#include "core/head/procedural/displacement_field.h"
#include "core/head/procedural_head.h"

namespace gaia::procedural {
namespace {

// 1 down to the neck, fading to 0 below it: head proportions leave the torso alone.
double AboveNeck(double y) { return 1.0 - SmoothStep(-0.10, -0.14, y); }

// Gaussian window about one or both eyes.
double EyeWindow(const Vec3d& p, double sx, double sy) {
  return std::exp(-0.5 * (Square((std::abs(p.x()) - kEyeX) / sx) + Square((p.y() - (kEyeCutY + 0.0015)) / sy)));
}

// Vertical stretch of everything below `from` by `rate`, the part below y = −0.11 translating.
DisplacementField StretchBelow(double from, double rate) {
  return [from, rate](const Vec3d& p, double) {
    return Vec3d(0, rate * std::min(0.0, std::max(p.y(), -0.11) - from), 0);
  };
}

enum class Vermilion { kBoth, kUpper, kLower };

// A lip field that leaves the slit where it is: within a Bump window about `centre`, the chosen
// vermilion scales vertically about the slit (kMouthY) by `rate` and moves `forward` along z.
DisplacementField VermilionField(const Vec3d& centre, const Vec3d& sigma, Vermilion lips, double rate, double forward) {
  return [=](const Vec3d& p, double) {
    const double w = Bump(p, centre, sigma);
    const double dy = p.y() - kMouthY;
    const double lip = lips == Vermilion::kUpper   ? std::max(0.0, dy)
                       : lips == Vermilion::kLower ? std::min(0.0, dy)
                                                   : dy;
    return Vec3d(0, rate * lip * w, forward * w);
  };
}

}  // namespace

DisplacementField ShapeField(int k) {
  switch (k) {
    case kShapeHeadWidth:
      return [](const Vec3d& p, double) { return Vec3d(0.035 * p.x() * AboveNeck(p.y()), 0, 0); };
    case kShapeHeadLength:
      return [](const Vec3d& p, double) { return Vec3d(0, 0, 0.04 * (p.z() + 0.012) * AboveNeck(p.y())); };
    case kShapeHeadHeight:
      return [](const Vec3d& p, double) { return Vec3d(0, 0.05 * std::max(0.0, p.y() - 0.035), 0); };
    case kShapeJawWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.07 * p.x() * SmoothStep(-0.02, -0.065, p.y()) * (1.0 - SmoothStep(-0.095, -0.13, p.y())), 0, 0);
      };
    case kShapeNoseLength:
      return TermsField({One({0, kNoseTipY, 0.104}, {0.010, 0.014, 0.015}, {0, -0.002, 0.0025})});
    case kShapeNoseWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.15 * p.x() * Bump(p, {0, -0.008, 0.098}, {0.016, 0.012, 0.02}), 0, 0);
      };
    case kShapeEyeSpacing:
      return TermsField({Sym({kEyeX, 0.031, 0.070}, {0.016, 0.012, 0.03}, {0.002, 0, 0})});  // at the cornea
    case kShapeChin:
      return TermsField({One({0, kChinY, 0.078}, {0.017, 0.011, 0.02}, {0, -0.001, 0.004})});
    case kShapeCheekbones:
      return TermsField({Sym({0.047, 0.009, 0.07}, {0.013, 0.010, 0.03}, {0.0022, 0, 0.0022})});
    case kShapeLipFullness:  // both lips forward, each vermilion taller away from the slit
      return VermilionField(kLipCentre, {0.020, 0.008, 0.015}, Vermilion::kBoth, 0.12, 0.0015);
    case kShapeForehead:
      return TermsField({One({0, 0.085, 0.07}, {0.040, 0.020, 0.03}, {0, 0, -0.004})});
    case kShapeEarSize:
    case kShapeEarProtrusion:
      return [](const Vec3d&, double) { return Vec3d(0, 0, 0); };  // ears only (the caller)
    case kShapeBrowRidge:
      return TermsField({Sym({0.025, 0.047, 0.085}, {0.020, 0.006, 0.02}, {0, 0, 0.002})});
    case kShapeFaceLength: return StretchBelow(0.022, 0.05);
    case kShapeNoseBridge:
      return TermsField({One({0, 0.028, 0.088}, {0.007, 0.012, 0.012}, {0, 0, 0.0022})});
    case kShapeNoseHump:
      return TermsField({One({0, 0.014, 0.096}, {0.006, 0.007, 0.010}, {0, 0, 0.0014})});
    case kShapeNoseTip:
      return TermsField({One({0, kNoseTipY - 0.002, 0.104}, {0.009, 0.007, 0.012}, {0, 0.0022, -0.0008})});
    case kShapeNostrilFlare:
      return TermsField({Sym({kAlaX + 0.002, kAlaY, 0.092}, {0.006, 0.006, 0.012}, {0.0018, 0, 0.0006})});
    case kShapeEyeSize:
      return [](const Vec3d& p, double) {
        const double outward = std::abs(p.x()) - kEyeX;
        return Vec3d(std::copysign(0.06 * outward, p.x()) * EyeWindow(p, 0.014, 0.008), 0, 0);
      };
    case kShapeEyeTilt:
      return [](const Vec3d& p, double) {
        constexpr double kTheta = 0.05;  // rad per unit
        const double w = kTheta * EyeWindow(p, 0.016, 0.010);
        const double dy = p.y() - (kEyeCutY + 0.0015);
        return Vec3d(-std::copysign(dy, p.x()) * w, (std::abs(p.x()) - kEyeX) * w, 0);
      };
    case kShapeEyeDepth:
      return TermsField({Sym({kEyeX, 0.031, 0.065}, {0.014, 0.010, 0.02}, {0, 0, -0.0015})});
    case kShapeLidHooding:
      return TermsField({Sym({kEyeX + 0.003, 0.043, 0.075}, {0.013, 0.0035, 0.02}, {0, -0.0010, 0.0008})});
    case kShapeMouthWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.10 * p.x() * Bump(p, {0, kMouthY, 0.085}, {0.03, 0.010, 0.02}), 0, 0);
      };
    case kShapeUpperLipHeight:
      return TermsField({One({0, kMouthY - 0.010, 0.085}, {0.030, 0.020, 0.03}, {0, -0.0015, 0})});
    case kShapeUpperLipThickness:
      return VermilionField({0, kMouthY + 0.004, 0.090}, {0.018, 0.004, 0.015}, Vermilion::kUpper, 0.16, 0.0010);
    case kShapeLowerLipThickness:
      return VermilionField({0, kMouthY - 0.005, 0.088}, {0.017, 0.005, 0.015}, Vermilion::kLower, 0.16, 0.0012);
    case kShapeLipProtrusion:
      return TermsField({One({0, kMouthY, 0.088}, {0.022, 0.014, 0.03}, {0, 0, 0.0025})});
    case kShapeChinHeight:
      return TermsField({One({0, kMentonY, 0.060}, {0.025, 0.010, 0.03}, {0, -0.0025, 0.0005})});
    case kShapeChinWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.15 * p.x() * Bump(p, {0, kChinY, 0.075}, {0.020, 0.012, 0.02}), 0, 0);
      };
    case kShapeJawAngle:
      return TermsField({Sym({0.052, -0.058, 0.010}, {0.014, 0.013, 0.03}, {0.003, -0.0015, 0})});
    case kShapeCheekFullness:
      return TermsField({Sym({0.046, -0.026, 0.055}, {0.014, 0.015, 0.03}, {0.0028, 0, 0.0018})});
    case kShapeTempleHollow:
      return TermsField({Sym({0.066, 0.046, 0.050}, {0.012, 0.016, 0.03}, {-0.002, 0, -0.001})});
    case kShapeMidfaceLength:
      return [](const Vec3d& p, double) {
        return Vec3d(0, 0.06 * (Clamp(p.y(), kSubnasaleY, 0.020) - 0.020) * AboveNeck(p.y()), 0);
      };
    case kShapeOcciput:
      return TermsField({One({0, 0.030, -0.120}, {0.050, 0.040, 0.03}, {0, 0, -0.004})});
    case kShapeNeckWidth:
      return [](const Vec3d& p, double) {
        const double band = SmoothStep(-0.21, -0.15, p.y()) * (1.0 - SmoothStep(-0.11, -0.08, p.y()));
        return Vec3d(0.045 * p.x() * band, 0, 0.045 * (p.z() + 0.026) * band);
      };
    case kShapeShoulderWidth:
      return [](const Vec3d& p, double) { return Vec3d(0.06 * p.x() * SmoothStep(-0.16, -0.22, p.y()), 0, 0); };
    case kShapeJowls:
      return TermsField({Sym({0.042, -0.064, 0.045}, {0.012, 0.011, 0.03}, {0.0018, -0.0022, 0.0004})});
    case kShapeNasolabialFold:
      return TermsField({Sym({0.030, -0.022, 0.080}, {0.008, 0.012, 0.02}, {0.0004, -0.0008, 0.0016})});
    case kShapeEyeBags:
      return TermsField({Sym({kEyeX, 0.016, 0.075}, {0.012, 0.0035, 0.02}, {0, -0.0004, 0.0015})});
    case kShapeBrowHeight:
      return TermsField({Sym({0.030, 0.050, 0.080}, {0.022, 0.006, 0.03}, {0, 0.0020, 0})});
    case kShapeNoseSize:
      return [](const Vec3d& p, double) {
        const Vec3d base(0, kSubnasaleY + 0.004, 0.084);
        return Vec3d(0.08 * (p - base) * Bump(p, {0, 0.006, 0.098}, {0.013, 0.022, 0.016}));
      };
    case kShapeAdamsApple:
      return TermsField({One({0, -0.115, 0.030}, {0.008, 0.010, 0.015}, {0, 0, 0.0022})});
    case kShapeMouthCornerTilt:
      return TermsField({Sym(kLipCorner, {0.008, 0.007, 0.02}, {0, 0.0008, 0})});
    case kShapeEpicanthicFold:
      return TermsField({Sym({kEyeX - 0.011, 0.032, 0.073}, {0.004, 0.004, 0.010}, {0.0008, -0.0006, 0.0006})});
  }
  return [](const Vec3d&, double) { return Vec3d(0, 0, 0); };
}

}  // namespace gaia::procedural
