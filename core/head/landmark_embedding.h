// File: landmark_embedding.h
//
// LandmarkEmbedding: the 68 facial landmarks of the iBUG 300-W convention as points of a head's
// surface, each a triangle of HeadModel::faces and barycentric coordinates on it (FLAME's
// landmark embedding: `lmk_faces_idx`, `lmk_bary_coords`). Any mesh of the model, posed or not,
// then has its 68 3D landmarks
//
//   L_i = Σ_k b_ik · V[f_i,k] + F_i · o_i     k = 0, 1, 2 (the corners a, b, c of triangle f_i)
//
// where o_i is an offset off the surface in the triangle's own frame F_i = TriangleFrame(a, b, c),
// so that it turns with the skin under any pose; zero unless the model says otherwise (FLAME's
// files carry none; `lmk_offsets` in a model npz). A detector reads some points at a depth other
// than the skin's: the procedural head measures where face-api reads its brows, eye corners and
// lips on turned views (core/head/procedural/landmark_detector_offsets.h), and o_i moves those
// points to the depth whose projection follows the detector as the head turns.
//
// iBUG order: 0–16 jaw line (from the image's left, i.e. the subject's right), 17–21 and 22–26
// the brows (subject's right, then left), 27–30 nose bridge, 31–35 nose base, 36–41 and 42–47
// the eyes (same order), 48–59 outer lips, 60–67 inner lips. The jaw line is a silhouette: on a
// real face the contour points slide over the surface as the head turns, so a fixed surface
// point matches the image only near frontal views. Pose estimation uses the inner points
// kFirstInnerLandmark…67 (FLAME's static embedding holds exactly these 51).
//
//   const HeadModel& head = ...;                 // head.landmarks from its source
//   Points3f lmk = LandmarkPoints(head.landmarks, head.faces, posed.vertices);   // [68, 3]
#pragma once

#include <array>
#include <cmath>

#include "absl/status/status.h"
#include "core/util/math.h"

namespace gaia {

inline constexpr int kNumLandmarks = 68;
inline constexpr int kFirstInnerLandmark = 17;  // 0–16: the jaw line (silhouette)
inline constexpr int kNumInnerLandmarks = kNumLandmarks - kFirstInnerLandmark;  // 51

struct LandmarkEmbedding {
  // Triangle index of landmark i, or −1 where the model defines no such point.
  std::array<int, kNumLandmarks> face = [] {
    std::array<int, kNumLandmarks> f{};
    f.fill(-1);
    return f;
  }();
  // Barycentric coordinates of landmark i on its triangle's corners (faces.row(face[i])).
  std::array<Eigen::Vector3f, kNumLandmarks> bary{};
  // Offset o_i off the surface in the frame F_i of the point's triangle (model units).
  std::array<Eigen::Vector3f, kNumLandmarks> offset = [] {
    std::array<Eigen::Vector3f, kNumLandmarks> o;
    o.fill(Eigen::Vector3f::Zero());
    return o;
  }();

  bool defined(int i) const { return face[i] >= 0; }
  int count() const;
  bool empty() const { return count() == 0; }
  // True when exactly the 51 inner points 17–67 are defined (FLAME's static embedding).
  bool inner_only() const;
};

inline constexpr float kMaxLandmarkOffset = 0.05f;  // |o_i|, model units

// Every defined point has a triangle in [0, num_faces) and finite barycentric coordinates,
// each ≥ −1e-4 and summing to 1 (±1e-4), and a finite offset no longer than kMaxLandmarkOffset;
// undefined points have none. INVALID_ARGUMENT names `field`[i] and the limit.
absl::Status ValidateLandmarkEmbedding(const LandmarkEmbedding& embedding, int num_faces,
                                       const char* field = "landmarks");

// F = [t u n] (columns) of the triangle (a, b, c): t along b − a, n the unit normal along
// (b − a) × (c − a), u = n × t. Templated for automatic differentiation (core/photo).
template <typename T>
Eigen::Matrix<T, 3, 3> TriangleFrame(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b,
                                     const Eigen::Matrix<T, 3, 1>& c) {
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> t = (b - a) / sqrt((b - a).squaredNorm());
  const Eigen::Matrix<T, 3, 1> normal = (b - a).cross(c - a);
  const Eigen::Matrix<T, 3, 1> n = normal / sqrt(normal.squaredNorm());
  Eigen::Matrix<T, 3, 3> f;
  f << t, n.cross(t), n;
  return f;
}

// Landmark i (defined) on `vertices`, its offset included: Σ_k b_ik v_k + TriangleFrame(v_0, v_1, v_2)·o_i.
Vec3d LandmarkPoint(const LandmarkEmbedding& embedding, const Faces3i& faces, const Points3f& vertices, int i);

// [68, 3]: the landmarks on `vertices` (any [V, 3] positions of the model: template, shaped,
// posed), offsets included. Rows of points the embedding does not define are NaN. `embedding`
// must be valid for `faces`, and `faces` for `vertices`.
Points3f LandmarkPoints(const LandmarkEmbedding& embedding, const Faces3i& faces,
                        const Points3f& vertices);

// The (triangle, barycentric) of the point of triangle `face` nearest to `p` (Ericson's
// closest-point-on-triangle regions), and its squared distance.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3f bary = Eigen::Vector3f::Zero();
  double distance2 = 0.0;
};
SurfacePoint ClosestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c,
                                    int face);

}  // namespace gaia
