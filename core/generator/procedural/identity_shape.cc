#include "core/generator/procedural/identity_shape.h"

#include <algorithm>
#include <array>
#include <utility>

#include "core/head/procedural_head.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

// Sex-typical shifts per unit of (traits.sex − ½)·2 (+1 male-typical, −1 female-typical): the
// heavier jaw, chin and brow ridge, larger nose, thinner lips, wider neck and shoulders and the
// Adam's apple of male faces, the fuller lips, larger eyes and higher brows of female faces.
constexpr std::array<std::pair<int, float>, 17> kSexCues = {{
    {kShapeJawWidth, 0.9f}, {kShapeBrowRidge, 1.0f}, {kShapeChin, 0.4f}, {kShapeChinHeight, 0.6f},
    {kShapeChinWidth, 0.7f}, {kShapeJawAngle, 0.9f}, {kShapeNoseSize, 0.6f}, {kShapeNoseBridge, 0.4f},
    {kShapeUpperLipThickness, -0.5f}, {kShapeLowerLipThickness, -0.5f}, {kShapeEyeSize, -0.5f},
    {kShapeBrowHeight, -0.7f}, {kShapeNeckWidth, 1.0f}, {kShapeShoulderWidth, 1.0f},
    {kShapeAdamsApple, 1.4f}, {kShapeForehead, 0.5f}, {kShapeCheekFullness, -0.3f}}};

// Age shifts per unit of traits.age (0 young … 1 old): sagging soft tissue, hooded lids, eye
// bags, thinner lips, hollower temples, larger ears and nose.
constexpr std::array<std::pair<int, float>, 10> kAgeCues = {{
    {kShapeJowls, 1.8f}, {kShapeNasolabialFold, 1.8f}, {kShapeEyeBags, 1.6f}, {kShapeLidHooding, 1.4f},
    {kShapeUpperLipThickness, -0.8f}, {kShapeLowerLipThickness, -0.6f}, {kShapeTempleHollow, 1.0f},
    {kShapeEarSize, 0.8f}, {kShapeNoseSize, 0.5f}, {kShapeMouthCornerTilt, -0.6f}}};

// Spread of the semantic components: wider than one unit, so the population covers the range
// of faces the components were built for (±2.5 units, where draws are clipped, is their
// plausible extreme).
constexpr double kSemanticSigma = 1.6;

// The proportions a face recognizer keys on (face length and width, the jaw, nose, eyes, mouth
// and lips) spread wider still, clipped at the same plausible extreme.
constexpr std::array<int, 12> kProportions = {kShapeHeadWidth, kShapeFaceLength, kShapeJawWidth,
                                              kShapeNoseWidth, kShapeNoseLength, kShapeEyeSize,
                                              kShapeEyeSpacing, kShapeMouthWidth, kShapeLipFullness,
                                              kShapeMidfaceLength, kShapeChinHeight, kShapeCheekbones};
constexpr double kProportionGain = 1.25;

constexpr double kMinChin = -0.5;

float Clip(double v) { return static_cast<float>(std::clamp(v, -double{kMaxDrawnBeta}, double{kMaxDrawnBeta})); }

std::vector<float> SemanticShapePrior(const HeadModel& head, const IdentityTraits& traits, SplitMix64& rng) {
  std::vector<double> beta(head.n_shape, 0.0);
  const int semantic = std::min<int>(head.n_shape, kProceduralNumSemanticShape);
  for (int k = 0; k < semantic; ++k) beta[k] = kSemanticSigma * rng.Normal();
  for (int k : kProportions) if (k < semantic) beta[k] *= kProportionGain;
  // A relaxed resting mouth: the corners sit level or slightly up in most faces.
  if (kShapeMouthCornerTilt < semantic) beta[kShapeMouthCornerTilt] += 0.6;
  const double sex = 2.0 * traits.sex - 1.0;
  for (const auto& [k, w] : kSexCues) if (k < semantic) beta[k] += w * sex;
  for (const auto& [k, w] : kAgeCues) if (k < semantic) beta[k] += w * (traits.age - 0.4);
  // A chin set further back than this bares the lower incisors through the lip–chin fold.
  if (kShapeChin < semantic) beta[kShapeChin] = std::max(beta[kShapeChin], kMinChin);
  const int smooth_end = std::min(head.n_shape, kProceduralNumSemanticShape + 40);
  for (int k = semantic; k < smooth_end; ++k) beta[k] = 0.5 * rng.Normal();
  std::vector<float> out(head.n_shape);
  for (int k = 0; k < head.n_shape; ++k) out[k] = Clip(beta[k]);
  return out;
}

}  // namespace

std::vector<float> DrawIdentityShape(const HeadModel& head, const IdentityTraits& traits, uint64_t seed) {
  SplitMix64 rng(seed ^ 0xB57A5E0F1D5ull);
  if (head.name == "procedural") return SemanticShapePrior(head, traits, rng);
  return std::vector<float>(head.n_shape, 0.0f);
}

}  // namespace gaia
