// File: shut_lids.h
//
// The shut lids of the procedural expression branch (expression_creases.h). The lid skin that
// closes an eye lies folded on the open lid margins (procedural_skin.cc): a shelf that faces up
// or down, its UV v-axis pointing into depth; the eyelid blendshapes unfold it over the eyeball
// and its v spacing grows ~6×. Its Gaussians are sized for the shut lid (ProceduralGenerator
// sizes them by the shut surface's texel spacing; open, that axis lies hidden in depth). Per
// frame each is turned by the rotation of its triangle's frame from the open lid to this frame's
// lid, V + e·L on the β-shaped head (rotation offsets are allowed outside the mouth, Sec. 3.4),
// and relit: the baked light of its triangle's own normal now (the mesh winds outward; a
// triangle that lies folded over in the open lid faces out once it unfolds), with the cavity
// occlusion going from the fold's to the shut lid's by the closure e, over the light it was
// painted with, and SH band 1 laid along that normal. A shut lid is
// then a smooth surface in the light, not a stack of edge-on plates in the fold's shadow that
// shows the eye through its gaps.
#pragma once

#include <array>
#include <vector>

#include "core/attributes/activation.h"
#include "core/generator/procedural_generator.h"

namespace gaia {

struct ShutLidTexel {
  int eye = 0;                       // whose closure moves it: 0 left (l_eyelid), 1 right
  std::array<Vec3f, 3> corner{};     // its triangle's vertices on the open β-shaped head
  std::array<Vec3f, 3> closing{};    // their displacement at closure 1
  Eigen::Matrix2f uv_inverse;        // inverse of the triangle's UV edge matrix
  Mat3f open_frame;                  // the triangle's frame (tangent, bitangent, normal), open
  bool flipped = false;              // its normal turned to the painted normal's side
  Vec3f rotation{};                  // Ā's raw rotation channels
  Eigen::Quaternionf painted_rotation;  // their activation
  std::array<float, kAttrColorChannels> colour{};  // Ā's raw colour channels
  Vec3f dc{};                        // the DC's display colour (kShC0 · c₀ + ½), as painted
  Vec3f band1_along{};               // band 1's component along the painted normal, per channel
  float open_light = 1;              // BakedLight · occlusion of the open lid (as painted)
  float open_occlusion = 1, shut_occlusion = 1;
};

// The texels of the face mask M (generator.mask_gaussians(), by index m) that an eyelid moves.
std::vector<std::pair<int, ShutLidTexel>> ShutLidTexels(const ProceduralGenerator& generator,
                                                         const GeneratedIdentity& identity, const Points3f& neutral);

// Writes the rotation and colour offsets of one shut-lid texel at closures `eyelids` over `delta`
// (its 22 raw channels); `shade` is the relative colour change the creases give it.
void TurnShutLid(const ShutLidTexel& lid, const std::array<float, 2>& eyelids, float shade,
                 const ActivationConstants& k, float* delta);

}  // namespace gaia
