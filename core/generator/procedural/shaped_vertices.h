// File: shaped_vertices.h
//
// T + B_S(β): the identity's neutral head (no expression, no pose), for painting and as the
// rest state that expression strain is measured against.
#pragma once

#include <vector>

#include "core/head/head_model.h"

namespace gaia {

Points3f ShapedVertices(const HeadModel& head, const std::vector<float>& beta);

}  // namespace gaia
