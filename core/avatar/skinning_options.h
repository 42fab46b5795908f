// File: skinning_options.h
//
// Switches of the generalized skinning function (Eq. 10).
#pragma once

namespace gaia {

struct SkinningOptions {
  // Table 2's ablation: each Gaussian takes the blend weights of its binding's nearest vertex
  // (largest barycentric weight) instead of the barycentric interpolation W_g.
  bool nearest_blendweight = false;
  // Rotate the degree-1 SH band with the Gaussian's rotation, so baked view-dependent shading
  // turns with the head (band 1 transforms as a vector). Off reproduces plain 3DGS semantics
  // (SH stays in world axes), as GGHead/AGORA do.
  bool rotate_sh = true;
};

}  // namespace gaia
