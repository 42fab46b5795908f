// File: landmark_embedding.h
//
// LandmarkEmbedding: the 68 facial landmarks of the iBUG 300-W convention as points of a head's
// surface, each a triangle of HeadModel::faces and barycentric coordinates on it (FLAME's
// landmark embedding: `lmk_faces_idx`, `lmk_bary_coords`). Any mesh of the model, posed or not,
// then has its 68 3D landmarks
//
//   L_i = Σ_k b_ik · V[f_i,k]          k = 0, 1, 2 (the corners of triangle f_i)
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

  bool defined(int i) const { return face[i] >= 0; }
  int count() const;
  bool empty() const { return count() == 0; }
  // True when exactly the 51 inner points 17–67 are defined (FLAME's static embedding).
  bool inner_only() const;
};

// Every defined point has a triangle in [0, num_faces) and finite barycentric coordinates,
// each ≥ −1e-4 and summing to 1 (±1e-4). INVALID_ARGUMENT names `field`[i] and the limit.
absl::Status ValidateLandmarkEmbedding(const LandmarkEmbedding& embedding, int num_faces,
                                       const char* field = "landmarks");

// [68, 3]: the landmarks on `vertices` (any [V, 3] positions of the model: template, shaped,
// posed). Rows of points the embedding does not define are NaN. `embedding` must be valid for
// `faces`, and `faces` for `vertices`.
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
