#include "core/uv/avatar_rig.h"

#include "core/util/status_macros.h"
#include "core/uv/skinning_bindings.h"

namespace gaia {
namespace {

bool ReadsMask(const BilinearTaps& taps, const TexelMask& mask) {
  for (int k = 0; k < 4; ++k) {
    if (taps.weight[k] != 0.0f && mask[taps.texel[k]]) return true;
  }
  return false;
}

}  // namespace

std::shared_ptr<const AvatarRig> AssembleAvatarRig(std::shared_ptr<const HeadModel> head,
                                                   std::shared_ptr<const UvBindings> bindings,
                                                   std::shared_ptr<const UvBindings> map_bindings) {
  auto rig = std::make_shared<AvatarRig>();
  rig->bindings = std::move(bindings);
  rig->map_bindings = std::move(map_bindings);
  rig->masks = BuildUvMasks(*head, *rig->map_bindings);
  rig->mask_slot.assign(rig->masks.face.size(), -1);
  for (int t = 0; t < static_cast<int>(rig->masks.face.size()); ++t) {
    if (!rig->masks.face[t]) continue;
    rig->mask_slot[t] = static_cast<int>(rig->mask_texels.size());
    rig->mask_texels.push_back(t);
  }
  rig->taps = BindingTaps(*rig->bindings, rig->map_resolution());
  for (int g = 0; g < rig->bindings->size(); ++g) {
    if (ReadsMask(rig->taps[g], rig->masks.face)) rig->expression_gaussians.push_back(g);
  }
  BindSkinning(*head, *rig);
  rig->head = std::move(head);
  return rig;
}

absl::StatusOr<std::shared_ptr<const AvatarRig>> BuildAvatarRig(std::shared_ptr<const HeadModel> head,
                                                                 int sample_resolution,
                                                                 int map_resolution) {
  ASSIGN_OR_RETURN(UvBindings samples, RasterizeUvBindings(*head, sample_resolution));
  auto bindings = std::make_shared<const UvBindings>(std::move(samples));
  std::shared_ptr<const UvBindings> map_bindings = bindings;
  if (map_resolution != sample_resolution) {
    ASSIGN_OR_RETURN(UvBindings maps, RasterizeUvBindings(*head, map_resolution));
    map_bindings = std::make_shared<const UvBindings>(std::move(maps));
  }
  return AssembleAvatarRig(std::move(head), std::move(bindings), std::move(map_bindings));
}

absl::StatusOr<std::shared_ptr<const AvatarRig>> AvatarRigCache::Get(
    std::shared_ptr<const HeadModel> head, int sample_resolution, int map_resolution) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto key = std::make_tuple(head.get(), sample_resolution, map_resolution);
  auto it = rigs_.find(key);
  if (it != rigs_.end()) return it->second;
  ASSIGN_OR_RETURN(auto rig, BuildAvatarRig(std::move(head), sample_resolution, map_resolution));
  rigs_.emplace(key, rig);
  return rig;
}

}  // namespace gaia
