// File: baked_light.h
//
// The procedural identity's baked lighting (procedural_generator.h): a soft key light from the
// upper front and a fill from the other side, in the head's canonical frame, and each template
// vertex's cavity occlusion (how far its neighbours' mean lies above it along its normal, relative
// to the edge length: concave is darker), smoothed twice. A texel takes
// 1 + shading·(BakedLight(n)·occlusion − 1) of its albedo.
#pragma once

#include <vector>

#include "core/head/head_model.h"
#include "core/util/math.h"

namespace gaia {

// Occlusion ∈ [0.55, 1] of every vertex of the mesh `vertices` (the head's faces).
std::vector<float> VertexOcclusion(const HeadModel& head, const Points3f& vertices);

// Key and fill light on a surface of unit normal n.
float BakedLight(const Vec3f& n);

}  // namespace gaia
