// File: uv_masks.h
//
// UV region masks: the head's vertex regions (HeadModel::masks) carried to texels. A texel
// belongs to a region when the barycentric interpolation of the region's vertex indicator at
// its binding is ≥ 0.5 (on a triangle with all three vertices in the region it is 1, on a
// border triangle it is the share of the region's corners, weighted by position). Invalid
// texels belong to no region.
//
//   face      M of Eq. 6: where the expression branch may act (face ∪ lips ∪ mouth_interior ∪
//             teeth); a model without a "face" region has an empty M (no expression appearance).
//   mouth     where M ⊙ δA may also offset positions and scales (Sec. 3.4.1–3.4.2):
//             lips ∪ mouth_interior ∪ teeth.
//   eyeballs  left_eyeball ∪ right_eyeball (Sec. 3.4.3).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "core/head/head_model.h"
#include "core/uv/uv_bindings.h"

namespace gaia {

using TexelMask = std::vector<uint8_t>;  // [T·T], 1 = in the region

// Union of the named vertex regions (missing names contribute nothing).
TexelMask RegionTexelMask(const HeadModel& model, const UvBindings& bindings,
                          std::initializer_list<std::string_view> regions);

struct UvMasks {
  TexelMask face;      // M
  TexelMask mouth;     // ⊂ M
  TexelMask eyeballs;
};

UvMasks BuildUvMasks(const HeadModel& model, const UvBindings& bindings);

}  // namespace gaia
