// File: skin_surface.h (internal to the procedural head)
//
// The continuous skin surface S(λ, y) of the procedural head: longitude λ (0 = front, +π/2 =
// the subject's left, +x) and height y. A horizontal superellipse ring per height gives the
// skull, the neck and the upper torso (shoulders, chest, back); facial relief (brow ridge,
// sockets, nose, cheekbones, cheeks, muzzle, philtrum, lips, chin, temples) is added along the
// ring normal on the front; around each eye the skin wraps a lid ellipsoid.
#pragma once

#include <array>

#include "core/util/math.h"

namespace gaia::procedural {

// The cranium: above kCraniumBaseY the rings shrink to the vertex at kCraniumBaseY + kCraniumHalfHeight.
inline constexpr double kCraniumBaseY = 0.035;
inline constexpr double kCraniumHalfHeight = 0.111;

double EyeX(int eye);                        // +kEyeX (left) or −kEyeX (right)
double FrontWeight(double lambda);           // 1 facing forward, 0 from ±80° on
Vec3d EyeCentre(int eye);                    // eyeball centre, just behind the face surface
Vec3d EarAnchor(int ear);                    // skin point the ear grows from
// z of the lid ellipsoid around eyeball centre `c` at (x, y) (clamped at its silhouette).
double LidZ(double x, double y, const Vec3d& c);
// Almond coordinates of a point for eye e: u ∈ (−1, 1) between the canthi.
double AlmondU(double x, int eye);
// Heights of eye e's open upper and lower lid margins at almond coordinate u (kEyeCutY at |u| ≥ 1).
double UpperMarginY(double u, int eye);
double LowerMarginY(double u, int eye);
// Height of the nose relief over the face at (x, y) (0 away from the nose).
double NoseHeight(double x, double y);
// The bare ring (no relief) at (λ, y) and its horizontal outward normal.
Vec3d RingPoint(double lambda, double y, Vec3d* normal);
// Skin position at (λ, y), sockets wrapped around the given eyeball centres.
Vec3d SkinPoint(double lambda, double y, const std::array<Vec3d, 2>& eye_centres);

}  // namespace gaia::procedural
