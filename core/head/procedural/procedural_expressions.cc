// The procedural head's semantic expression components ψ_0..ψ_13 (docs/procedural-head.md), each
// a few Gaussian displacement terms per unit coefficient, modelled on the facial action units
// they stand for: the smile is a Duchenne smile (AU 6 + 12: lip corners up and back, the upper
// lip lifted off the teeth, the cheeks raised, the lower lids pushed up), the brow raise lifts
// the upper lids with the brows (AU 1 + 2 + 5: the eyes widen), the frown lowers the corners and
// raises the chin (AU 15 + 17), the furrow lowers and draws the inner brows and tightens the
// lower lids (AU 4 + 7).
#include "core/head/procedural/displacement_field.h"
#include "core/head/procedural_head.h"

namespace gaia::procedural {

std::vector<BumpTerm> ExpressionTerms(int k) {
  const Vec3d lower_lid(kEyeX, kEyeCutY - 0.004, 0.072);
  const Vec3d upper_lid(kEyeX, kEyeCutY + 0.007, 0.072);
  switch (k) {
    case kExprMouthOpen:  // lips part, rounding (corners in)
      return {Lips(kLipCentre, {0.022, 0.012, 0.02}, {0, 0.0030, 0.0004}, {0, -0.0026, 0.0004}),
              Sym(kLipCorner, {0.008, 0.008, 0.02}, {-0.0015, 0, 0})};
    case kExprSmile:
      return {Sym(kLipCorner, {0.012, 0.010, 0.025}, {0.0070, 0.0110, -0.0060}),
              // AU 25: the stretched lips part over the teeth; the corners rise 6 mm above the lips'
              // centre, so the lip line curves up (a level line with parted lips reads as neutral).
              Lips(kLipCentre, {0.024, 0.007, 0.02}, {0, 0.0052, -0.0008}, {0, -0.0050, -0.0006}),
              Sym({0.034, -0.006, 0.080}, {0.014, 0.012, 0.03}, {0.0014, 0.0042, 0.0026}),   // cheeks
              Sym({0.048, 0.012, 0.070}, {0.012, 0.010, 0.03}, {0.0006, 0.0016, 0.0008}),    // malar
              Sym(lower_lid, {0.013, 0.0045, 0.02}, {0, 0.0022, 0.0006})};                    // lower lids
    case kExprFrown:
      return {Sym(kLipCorner + Vec3d(0, -0.002, 0), {0.011, 0.011, 0.025}, {0.0005, -0.0060, -0.0005}),
              One({0, -0.062, 0.078}, {0.015, 0.010, 0.02}, {0, 0.0016, 0.0014}),            // mentalis
              Lips(kLipCentre - Vec3d(0, 0.005, 0), {0.016, 0.006, 0.02}, {0, 0, 0}, {0, 0.0010, 0.0012})};
    case kExprBrowRaise:
      return {Sym({0.030, 0.051, 0.083}, {0.020, 0.010, 0.03}, {0, 0.0052, 0.0004}),         // brows, arched
              One({0, 0.072, 0.080}, {0.045, 0.016, 0.03}, {0, 0.0024, 0}),                  // forehead
              Sym(upper_lid, {0.014, 0.0040, 0.02}, {0, 0.0012, 0.0004})};                    // upper lids
    case kExprBrowFurrow:
      return {Sym({0.014, 0.048, 0.085}, {0.010, 0.008, 0.02}, {-0.0026, -0.0045, 0.0011}),
              Sym(upper_lid + Vec3d(-0.004, 0, 0), {0.010, 0.0035, 0.02}, {0, -0.0007, 0}),
              Sym(lower_lid, {0.013, 0.0045, 0.02}, {0, 0.0015, 0.0004})};
    case kExprPucker:
      return {Lips(kLipCentre, {0.018, 0.011, 0.02}, {0, -0.001, 0.006}, {0, 0.001, 0.006}),
              Sym(kLipCorner, {0.008, 0.008, 0.02}, {-0.006, 0, 0.002})};
    case kExprCheekPuff:
      return {Sym({0.045, -0.030, 0.065}, {0.014, 0.014, 0.03}, {0.007, 0, 0.004})};
    case kExprMouthLeft:
      return {One(kLipCentre, {0.026, 0.014, 0.025}, {0.005, 0, 0})};
    case kExprMouthRight:
      return {One(kLipCentre, {0.026, 0.014, 0.025}, {-0.005, 0, 0})};
    case kExprNoseWrinkle:
      return {Sym({0.012, 0.008, 0.092}, {0.008, 0.012, 0.02}, {0, 0.003, 0.001}),
              Lips(kLipCentre + Vec3d(0, 0.006, 0), {0.018, 0.006, 0.02}, {0, 0.002, 0}, {0, 0, 0}),
              Sym({0.012, 0.045, 0.085}, {0.010, 0.008, 0.02}, {0, -0.002, 0})};
    case kExprLipPress:
      return {Lips(kLipCentre, {0.020, 0.006, 0.015}, {0, -0.0015, -0.001}, {0, 0.0015, -0.001})};
    case kExprSquint:
      return {Sym(lower_lid + Vec3d(0, -0.006, 0.006), {0.014, 0.007, 0.02}, {0, 0.0025, 0.001})};
    case kExprMouthStretch:
      return {Sym(kLipCorner, {0.010, 0.010, 0.025}, {0.005, -0.001, -0.002})};
    case kExprLipFunnel:
      return {Lips(kLipCentre, {0.018, 0.010, 0.02}, {0, 0.002, 0.004}, {0, -0.002, 0.004})};
  }
  return {};
}

}  // namespace gaia::procedural
