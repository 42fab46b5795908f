// File: lifted_attributes.h
//
// LiftedAttributes: Eq. 7–9 evaluated per Gaussian except for the vertex term I'(V_T) — the
// activated position offset γ_p·tanh(I(A_p)), scale (Eq. 8), rotation, opacity and SH colour.
// The identity caches them for Ā; a frame recomputes them only for the Gaussians that read M.
#pragma once

#include <vector>

#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/uv/bilinear.h"

namespace gaia {

inline constexpr int kShDegree1Floats = 12;

struct LiftedAttributes {
  void Resize(int n) {
    offsets.resize(3 * static_cast<size_t>(n));
    scales.resize(3 * static_cast<size_t>(n));
    rotations.resize(4 * static_cast<size_t>(n));
    opacities.resize(n);
    sh.resize(kShDegree1Floats * static_cast<size_t>(n));
  }
  int size() const { return static_cast<int>(opacities.size()); }

  std::vector<float> offsets;    // [G, 3] γ_p·tanh(I(A_p))
  std::vector<float> scales;     // [G, 3]
  std::vector<float> rotations;  // [G, 4] unit (w, x, y, z), canonical space
  std::vector<float> opacities;  // [G]
  std::vector<float> sh;         // [G, 4, 3] degree 1, coefficient-major
};

// Attribute groups of the 22 channels, as bits.
enum AttributeGroup : unsigned {
  kGroupPosition = 1u << 0,   // channels 0–2
  kGroupScale = 1u << 1,      // 3–5
  kGroupRotation = 1u << 2,   // 6–8
  kGroupColorDc = 1u << 3,    // 9–11
  kGroupColorRest = 1u << 4,  // 12–20
  kGroupOpacity = 1u << 5,    // 21
  kAllGroups = (1u << 6) - 1,
};

// The groups channel c belongs to.
unsigned GroupOfChannel(int c);

// Activates the groups in `groups` of the 22 sampled raw channels `a` into slot g of `out`.
void ActivateGroups(const float* a, const ActivationConstants& k, unsigned groups, int g, LiftedAttributes& out);
// Copies the groups in `groups` of slot g from `from` to `to`.
void CopyGroups(const LiftedAttributes& from, unsigned groups, int g, LiftedAttributes& to);

inline void ActivateGaussian(const float* a, const ActivationConstants& k, int g, LiftedAttributes& out) {
  ActivateGroups(a, k, kAllGroups, g, out);
}

// Σ_k w_k·map[t_k] for the 22 channels (the bilinear sample of Eq. 7 through precomputed taps).
void SampleTaps(const AttributeMaps& maps, const BilinearTaps& taps, float* a);

}  // namespace gaia
