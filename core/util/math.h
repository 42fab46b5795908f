// File: math.h
//
// Eigen aliases shared by core/ and named numerics. Row-major fixed-size types follow the
// storage order of FLAME's arrays (V×3 positions, 4×4 transforms written row by row).
#pragma once

#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gaia {

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec2f = Eigen::Vector2f;
using Vec2d = Eigen::Vector2d;
using Mat3f = Eigen::Matrix3f;
using Mat3d = Eigen::Matrix3d;
using Mat4f = Eigen::Matrix4f;
using Mat4d = Eigen::Matrix4d;

// N×3 float positions, one row per vertex (FLAME's `v_template` layout).
using Points3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
// N×3 int triangles (FLAME's `f` / `ft` layout).
using Faces3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
// N×2 float UV coordinates (FLAME's `vt`: u right, v up).
using Points2f = Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor>;
// Dense row-major float matrix.
using MatXfR = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;  // one degree in radians

template <typename T>
constexpr T Square(T x) { return x * x; }

template <typename T>
constexpr T Clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

// a + (b − a)·t, evaluated to a's type (Eigen vectors included).
template <typename T, typename S>
T Lerp(const T& a, const std::type_identity_t<T>& b, S t) { return a + (b - a) * t; }

// Hermite smoothstep on [e0, e1].
template <typename T>
constexpr T SmoothStep(T e0, T e1, T x) {
  const T t = Clamp((x - e0) / (e1 - e0), T(0), T(1));
  return t * t * (T(3) - T(2) * t);
}

}  // namespace gaia
