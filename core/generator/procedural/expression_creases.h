// File: expression_creases.h
//
// The procedural expression branch B_e(w_s, ψ) (procedural_generator.h): per frame, the stretch
// λ of the skin along each crease pattern's axis, λ = |J·d| with J the face's UV Jacobian in the
// posed head and d the axis in UV units normalized on the neutral head, gives a compression
// c = max(0, 1 − λ) that fades crease shading in; the area ratio of J against the neutral one
// darkens compressed and lightens stretched skin; in the mouth region stretched Gaussians grow;
// the mouth cavity and teeth brighten as the jaw opens; the shut lids turn and take the shut lid's
// light as the eyes close (shut_lids.h). Offsets are in raw map units (the
// activations' local slopes at Ā convert colour and log-scale changes).
#pragma once

#include <memory>
#include <vector>

#include "core/generator/procedural/shut_lids.h"
#include "core/generator/procedural_generator.h"

namespace gaia {

class ExpressionCreases : public ExpressionBranch {
 public:
  ExpressionCreases(const ProceduralGenerator& generator, std::shared_ptr<const GeneratedIdentity> identity);
  void Generate(const ExpressionInput& input, AttributeMaps& delta) override;

 private:
  struct Crease {
    Vec2f axis_uv;   // UV direction with |J_neutral·axis_uv| = 1
    float profile;   // × weight
  };
  struct Texel {
    int texel, face;
    Vec3f colour;            // activated DC colour of Ā
    Vec3f colour_slope;      // d(colour)/d(raw) at Ā, per channel
    Vec2f scale_slope;       // d(log scale)/d(raw) at Ā, tangent axes
    float neutral_area;      // √det(JᵀJ) on the neutral head
    bool mouth, cavity;
    int first_crease, crease_count;
    int shut_lid = -1;       // index into shut_lids_, or −1
  };

  const ProceduralGenerator& generator_;
  std::shared_ptr<const GeneratedIdentity> identity_;
  float depth_;                         // crease depth, from the identity's age
  std::vector<Texel> texels_;
  std::vector<Crease> creases_;
  std::vector<ShutLidTexel> shut_lids_;
};

}  // namespace gaia
