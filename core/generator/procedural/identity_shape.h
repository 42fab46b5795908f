// File: identity_shape.h
//
// DrawIdentityShape: the identity's shape coefficients β drawn from its seed, so that seeds are
// different people in geometry as well as paint. On the procedural head every semantic component
// (docs/procedural-head.md, "Shape components") is about one standard deviation per unit, so
// β_k = clamp(N(0, 1.6²) + sex-typical and age cues, ±kMaxDrawnBeta), the proportions a face
// recognizer keys on (face length and width, jaw, nose, eyes, mouth, lips) 1.25 × wider still,
// the chin no further back than −0.5 (beyond it the lower incisors show through the lip–chin
// fold); the smooth components add small N(0, ½) detail. Any other head (FLAME, an npz) has no such semantics: its drawn β is zero and
// the spec's β alone shapes it, as before. The spec's explicit β is added to the drawn one
// (procedural_generator.h), so β = 0 keeps the seed's face and a given β moves away from it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/generator/procedural/identity_traits.h"
#include "core/head/head_model.h"

namespace gaia {

inline constexpr float kMaxDrawnBeta = 2.5f;

// β of length head.n_shape for the identity with `traits` (its sex and age cues) and `seed`.
std::vector<float> DrawIdentityShape(const HeadModel& head, const IdentityTraits& traits, uint64_t seed);

}  // namespace gaia
