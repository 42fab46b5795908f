#include "core/uv/uv_masks.h"

#include <string>

namespace gaia {

TexelMask RegionTexelMask(const HeadModel& model, const UvBindings& bindings,
                          std::initializer_list<std::string_view> regions) {
  std::vector<float> indicator(model.num_vertices(), 0.0f);
  for (std::string_view name : regions) {
    auto it = model.masks.find(std::string(name));
    if (it == model.masks.end()) continue;
    for (int v : it->second) indicator[v] = 1.0f;
  }
  TexelMask mask(static_cast<size_t>(bindings.resolution) * bindings.resolution, 0);
  for (int g = 0; g < bindings.size(); ++g) {
    const Eigen::Vector3i& f = bindings.vertices[g];
    const Vec3f& w = bindings.bary[g];
    const float share = w[0] * indicator[f[0]] + w[1] * indicator[f[1]] + w[2] * indicator[f[2]];
    if (share >= 0.5f) mask[bindings.texel[g]] = 1;
  }
  return mask;
}

UvMasks BuildUvMasks(const HeadModel& model, const UvBindings& bindings) {
  UvMasks masks;
  masks.mouth = RegionTexelMask(model, bindings, {"lips", "mouth_interior", "teeth"});
  if (model.masks.count("face")) {
    masks.face = RegionTexelMask(model, bindings, {"face", "lips", "mouth_interior", "teeth"});
  } else {
    masks.face.assign(masks.mouth.size(), 0);
    masks.mouth.assign(masks.mouth.size(), 0);
  }
  masks.eyeballs = RegionTexelMask(model, bindings, {"left_eyeball", "right_eyeball"});
  return masks;
}

}  // namespace gaia
