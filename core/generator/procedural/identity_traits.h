// File: identity_traits.h
//
// IdentityTraits: the procedural identity's appearance, drawn from its seed (SplitMix64, so the
// same seed gives the same person on every machine). It doubles as the identity latent w_s
// (ToLatent/FromLatent) that the expression branch reads.
#pragma once

#include <cstdint>
#include <vector>

#include "core/util/math.h"

namespace gaia {

// kBald keeps a fringe of hair round the back and sides below the crown (male-typical faces only,
// as kReceding).
enum class HairStyle : int { kBuzz = 0, kShort, kSidePart, kVolume, kReceding, kBald, kCount };

// How much higher a receding hairline starts than the others (IdentityTraits::hairline).
inline constexpr float kRecedingHairlineRise = 0.3f;

// Facial hair of male-typical faces: clean-shaven, beard shadow only, or grown hair over it.
enum class BeardStyle : int { kNone = 0, kStubble, kMoustache, kGoatee, kFull, kCount };

struct IdentityTraits {
  uint64_t noise_seed = 0;
  Vec3f skin = Vec3f(0.8f, 0.6f, 0.5f);     // base albedo, display RGB
  float redness = 0.3f;                      // cheeks, nose, ears
  float freckles = 0.0f;                     // 0 none … 1 dense
  float pores = 0.5f;
  float stubble = 0.0f;                      // beard shadow on the lower face
  float age = 0.3f;                          // 0 … 1: depth of creases
  float sex = 0.5f;                          // 0 female-typical … 1 male-typical (shape cues, stubble)
  Vec3f hair = Vec3f(0.2f, 0.12f, 0.07f);
  HairStyle hair_style = HairStyle::kShort;
  float hairline = 0.75f;                    // front hairline height (head units above the eyes)
  float hair_volume = 0.012f;                // model units of lift on the crown
  float part_side = 1.0f;                    // +1 part on the subject's left, −1 right
  float nape = -1.4f;                        // hairline height at the back
  Vec3f brow = Vec3f(0.15f, 0.1f, 0.06f);
  float brow_thickness = 0.09f;
  float brow_arch = 0.5f;
  float brow_tilt = 0.0f;                    // tail above (+) or below (−) the inner end, head units
  float brow_length = 0.95f;                 // where the tail ends (t of the brow line)
  BeardStyle beard = BeardStyle::kNone;
  float beard_length = 0.004f;               // model units the grown facial hair stands off the skin
  Vec3f iris = Vec3f(0.35f, 0.22f, 0.1f);
  Vec3f lips = Vec3f(0.7f, 0.38f, 0.38f);

  std::vector<float> ToLatent() const;
  static IdentityTraits FromLatent(const std::vector<float>& latent);
};

IdentityTraits DrawIdentityTraits(uint64_t seed);

}  // namespace gaia
