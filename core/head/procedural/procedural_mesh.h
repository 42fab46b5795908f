// File: procedural_mesh.h (internal to the procedural head)
//
// The neutral mesh of the procedural head before it becomes a HeadModel: vertices tagged with
// the part they belong to and the facts the rig and blendshapes need (jaw weight, eyelid
// closed position), triangles with per-corner UVs in named atlas islands, and the vertex sets
// the joint regressor averages. The layout constants below place the features (metres, y up,
// z out of the face, +x the subject's left); docs/procedural-head.md gives the proportions.
#pragma once

#include <array>
#include <vector>

#include "core/head/landmark_embedding.h"
#include "core/util/math.h"

namespace gaia::procedural {

enum class Part : uint8_t {
  kSkin, kLeftEyeball, kRightEyeball, kLeftEar, kRightEar, kMouthCavity, kUpperTeeth, kLowerTeeth,
  kHairShell
};

// kNeck holds the neck and the upper torso (shoulders, chest, back).
enum class Island : uint8_t {
  kFace, kScalp, kNeck, kLeftEar, kRightEar, kLeftEyeball, kRightEyeball, kMouthCavity,
  kUpperTeeth, kLowerTeeth, kHairShell, kCount
};

// Layout constants of the neutral head (metres). Eye centres at y 0.031, 63 mm apart; the
// vertical proportions are those of an average adult (pupil to vertex 115 mm, to subnasale
// 46 mm, to the lip line 67 mm, to the menton 114 mm).
inline constexpr double kEyeX = 0.0315;         // |x| of the eyeball centres
inline constexpr double kEyeCutY = 0.0295;      // row where the lids meet when closed
inline constexpr double kEyeballRadius = 0.0125;
inline constexpr double kCorneaBulge = 0.0008;
inline constexpr double kAlmondHalfWidth = 0.0145;   // canthus to eyeball centre, in x
// Open lid margins (relaxed: the upper lid covers the top ~1.5 mm of the iris, the lower lid
// touches its bottom), the apex of each toward the nose (upper) or the temple (lower).
inline constexpr double kUpperLidHeight = 0.0062;    // upper margin's apex above kEyeCutY
inline constexpr double kLowerLidHeight = 0.0036;    // lower margin's lowest point below it
inline constexpr double kNasionY = 0.040;
inline constexpr double kNoseTipY = -0.004;          // pronasale
inline constexpr double kSubnasaleY = -0.0155;
inline constexpr double kAlaX = 0.0135, kAlaY = -0.0095;  // centre of each nostril wing
inline constexpr double kMouthY = -0.036;            // lip line (the mouth slit row)
inline constexpr double kMouthHalfWidth = 0.0245;    // |x| of the lip corners
// Vermilion outline (the "lips" region): half-ellipses above and below the lip line.
inline constexpr double kUpperLipHeight = 0.0082, kUpperLipHalfWidth = 0.0265;
inline constexpr double kLowerLipHeight = 0.0098, kLowerLipHalfWidth = 0.0240;
inline constexpr double kChinY = -0.067;             // pogonion
inline constexpr double kMentonY = -0.083;           // lowest point of the chin
inline constexpr double kHairlineY = 0.085;          // face island / scalp island boundary
inline constexpr double kNeckY = -0.098;             // face island ends, neck island begins
inline constexpr double kShoulderY = -0.235;         // shoulder line (acromion level)
inline constexpr double kTorsoBottomY = -0.34;       // the open lower ring of the torso

struct VertexInfo {
  Part part = Part::kSkin;
  Vec3d p = Vec3d::Zero();           // neutral position
  Vec3d lid_closed = Vec3d::Zero();  // position with the eyelid closed (lid vertices only)
  int lid_eye = -1;                  // 0 left (+x), 1 right, −1 not an eyelid vertex
  double jaw = 0.0;                  // LBS weight of the jaw joint
  // The weight the displacement fields part the lips by (displacement_field.h) where it differs
  // from the jaw's: on the mouth slit the lips split sharply to the corners (0 upper, 1 lower),
  // and the cavity behind them follows; −1 elsewhere.
  double lip_split = -1.0;
  double FieldJaw() const { return lip_split >= 0.0 ? lip_split : jaw; }
  double front = 0.0;                // 1 on the front of the face, 0 at the sides and back
};

struct Mesh {
  std::vector<VertexInfo> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<Eigen::Vector3i> uv_faces;
  std::vector<Vec2d> uv;
  std::vector<Island> face_island;
  std::vector<int> root_ring, neck_ring, jaw_anchors;  // skin vertices the regressor averages
  std::array<std::vector<int>, 2> eye_equator;          // eyeball rings through the centres
  std::array<Vec3d, 2> eye_centre;                       // left, right
  std::array<Vec3d, 2> ear_anchor;                       // where each ear meets the head
  // Front of each dental arch: the teeth move rigidly with the shape fields sampled there, i.e.
  // with the lips in front of them.
  Vec3d upper_teeth_front = Vec3d::Zero(), lower_teeth_front = Vec3d::Zero();
  std::vector<int> mouth_rim;                            // skin vertices around the slit
  std::vector<double> mouth_rim_theta;                   // angle of each rim vertex (π left corner)

  int AddVertex(const VertexInfo& v) {
    vertices.push_back(v);
    return static_cast<int>(vertices.size()) - 1;
  }
  // `local` in [0,1]² is placed inside the island's atlas rectangle.
  int AddUv(Island island, Vec2d local);
  void AddTriangle(Eigen::Vector3i v, Eigen::Vector3i t, Island island) {
    faces.push_back(v);
    uv_faces.push_back(t);
    face_island.push_back(island);
  }
};

// Atlas rectangle [u0, v0, u1, v1] of an island. Islands never overlap: the rectangles are
// disjoint except that the scalp's holds the ears' and eyeballs' in the part its map leaves empty.
Eigen::Vector4d IslandRect(Island island);

void BuildSkin(Mesh& mesh);        // first: defines eye centres, the mouth rim, ear anchors
void BuildEyeballs(Mesh& mesh);
void BuildEars(Mesh& mesh);
void BuildMouth(Mesh& mesh);       // cavity behind the rim, upper and lower teeth
void BuildHairShell(Mesh& mesh);   // the surface hair Gaussians are bound to (procedural_hair_shell.cc)
// The 68 iBUG landmarks on the finished mesh (procedural_landmarks.cc, docs/procedural-head.md).
LandmarkEmbedding BuildLandmarks(const Mesh& mesh);

// Gaussian bump exp(−½ Σ ((p − c)/s)²).
inline double Bump(const Vec3d& p, const Vec3d& c, const Vec3d& s) {
  return std::exp(-0.5 * ((p - c).cwiseQuotient(s)).squaredNorm());
}

}  // namespace gaia::procedural
