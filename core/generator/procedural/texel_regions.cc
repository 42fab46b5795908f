#include "core/generator/procedural/texel_regions.h"

#include <array>
#include <string>

namespace gaia {
namespace {

std::vector<float> Share(const HeadModel& head, const UvBindings& b, std::initializer_list<const char*> names) {
  std::vector<float> indicator(head.num_vertices(), 0.0f);
  for (const char* name : names) {
    auto it = head.masks.find(name);
    if (it == head.masks.end()) continue;
    for (int v : it->second) indicator[v] = 1.0f;
  }
  std::vector<float> share(b.size());
  for (int g = 0; g < b.size(); ++g) {
    const Eigen::Vector3i& f = b.vertices[g];
    share[g] = b.bary[g][0] * indicator[f[0]] + b.bary[g][1] * indicator[f[1]] + b.bary[g][2] * indicator[f[2]];
  }
  return share;
}

}  // namespace

TexelRegions ClassifyTexels(const HeadModel& head, const UvBindings& b) {
  struct Rule {
    TexelPart part;
    std::vector<float> share;
  };
  const std::array<Rule, 10> rules = {{
      {TexelPart::kLeftEyeball, Share(head, b, {"left_eyeball"})},
      {TexelPart::kRightEyeball, Share(head, b, {"right_eyeball"})},
      {TexelPart::kTeeth, Share(head, b, {"teeth"})},
      {TexelPart::kMouthInterior, Share(head, b, {"mouth_interior"})},
      {TexelPart::kHair, Share(head, b, {"hair"})},
      {TexelPart::kEar, Share(head, b, {"left_ear", "right_ear"})},
      {TexelPart::kLips, Share(head, b, {"lips"})},
      {TexelPart::kTorso, Share(head, b, {"torso"})},
      {TexelPart::kNeck, Share(head, b, {"neck"})},
      {TexelPart::kScalp, Share(head, b, {"scalp"})},
  }};
  TexelRegions regions;
  regions.part.assign(b.size(), TexelPart::kSkin);
  for (int g = 0; g < b.size(); ++g) {
    for (const Rule& rule : rules) {
      if (rule.share[g] >= 0.5f) {
        regions.part[g] = rule.part;
        break;
      }
    }
  }
  regions.lips_share = rules[6].share;
  regions.face_share = Share(head, b, {"face"});
  return regions;
}

}  // namespace gaia
