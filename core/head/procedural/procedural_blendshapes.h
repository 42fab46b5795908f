// File: procedural_blendshapes.h (internal to the procedural head)
//
// The shape (β) and expression (ψ) bases and the eyelid blendshapes of the procedural head.
// Leading components are semantic displacement fields (see procedural_head.h); the rest are
// small smooth fields: products of two low-frequency cosines along random directions, masked
// to the face for expressions. Rigid parts (eyeballs, teeth, ears) move as wholes under shape
// and not at all under expression.
#pragma once

#include "core/head/procedural/procedural_mesh.h"
#include "core/util/math.h"

namespace gaia::procedural {

// Fills shapedirs [n_shape + n_expr, V*3] component-major.
void FillBlendshapes(const Mesh& mesh, int n_shape, int n_expr, MatXfR& shapedirs);

// Eyelid blendshape of eye 0 (left) or 1 (right): closed minus open position, [V, 3].
Points3f EyelidBlendshape(const Mesh& mesh, int eye);

}  // namespace gaia::procedural
