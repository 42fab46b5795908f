// File: jaw_contour.h
//
// JawContour: the jaw line as a silhouette (landmark_embedding.h: points 0–16 are where the face
// outline is seen, not fixed surface points). Each cheek point i (0–5 and 11–16; the chin 6–10
// stays where the embedding puts it) gets a horizontal band of candidate surface points: the face
// region's vertices within kBandHalfHeight of its rest height on its side, from the midline out to
// the embedded point. For a posed, projected head the point is re-bound to the candidate that lies
// furthest outward (the embedded point included) along the face's horizontal image axis a (perpendicular to the projected
// nose-bridge-to-chin line, signed away from the face's centre):
//
//   v_i* = argmax_{v ∈ band_i}  s_i · a·π(v)        s_i = sign(a·(π(L_i) − c))
//
// so on the side turned away the point slides onto the silhouette, and on the near side (where no
// candidate lies further out than the embedded point) it stays (3DDFA's "landmark marching").
//
//   const JawContour contour(head);
//   LandmarkEmbedding e = contour.Rebind(head.landmarks, posed_vertices, camera);
#pragma once

#include <array>
#include <vector>

#include "core/head/head_model.h"
#include "core/render/camera.h"

namespace gaia {

class JawContour {
 public:
  static constexpr double kBandHalfHeight = 0.003;  // metres of rest height around the point

  explicit JawContour(const HeadModel& head);

  // `embedding` with its cheek points moved to the silhouette of `vertices` ([V, 3], the posed
  // head in the model frame) seen by `camera`. Points the head defines no band for are kept.
  LandmarkEmbedding Rebind(const LandmarkEmbedding& embedding, const Points3f& vertices, const Camera& camera) const;

 private:
  Faces3i faces_;
  std::array<std::vector<int>, 17> bands_;  // candidate vertices per jaw-line point
  std::vector<int> vertex_face_;            // a triangle holding each vertex (−1: none)
  std::vector<int> vertex_corner_;          // its corner index there
};

}  // namespace gaia
