// The procedural head's 68 iBUG landmarks, placed from its own construction: the lid margins of
// the eye almonds, the mouth slit's rim and the vermilion outline of the "lips" region, the nose
// relief (tip, alae, columella), the brows where the default painter draws them, and the jaw
// line. Each point is the nearest point of a skin triangle to a target on the surface, or the
// front-most skin triangle under a frontal (x, y), so it is a (triangle, barycentric) pair that
// follows the mesh through every blendshape and joint. Units are metres, +x the subject's left;
// iBUG's image-left side is the subject's right (−x). Last, the points face-api reads elsewhere on
// the rendered head move to where it reads them (landmark_detector_offsets.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/head/procedural/landmark_detector_offsets.h"
#include "core/head/procedural/procedural_mesh.h"
#include "core/head/procedural/skin_surface.h"

namespace gaia::procedural {
namespace {

// Which side of the mouth slit a point belongs to: the lips' copies coincide on the slit, and
// the jaw weight tells them apart (1 below, 0 above).
enum class Lip { kAny, kUpper, kLower };

bool SkinTriangle(const Mesh& mesh, int f) {
  for (int k = 0; k < 3; ++k) {
    if (mesh.vertices[mesh.faces[f][k]].part != Part::kSkin) return false;
  }
  return true;
}

bool OnSide(const Mesh& mesh, int f, Lip lip) {
  if (lip == Lip::kAny) return true;
  double jaw = 0;
  for (int k = 0; k < 3; ++k) jaw += mesh.vertices[mesh.faces[f][k]].FieldJaw() / 3.0;
  return (jaw >= 0.5) == (lip == Lip::kLower);
}

Vec3d Corner(const Mesh& mesh, int f, int k) { return mesh.vertices[mesh.faces[f][k]].p; }

// Nearest point of the skin (on the given side of the slit) to `target`.
SurfacePoint Nearest(const Mesh& mesh, const Vec3d& target, Lip lip = Lip::kAny) {
  SurfacePoint best;
  best.distance2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (!SkinTriangle(mesh, f) || !OnSide(mesh, f, lip)) continue;
    const SurfacePoint s = ClosestPointOnTriangle(target, Corner(mesh, f, 0), Corner(mesh, f, 1), Corner(mesh, f, 2), f);
    if (s.distance2 < best.distance2) best = s;
  }
  return best;
}

// Front-most skin point under the frontal position (x, y): a ray along −z.
SurfacePoint FrontHit(const Mesh& mesh, double x, double y) {
  SurfacePoint best;
  double best_z = -std::numeric_limits<double>::infinity();
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (!SkinTriangle(mesh, f)) continue;
    const Vec3d a = Corner(mesh, f, 0), b = Corner(mesh, f, 1), c = Corner(mesh, f, 2);
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-12) continue;
    const double v = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    const double w = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    const double u = 1 - v - w;
    if (u < -1e-9 || v < -1e-9 || w < -1e-9) continue;
    const double z = u * a.z() + v * b.z() + w * c.z();
    if (z <= best_z) continue;
    best_z = z;
    best.face = f;
    best.bary = Eigen::Vector3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(w));
  }
  return best;
}

// Eye e (0 left, +x; 1 right): the iBUG order runs from the image's left, so both eyes read
// [corner −x, upper, upper, corner +x, lower, lower] in almond coordinates u. The upper points sit
// at u = ∓0.38 (the mean iBUG shape's proportions), on the open margins.
void PlaceEye(const Mesh& mesh, int eye, int first, LandmarkEmbedding& e) {
  constexpr double kU[6] = {-1.0, -0.38, 0.38, 1.0, 0.38, -0.38};
  const Vec3d& c = mesh.eye_centre[eye];
  for (int k = 0; k < 6; ++k) {
    const double u = kU[k];
    const double x = EyeX(eye) + u * kAlmondHalfWidth;
    const double y = k == 0 || k == 3 ? kEyeCutY : (k < 3 ? UpperMarginY(u, eye) : LowerMarginY(u, eye));
    const SurfacePoint s = Nearest(mesh, Vec3d(x, y, LidZ(x, y, c)));
    e.face[first + k] = s.face;
    e.bary[first + k] = s.bary;
  }
}

// Rim of the mouth slit on one side, sorted by x, with the two corners: the inner lip line.
std::vector<Vec3d> RimLine(const Mesh& mesh, bool upper) {
  std::vector<Vec3d> line;
  for (size_t i = 0; i < mesh.mouth_rim.size(); ++i) {
    const double theta = mesh.mouth_rim_theta[i];
    if (theta == 0.0 || std::abs(theta) == kPi || (theta > 0) == upper) line.push_back(mesh.vertices[mesh.mouth_rim[i]].p);
  }
  std::sort(line.begin(), line.end(), [](const Vec3d& a, const Vec3d& b) { return a.x() < b.x(); });
  return line;
}

Vec3d OnLine(const std::vector<Vec3d>& line, double x) {
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    if (x <= line[i + 1].x() || i + 2 == line.size()) {
      const double t = Clamp((x - line[i].x()) / (line[i + 1].x() - line[i].x()), 0.0, 1.0);
      return (1 - t) * line[i] + t * line[i + 1];
    }
  }
  return line.front();
}

void Set(LandmarkEmbedding& e, int i, const SurfacePoint& s) {
  e.face[i] = s.face;
  e.bary[i] = s.bary;
}

// Outer lips 48–59 on the vermilion outline (kUpperLip*, kLowerLip*: the "lips" region), inner
// lips 60–67 on the slit's rim, upper and lower copies apart; x as fractions of the half-widths.
void PlaceMouth(const Mesh& mesh, LandmarkEmbedding& e) {
  const std::vector<Vec3d> upper = RimLine(mesh, true), lower = RimLine(mesh, false);
  Set(e, 48, Nearest(mesh, upper.front()));
  Set(e, 54, Nearest(mesh, upper.back()));
  constexpr double kUpperOuter[5] = {-0.65, -0.25, 0.0, 0.25, 0.65};   // 49–53
  for (int k = 0; k < 5; ++k) {
    const double u = kUpperOuter[k];
    Set(e, 49 + k, FrontHit(mesh, u * kUpperLipHalfWidth, kMouthY + kUpperLipHeight * std::sqrt(1 - u * u)));
  }
  constexpr double kLowerOuter[5] = {0.8, 0.4, 0.0, -0.4, -0.8};      // 55–59
  for (int k = 0; k < 5; ++k) {
    const double u = kLowerOuter[k];
    Set(e, 55 + k, FrontHit(mesh, u * kLowerLipHalfWidth, kMouthY - kLowerLipHeight * std::sqrt(1 - u * u)));
  }
  Set(e, 60, Nearest(mesh, upper.front()));
  Set(e, 64, Nearest(mesh, upper.back()));
  constexpr double kInner[3] = {-0.3, 0.0, 0.3};
  for (int k = 0; k < 3; ++k) {
    const double x = kInner[k] * kMouthHalfWidth;
    Set(e, 61 + k, Nearest(mesh, OnLine(upper, x), Lip::kUpper));
    Set(e, 67 - k, Nearest(mesh, OnLine(lower, x), Lip::kLower));
  }
}

// Nose 27–35: bridge from the eye-centre line down the dorsum to the tip (kNoseTipY) in thirds,
// the base from the outer foot of each ala (below and inside its centre kAlaX, kAlaY) halfway in
// to the columella just above the subnasale.
void PlaceNose(const Mesh& mesh, LandmarkEmbedding& e) {
  const double bridge_y = mesh.eye_centre[0].y();
  for (int k = 0; k < 4; ++k) Set(e, 27 + k, FrontHit(mesh, 0.0, bridge_y + (kNoseTipY - bridge_y) * k / 3.0));
  const double foot_x = kAlaX - 0.001, foot_y = kAlaY - 0.002;
  const std::array<std::array<double, 2>, 5> base = {{{-foot_x, foot_y},
                                                      {-0.0065, 0.5 * (foot_y + kSubnasaleY) - 0.0005},
                                                      {0.0, kSubnasaleY + 0.0008},
                                                      {0.0065, 0.5 * (foot_y + kSubnasaleY) - 0.0005},
                                                      {foot_x, foot_y}}};
  for (int k = 0; k < 5; ++k) Set(e, 31 + k, FrontHit(mesh, base[k][0], base[k][1]));
}

// Brows 17–26 on the centre line of the default painter's brows at its mean arch and height
// (appearance_painter.cc, BrowCentre), in the head frame of the eye centres (unit = their
// distance): x = 0.13 + 0.8 t from the inner end (t = 0) to the tail (t = 0.95, where the hairs
// thin out), y = 0.34 + 0.07 (1 − ((t − 0.62)/0.62)²) + 0.01 t. 17 is the subject's right tail, 21
// its inner end; 22 the left inner end … 26.
void PlaceBrows(const Mesh& mesh, LandmarkEmbedding& e) {
  const Vec3d origin = 0.5 * (mesh.eye_centre[0] + mesh.eye_centre[1]);
  const double unit = (mesh.eye_centre[0] - mesh.eye_centre[1]).norm();
  for (int k = 0; k < 5; ++k) {
    const double t = 0.95 * (4 - k) / 4.0;
    const double qx = 0.13 + 0.8 * t;
    const double qy = 0.34 + 0.07 * (1 - Square((t - 0.62) / 0.62)) + 0.01 * t;
    const double y = origin.y() + unit * qy;
    Set(e, 17 + k, FrontHit(mesh, origin.x() - unit * qx, y));
    Set(e, 26 - k, FrontHit(mesh, origin.x() + unit * qx, y));
  }
}

// Jaw line 0–16 at the heights of the mean iBUG shape scaled to this head (its eye line at
// kEyeCutY, its chin point 8 at the menton, 0.154 m per unit of that shape): 0–4 and 12–16 on
// the frontal silhouette of the cheeks (the ring's widest point, λ = ∓90°), 5–11 on the chin and
// jaw under their frontal positions.
void PlaceJawLine(const Mesh& mesh, LandmarkEmbedding& e) {
  constexpr double kScale = (kEyeCutY - kMentonY) / (0.0295 + 0.0920);  // of the shape's table
  auto y_of = [](double y) { return kEyeCutY + (y - 0.0295) * kScale; };
  constexpr double kSideY[5] = {0.0280, 0.0084, -0.0114, -0.0307, -0.0486};             // 0–4
  constexpr std::array<std::array<double, 2>, 4> kChin = {
      {{-0.0460, -0.0646}, {-0.0318, -0.0780}, {-0.0158, -0.0890}, {0.0, -0.0920}}};  // 5–8
  for (int k = 0; k < 5; ++k) {
    for (int side : {-1, 1}) {
      const Vec3d target = SkinPoint(side * kPi / 2, y_of(kSideY[k]), mesh.eye_centre);
      Set(e, side < 0 ? k : 16 - k, Nearest(mesh, target));
    }
  }
  for (int k = 0; k < 4; ++k) {
    Set(e, 5 + k, FrontHit(mesh, kChin[k][0] * kScale, y_of(kChin[k][1])));
    if (k < 3) Set(e, 11 - k, FrontHit(mesh, -kChin[k][0] * kScale, y_of(kChin[k][1])));
  }
}

// Moves each landmark the detector reads elsewhere (landmark_detector_offsets.h) by its offset:
// the lid's canthi over the nearest skin, the rest under the shifted frontal position; then off
// the skin to the depth the detector reads it at.
void ShiftToDetector(const Mesh& mesh, LandmarkEmbedding& e) {
  for (int i = 0; i < kNumLandmarks; ++i) {
    const auto [dx, dy] = kDetectorOffset[i];
    if (dx != 0 || dy != 0) {
      Vec3d p = Vec3d::Zero();
      for (int k = 0; k < 3; ++k) p += double(e.bary[i][k]) * Corner(mesh, e.face[i], k);
      Set(e, i, i >= 36 && i <= 47 ? Nearest(mesh, p + Vec3d(dx, dy, 0)) : FrontHit(mesh, p.x() + dx, p.y() + dy));
    }
    if (kDetectorDepth[i] == 0) continue;
    const int f = e.face[i];
    const Mat3d frame = TriangleFrame(Corner(mesh, f, 0), Corner(mesh, f, 1), Corner(mesh, f, 2));
    e.offset[i] = (frame.transpose() * Vec3d(0, 0, kDetectorDepth[i])).cast<float>();  // F_i⁻¹ = F_iᵀ
  }
}

}  // namespace

LandmarkEmbedding BuildLandmarks(const Mesh& mesh) {
  LandmarkEmbedding e;
  PlaceJawLine(mesh, e);
  PlaceBrows(mesh, e);
  PlaceNose(mesh, e);
  PlaceEye(mesh, 1, 36, e);  // the subject's right eye is on the image's left
  PlaceEye(mesh, 0, 42, e);
  PlaceMouth(mesh, e);
  ShiftToDetector(mesh, e);
  return e;
}

}  // namespace gaia::procedural
