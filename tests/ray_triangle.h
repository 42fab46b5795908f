// File: ray_triangle.h
//
// RayTriangle: the distance t > 0 along origin + t·dir at which the ray meets triangle (a, b, c)
// (Möller–Trumbore), or nullopt; for tests that look through a head along a ray.
#pragma once

#include <cmath>
#include <optional>

#include "core/util/math.h"

namespace gaia {

inline std::optional<double> RayTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& origin,
                                         const Vec3d& dir) {
  const Vec3d e1 = b - a, e2 = c - a, h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-14) return std::nullopt;
  const Vec3d s = origin - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Vec3d q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = e2.dot(q) / det;
  if (!(t > 1e-9)) return std::nullopt;
  return t;
}

}  // namespace gaia
