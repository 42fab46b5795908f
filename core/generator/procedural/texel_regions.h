// File: texel_regions.h
//
// TexelRegions: for every bound texel of the maps, which part of the head it paints (by the
// head model's vertex regions, interpolated through the binding and thresholded at 0.5, with a
// fixed priority: eyeballs, teeth, mouth interior, hair (the hair shell), ears, lips, torso,
// neck, scalp, skin) and the soft share of the lips region (for a blended lip border).
#pragma once

#include <cstdint>
#include <vector>

#include "core/head/head_model.h"
#include "core/uv/uv_bindings.h"

namespace gaia {

enum class TexelPart : uint8_t {
  kSkin, kScalp, kNeck, kTorso, kEar, kLips, kMouthInterior, kTeeth, kLeftEyeball, kRightEyeball, kHair
};

struct TexelRegions {
  std::vector<TexelPart> part;     // [G of the map bindings]
  std::vector<float> lips_share;   // [G] in [0, 1]
  std::vector<float> face_share;   // [G] in [0, 1]
};

TexelRegions ClassifyTexels(const HeadModel& head, const UvBindings& bindings);

}  // namespace gaia
