// File: landmark_model.h
//
// LandmarkModel: the 68 landmarks of a HeadModel (HeadModel::landmarks, landmark_embedding.h) as a
// closed-form function of the parameters the photo fit solves for — the leading n_shape β, the
// leading n_expr ψ (together c), the jaw's axis-angle θ₂ and the two eyelid coefficients e — with
// every other parameter zero (root, neck and eyes unposed, no translation). It is FLAME's LBS
// (lbs.h) restricted to the corners k of each landmark's triangle. With only the jaw posed,
// G₀ = G₁ = [I | J], G₂ = [R₂ | J₂] and A₂ = [R₂ | J₂ − R₂J₂], so exactly
//
//   x_k(c, θ₂) = T_k + Σ_l c_l S_l,k + Σ_f feat_f(θ₂) P_f,k      shaped + jaw pose correctives
//   J₂(c)      = J₂(T) + Σ_l c_l J₂(S_l)                          the regressed jaw joint
//   v_k        = x_k + W_k2 (R₂ − I)(x_k − J₂) + e_l E^l_k + e_r E^r_k
//   L_i        = Σ_k b_ik v_k = P_i + (R₂ − I)(Q_i − w_i J₂) + e_l E^l_i + e_r E^r_i
//
// with P_i = Σ_k b_ik x_k, Q_i = Σ_k b_ik W_k2 x_k, w_i = Σ_k b_ik W_k2 (P and Q affine in c and
// in the 9 jaw features feat = R₂ − I, row-major), plus, for a point with an offset o_i off the
// surface (landmark_embedding.h), TriangleFrame(v_0, v_1, v_2)·o_i from its three posed corners.
// Evaluate<T> is templated so that an automatic-differentiation solver (landmark_fit.h) can run
// it on dual numbers.
//
//   const LandmarkModel model(head, 14, 14);
//   Eigen::Vector3d p = model.Evaluate<double>(i, beta, psi, jaw, eyelids);   // model units
#pragma once

#include <array>
#include <cmath>
#include <variant>

#include "core/head/head_model.h"
#include "core/util/math.h"

namespace gaia {

class LandmarkModel {
 public:
  // `head` must be valid (ValidateHeadModel); n_shape ≤ head.n_shape, n_expr ≤ head.n_expr.
  LandmarkModel(const HeadModel& head, int n_shape, int n_expr) : LandmarkModel(head, head.landmarks, n_shape, n_expr) {}
  // The same with another embedding of the head's surface (jaw_contour.h re-binds the jaw line).
  LandmarkModel(const HeadModel& head, const LandmarkEmbedding& embedding, int n_shape, int n_expr);

  int n_shape() const { return n_shape_; }
  int n_expr() const { return n_expr_; }
  bool defined(int i) const { return !std::holds_alternative<std::monostate>(points_[i]); }

  // Landmark i (defined(i)) for β = shape[0..n_shape), ψ = expr[0..n_expr), θ₂ = jaw[0..3), e = eyelids[0..2).
  template <typename T>
  Eigen::Matrix<T, 3, 1> Evaluate(int i, const T* shape, const T* expr, const T* jaw, const T* eyelids) const;

 private:
  // An affine function of (c, feat): constant + Σ_l c_l·dirs.col(l) + Σ_f feat_f·pose.col(f).
  struct Affine {
    Vec3d constant = Vec3d::Zero();
    Eigen::Matrix<double, 3, Eigen::Dynamic> dirs;
    Eigen::Matrix<double, 3, 9> pose = Eigen::Matrix<double, 3, 9>::Zero();
  };
  // One vertex v_k, or the barycentric blend of a triangle's: x (P or Q's terms), W_k2, E^l, E^r.
  struct Skinned {
    Affine p, q;
    double w = 0;
    Vec3d eyelid_left = Vec3d::Zero(), eyelid_right = Vec3d::Zero();
  };
  // A point off the surface: its triangle's posed corners v_0, v_1, v_2, blended by b_ik, and o_i.
  struct OffSurface {
    std::array<Skinned, 3> corners;
    Vec3d bary = Vec3d::Zero();
    Vec3d offset = Vec3d::Zero();
  };
  // Nothing for a point the embedding leaves undefined, Σ_k b_ik v_k for one on the skin.
  using Point = std::variant<std::monostate, Skinned, OffSurface>;

  template <typename T>
  Eigen::Matrix<T, 3, 1> Apply(const Affine& a, const T* shape, const T* expr, const Eigen::Matrix<T, 3, 3>& d) const;
  template <typename T>
  Eigen::Matrix<T, 3, 1> Pose(const Skinned& s, const T* shape, const T* expr, const Eigen::Matrix<T, 3, 3>& d,
                              const Eigen::Matrix<T, 3, 1>& j2, const T* eyelids) const;

  int n_shape_, n_expr_;
  std::array<Point, kNumLandmarks> points_;
  Affine jaw_joint_;  // J₂(c) (its pose part is zero)
};

// R(θ) by Rodrigues' formula, exact to first order at θ = 0 (where dual numbers need the limit).
template <typename T>
Eigen::Matrix<T, 3, 3> AxisAngleToMatrix(const T* theta) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T angle2 = theta[0] * theta[0] + theta[1] * theta[1] + theta[2] * theta[2];
  Eigen::Matrix<T, 3, 3> k;
  k << T(0), -theta[2], theta[1], theta[2], T(0), -theta[0], -theta[1], theta[0], T(0);
  Eigen::Matrix<T, 3, 3> r = Eigen::Matrix<T, 3, 3>::Identity();
  if (angle2 < T(1e-24)) return r + k;
  const T angle = sqrt(angle2);
  return r + (sin(angle) / angle) * k + ((T(1) - cos(angle)) / angle2) * (k * k);
}

template <typename T>
Eigen::Matrix<T, 3, 1> LandmarkModel::Apply(const Affine& a, const T* shape, const T* expr,
                                             const Eigen::Matrix<T, 3, 3>& d) const {
  Eigen::Matrix<T, 3, 1> out = a.constant.cast<T>();
  for (int l = 0; l < n_shape_; ++l) out += a.dirs.col(l).cast<T>() * shape[l];
  for (int l = 0; l < n_expr_; ++l) out += a.dirs.col(n_shape_ + l).cast<T>() * expr[l];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out += a.pose.col(3 * r + c).cast<T>() * d(r, c);
  }
  return out;
}

template <typename T>
Eigen::Matrix<T, 3, 1> LandmarkModel::Evaluate(int i, const T* shape, const T* expr, const T* jaw,
                                                const T* eyelids) const {
  const Point& pt = points_[i];
  const Eigen::Matrix<T, 3, 3> d = AxisAngleToMatrix(jaw) - Eigen::Matrix<T, 3, 3>::Identity();
  const Eigen::Matrix<T, 3, 1> j2 = Apply(jaw_joint_, shape, expr, Eigen::Matrix<T, 3, 3>::Zero().eval());
  const auto* off = std::get_if<OffSurface>(&pt);
  if (off == nullptr) return Pose(std::get<Skinned>(pt), shape, expr, d, j2, eyelids);
  std::array<Eigen::Matrix<T, 3, 1>, 3> v;
  for (int k = 0; k < 3; ++k) v[k] = Pose(off->corners[k], shape, expr, d, j2, eyelids);
  return off->bary[0] * v[0] + off->bary[1] * v[1] + off->bary[2] * v[2] +
         TriangleFrame(v[0], v[1], v[2]) * off->offset.cast<T>();
}

template <typename T>
Eigen::Matrix<T, 3, 1> LandmarkModel::Pose(const Skinned& s, const T* shape, const T* expr,
                                            const Eigen::Matrix<T, 3, 3>& d, const Eigen::Matrix<T, 3, 1>& j2,
                                            const T* eyelids) const {
  const Eigen::Matrix<T, 3, 1> p = Apply(s.p, shape, expr, d);
  const Eigen::Matrix<T, 3, 1> q = Apply(s.q, shape, expr, d);
  return p + d * (q - T(s.w) * j2) + s.eyelid_left.cast<T>() * eyelids[0] + s.eyelid_right.cast<T>() * eyelids[1];
}

}  // namespace gaia
