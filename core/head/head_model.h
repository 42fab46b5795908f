// File: head_model.h
//
// HeadModel: the arrays of a FLAME-compatible morphable head (Li et al. 2017, "FLAME"), with the
// same meaning as FLAME's own fields, plus SMIRK's optional eyelid blendshapes and named vertex
// region masks. Two sources fill it: BuildProceduralHead() (the licence-clean embedded default)
// and LoadHeadModelNpz() (a converted FLAME file, see docs/flame-npz.md). Everything downstream
// (LBS, UV embedding, Gaussian skinning) sees only this struct.
//
// Storage is component-major for the blendshape bases: `shapedirs.row(l)` is component l as a
// flat [V*3] vector (x0 y0 z0 x1 ...), i.e. FLAME's shapedirs[:, :, l] flattened. Rows
// 0..n_shape-1 are identity (β), rows n_shape..n_shape+n_expr-1 are expression (ψ).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/head/landmark_embedding.h"
#include "core/util/math.h"

namespace gaia {

// FLAME's joints, in pose order [global, neck, jaw, left eye, right eye].
enum Joint : int { kRootJoint = 0, kNeckJoint = 1, kJawJoint = 2, kLeftEyeJoint = 3, kRightEyeJoint = 4 };
inline constexpr int kNumJoints = 5;
// Pose-corrective features: (R_j − I) of joints 1..4, each 3×3 row-major.
inline constexpr int kNumPoseFeatures = 9 * (kNumJoints - 1);
inline constexpr std::array<int, kNumJoints> kFlameParents = {-1, 0, 1, 1, 1};
inline constexpr int kFlameShapeDim = 300;
inline constexpr int kFlameExprDim = 100;

struct HeadModel {
  std::string name;                 // "procedural" or the npz path
  Points3f v_template;              // [V, 3] mean head T
  int n_shape = 0;                  // identity components (β)
  int n_expr = 0;                   // expression components (ψ)
  MatXfR shapedirs;                 // [n_shape + n_expr, V*3] blendshape bases B_S ∪ B_E
  MatXfR posedirs;                  // [36, V*3] pose correctives P (FLAME posedirs[:, :, k])
  MatXfR j_regressor;               // [5, V] dense joint regressor
  MatXfR weights;                   // [V, 5] LBS weights W
  std::array<int, kNumJoints> parents = kFlameParents;
  Faces3i faces;                    // [F, 3] triangles into v_template
  Points2f uv;                      // [T, 2] UV coordinates vt (u right, v up, in [0, 1])
  Faces3i uv_faces;                 // [F, 3] triangles into uv, parallel to faces
  Points3f l_eyelid;                // [V, 3] or empty: left eyelid blendshape (after LBS)
  Points3f r_eyelid;                // [V, 3] or empty: right eyelid blendshape (after LBS)
  // Region name → sorted vertex indices. Names used by the pipeline: "face", "left_eyeball",
  // "right_eyeball", "lips", "mouth_interior", "scalp", "neck", "left_ear", "right_ear".
  std::map<std::string, std::vector<int>> masks;
  // The 68 iBUG landmarks on the surface (landmark_embedding.h); empty when the source has none.
  // Not part of the rig: nothing it renders depends on it.
  LandmarkEmbedding landmarks;

  int num_vertices() const { return static_cast<int>(v_template.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
  bool has_eyelids() const { return l_eyelid.rows() > 0; }
};

// Checks every array's shape against V, F, T, n_shape, n_expr, that values are finite, face and
// uv indices in range, parents a valid chain, weights rows summing to 1 (±1e-3), masks and the
// landmark embedding valid. Returns INVALID_ARGUMENT naming the field and the expected shape.
absl::Status ValidateHeadModel(const HeadModel& model);

}  // namespace gaia
