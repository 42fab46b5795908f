// File: skin_surface.h (internal to the procedural head)
//
// The continuous skin surface S(λ, y) of the procedural head: longitude λ (0 = front, +π/2 =
// the subject's left, +x) and height y. A horizontal superellipse ring per height gives the
// skull and neck; facial relief (brow ridge, sockets, nose, cheekbones, lips, chin) is added
// along the ring normal on the front; around each eye the skin wraps a lid ellipsoid.
#pragma once

#include <array>

#include "core/util/math.h"

namespace gaia::procedural {

inline constexpr double kCraniumCentreY = 0.02;
inline constexpr double kCraniumHalfHeight = 0.095;

double EyeX(int eye);                        // +kEyeX (left) or −kEyeX (right)
double FrontWeight(double lambda);           // 1 facing forward, 0 from ±80° on
Vec3d EyeCentre(int eye);                    // eyeball centre, just behind the face surface
Vec3d EarAnchor(int ear);                    // skin point the ear grows from
// z of the lid ellipsoid around eyeball centre `c` at (x, y) (clamped at its silhouette).
double LidZ(double x, double y, const Vec3d& c);
// Almond coordinates of a point for eye e: u ∈ (−1, 1) between the canthi.
double AlmondU(double x, int eye);
// Heights of the open upper and lower lid margins at almond coordinate u (kEyeCutY at |u| ≥ 1).
double UpperMarginY(double u);
double LowerMarginY(double u);
// Skin position at (λ, y), sockets wrapped around the given eyeball centres.
Vec3d SkinPoint(double lambda, double y, const std::array<Vec3d, 2>& eye_centres);

}  // namespace gaia::procedural
