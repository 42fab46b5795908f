// File: lid_edges.h
//
// The free edges of the eyelids: the mesh's boundary edges whose two vertices move with an eyelid
// blendshape (the lid slits). With the lids shut they meet across the eye; there a shut-lid
// Gaussian as wide as its texel spacing would reach past its lid's edge, and while the lid closes
// it would cover the eye ahead of the lid (shut_lids.h). LidEdgeDistances measures how far each
// point lies from the nearest of them.
#pragma once

#include <vector>

#include "core/head/head_model.h"
#include "core/util/math.h"

namespace gaia {

// Distance from each of `points` to the nearest lid edge of the mesh with vertex positions
// `vertices` (the head's faces); +inf for a head without eyelids.
std::vector<float> LidEdgeDistances(const HeadModel& head, const Points3f& vertices, const std::vector<Vec3f>& points);

}  // namespace gaia
