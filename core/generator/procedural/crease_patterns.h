// File: crease_patterns.h
//
// Where expression creases form on a face and along which direction the skin must be compressed
// for them to show (GAIA Sec. 3.2.2's motivation: wrinkles are expression-dependent detail):
//
//   forehead lines   horizontal, above the brows         compression along y (brows raised)
//   glabella lines   two vertical lines between the brows compression along x (brows furrowed)
//   crow's feet      rays from each outer eye corner      compression along y (smile, squint)
//   nasolabial fold  nose wing → past the mouth corner    compression across the fold (smile)
//   lip lines        vertical lines on the lips           compression along x (pucker)
//
// A pattern's profile is −1 on a crease line (shaded dark), positive on the lit ridge beside it,
// 0 elsewhere; weight fades the pattern in and out over its area. Positions are head-frame
// coordinates (face_anchors.h) of the template surface.
#pragma once

#include <array>

#include "core/head/face_anchors.h"
#include "core/util/math.h"

namespace gaia {

struct CreasePattern {
  Vec3f axis = Vec3f::UnitY();  // compression direction, model axes (projected to the surface)
  float profile = 0;            // −1 crease … +0.4 ridge
  float weight = 0;             // 0 … 1
};

inline constexpr int kMaxCreases = 3;

// Patterns active at `p` (template position) on a surface of normal `normal`; returns how many
// were written to `out` (≤ kMaxCreases). `on_lips` selects the lip lines.
int CreasesAt(const FaceAnchors& anchors, const Vec3f& p, const Vec3f& normal, bool on_lips,
              std::array<CreasePattern, kMaxCreases>& out);

}  // namespace gaia
