// Separate parts of the procedural head: eyeballs (UV spheres facing +z with a corneal bulge),
// ears (cupped sheets with a helix rim), the mouth cavity (loops behind the lip slit, closed
// by a back wall) and the upper and lower teeth (horseshoe ribbons).
#include <cmath>

#include "core/head/procedural/procedural_mesh.h"
#include "core/head/procedural/skin_surface.h"

namespace gaia::procedural {
namespace {

// Sphere rings θ_k = kπ/K (θ = 0 looks forward), M segments; the poles get one UV per fan
// triangle so the polar UV disc stays injective.
void BuildEyeball(Mesh& mesh, int eye) {
  constexpr int kRings = 16, kSegments = 24;
  const Part part = eye == 0 ? Part::kLeftEyeball : Part::kRightEyeball;
  const Island island = eye == 0 ? Island::kLeftEyeball : Island::kRightEyeball;
  const Vec3d c = mesh.eye_centre[eye];
  auto point = [&](int k, int m) {
    const double theta = kPi * k / kRings, alpha = 2 * kPi * m / kSegments;
    const double bulge = kCorneaBulge * std::max(0.0, 1.0 - Square(theta / (0.45)));
    const double r = kEyeballRadius + bulge;
    return Vec3d(c.x() + r * std::sin(theta) * std::cos(alpha),
                 c.y() + r * std::sin(theta) * std::sin(alpha), c.z() + r * std::cos(theta));
  };
  // Polar UV disc, radius ∝ (θ/π)^0.55: more texels on the iris and pupil, fewer at the back.
  auto uv = [&](int k, double m) {
    const double r = 0.5 * std::pow(static_cast<double>(k) / kRings, 0.55), alpha = 2 * kPi * m / kSegments;
    return mesh.AddUv(island, {0.5 + r * std::cos(alpha), 0.5 + r * std::sin(alpha)});
  };
  VertexInfo v;
  v.part = part;
  v.p = point(0, 0);
  const int front = mesh.AddVertex(v);
  std::vector<std::vector<int>> ring(kRings, std::vector<int>(kSegments));
  std::vector<std::vector<int>> ring_uv(kRings, std::vector<int>(kSegments + 1));
  for (int k = 1; k < kRings; ++k) {
    for (int m = 0; m < kSegments; ++m) {
      v.p = point(k, m);
      ring[k][m] = mesh.AddVertex(v);
      if (k == kRings / 2) mesh.eye_equator[eye].push_back(ring[k][m]);
    }
    for (int m = 0; m <= kSegments; ++m) ring_uv[k][m] = uv(k, m);
  }
  v.p = point(kRings, 0);
  const int back = mesh.AddVertex(v);
  const int front_uv = uv(0, 0);
  for (int m = 0; m < kSegments; ++m) {
    const int m1 = (m + 1) % kSegments;
    mesh.AddTriangle({front, ring[1][m], ring[1][m1]}, {front_uv, ring_uv[1][m], ring_uv[1][m + 1]},
                     island);
    for (int k = 1; k + 1 < kRings; ++k) {
      mesh.AddTriangle({ring[k][m], ring[k + 1][m], ring[k + 1][m1]},
                       {ring_uv[k][m], ring_uv[k + 1][m], ring_uv[k + 1][m + 1]}, island);
      mesh.AddTriangle({ring[k][m], ring[k + 1][m1], ring[k][m1]},
                       {ring_uv[k][m], ring_uv[k + 1][m + 1], ring_uv[k][m + 1]}, island);
    }
    const int last = kRings - 1;
    mesh.AddTriangle({ring[last][m], back, ring[last][m1]},
                     {ring_uv[last][m], uv(kRings, m + 0.5), ring_uv[last][m + 1]}, island);
  }
}

// Ear: polar sheet (radius r ∈ [0, 1], angle α) standing off the side of the head, attached
// along its front edge, with a rolled helix near the rim and a concha bowl in the middle.
void BuildEar(Mesh& mesh, int ear) {
  constexpr int kRings = 7, kSegments = 22;
  const double side = ear == 0 ? 1.0 : -1.0;
  const Part part = ear == 0 ? Part::kLeftEar : Part::kRightEar;
  const Island island = ear == 0 ? Island::kLeftEar : Island::kRightEar;
  const Vec3d anchor = mesh.ear_anchor[ear];
  const Vec3d up = Vec3d(0, 0.97, -0.24).normalized();
  const Vec3d back = Vec3d(0, -0.24, -0.97).normalized();
  const Vec3d out(side, 0, 0);
  auto point = [&](double r, double alpha) {
    const double across = std::cos(alpha), along = std::sin(alpha);  // α = 0: back edge
    const double stand_off = 0.002 + 0.011 * r * (0.5 + 0.5 * across);
    const double helix = 0.0028 * std::exp(-0.5 * Square((r - 0.88) / 0.07));
    const double concha = -0.0045 * std::exp(-0.5 * Square(r / 0.38));
    const double lobe = along < 0 ? 1.0 + 0.15 * -along : 1.0;  // fuller lobe at the bottom
    return Vec3d(anchor + 0.030 * r * lobe * along * up + 0.016 * r * (0.55 + 0.45 * across) * back +
                 (stand_off + helix + concha) * out);
  };
  VertexInfo v;
  v.part = part;
  v.p = point(0, 0);
  const int centre = mesh.AddVertex(v);
  const int centre_uv = mesh.AddUv(island, {0.5, 0.5});
  std::vector<std::vector<int>> ring(kRings + 1, std::vector<int>(kSegments));
  std::vector<std::vector<int>> ring_uv(kRings + 1, std::vector<int>(kSegments));
  for (int k = 1; k <= kRings; ++k) {
    const double r = static_cast<double>(k) / kRings;
    for (int m = 0; m < kSegments; ++m) {
      const double alpha = 2 * kPi * m / kSegments;
      v.p = point(r, alpha);
      ring[k][m] = mesh.AddVertex(v);
      ring_uv[k][m] = mesh.AddUv(island, {0.5 + 0.5 * r * std::cos(alpha), 0.5 + 0.5 * r * std::sin(alpha)});
    }
  }
  for (int m = 0; m < kSegments; ++m) {
    const int m1 = (m + 1) % kSegments;
    mesh.AddTriangle({centre, ring[1][m], ring[1][m1]}, {centre_uv, ring_uv[1][m], ring_uv[1][m1]},
                     island);
    for (int k = 1; k < kRings; ++k) {
      mesh.AddTriangle({ring[k][m], ring[k + 1][m], ring[k + 1][m1]},
                       {ring_uv[k][m], ring_uv[k + 1][m], ring_uv[k + 1][m1]}, island);
      mesh.AddTriangle({ring[k][m], ring[k + 1][m1], ring[k][m1]},
                       {ring_uv[k][m], ring_uv[k + 1][m1], ring_uv[k][m1]}, island);
    }
  }
}

// Cavity: K loops behind the rim, each point i moving from its rim vertex toward an ellipse
// (taller and deeper inside), then a back wall fanned to a centre vertex. The upper half
// follows the head, the lower half the jaw; loop 1 copies the rim's weights.
void BuildCavity(Mesh& mesh) {
  constexpr int kLoops = 5;
  constexpr double kDepth = 0.032, kHalfHeight = 0.013;
  const int n = static_cast<int>(mesh.mouth_rim.size());
  double rim_z = 0.0;
  for (int v : mesh.mouth_rim) rim_z += mesh.vertices[v].p.z() / n;
  const double centre_y = kMouthY - 0.002;
  std::vector<std::vector<int>> loop(kLoops + 1, std::vector<int>(n));
  std::vector<std::vector<int>> loop_uv(kLoops + 1, std::vector<int>(n + 1));
  loop[0] = mesh.mouth_rim;
  for (int k = 0; k <= kLoops; ++k) {
    const double t = static_cast<double>(k) / kLoops;
    for (int i = 0; i < n; ++i) {
      const double theta = mesh.mouth_rim_theta[i];
      if (k > 0) {
        const VertexInfo& rim = mesh.vertices[mesh.mouth_rim[i]];
        VertexInfo v;
        v.part = Part::kMouthCavity;
        const double grow = std::sin(t * kPi / 2);
        v.p = Vec3d(rim.p.x() * (1.0 - 0.35 * t * t),
                    rim.p.y() + (centre_y + kHalfHeight * std::sin(theta) - rim.p.y()) * grow,
                    rim.p.z() - kDepth * t);
        const double angular = SmoothStep(0.3, -0.3, std::sin(theta));
        const double inward = std::min(1.0, 2 * t);
        v.jaw = Lerp(rim.jaw, angular, inward);
        v.lip_split = Lerp(rim.FieldJaw(), angular, inward);
        v.front = rim.front;
        loop[k][i] = mesh.AddVertex(v);
      }
      loop_uv[k][i] = mesh.AddUv(Island::kMouthCavity, {static_cast<double>(i) / n, 1.0 - 0.9 * t});
    }
    loop_uv[k][n] = mesh.AddUv(Island::kMouthCavity, {1.0, 1.0 - 0.9 * t});
  }
  VertexInfo wall;
  wall.part = Part::kMouthCavity;
  wall.p = Vec3d(0, centre_y, rim_z - kDepth - 0.004);
  wall.jaw = 0.5;
  const int wall_v = mesh.AddVertex(wall);
  for (int i = 0; i < n; ++i) {
    const int i1 = (i + 1) % n;
    const int t1 = i + 1;
    for (int k = 0; k < kLoops; ++k) {
      mesh.AddTriangle({loop[k][i], loop[k][i1], loop[k + 1][i1]},
                       {loop_uv[k][i], loop_uv[k][t1], loop_uv[k + 1][t1]}, Island::kMouthCavity);
      mesh.AddTriangle({loop[k][i], loop[k + 1][i1], loop[k + 1][i]},
                       {loop_uv[k][i], loop_uv[k + 1][t1], loop_uv[k + 1][i]}, Island::kMouthCavity);
    }
    const int wall_uv = mesh.AddUv(Island::kMouthCavity, {(i + 0.5) / n, 0.0});
    mesh.AddTriangle({loop[kLoops][i], loop[kLoops][i1], wall_v},
                     {loop_uv[kLoops][i], loop_uv[kLoops][t1], wall_uv}, Island::kMouthCavity);
  }
}

// Teeth: a ribbon along the dental arch (half-ellipse, 19 mm wide and 24 mm deep per side for
// the upper teeth) with a box cross-section (outer, bottom/top edge, inner) over arch angles
// ±80°, capped at both ends.
void BuildTeeth(Mesh& mesh, bool upper, double front_z) {
  constexpr int kSamples = 17;
  constexpr double kThickness = 0.006, kArchSpan = 80.0 * kPi / 180.0;
  const double half_width = upper ? 0.0195 : 0.0182, depth = upper ? 0.024 : 0.0225;
  const double top = upper ? kMouthY + 0.007 : kMouthY - 0.0030;
  const double bottom = upper ? kMouthY - 0.0020 : kMouthY - 0.0075;
  const double fz = upper ? front_z : front_z - 0.0015;
  const Vec3d centre(0, 0.5 * (top + bottom), fz - depth);
  (upper ? mesh.upper_teeth_front : mesh.lower_teeth_front) = Vec3d(0, centre.y(), fz);
  const Part part = upper ? Part::kUpperTeeth : Part::kLowerTeeth;
  const Island island = upper ? Island::kUpperTeeth : Island::kLowerTeeth;
  // Cross-section corners: outer-top, outer-bottom, inner-bottom, inner-top (inset: 0 or 1).
  std::vector<std::array<int, 4>> section(kSamples);
  std::vector<std::array<int, 5>> section_uv(kSamples);
  for (int s = 0; s < kSamples; ++s) {
    const double a = -kArchSpan + 2 * kArchSpan * s / (kSamples - 1);
    const double corners[4][2] = {{0, top}, {0, bottom}, {1, bottom}, {1, top}};
    for (int q = 0; q < 4; ++q) {
      const double inset = corners[q][0] * kThickness;
      VertexInfo v;
      v.part = part;
      v.jaw = upper ? 0.0 : 1.0;
      v.p = Vec3d(centre.x() + (half_width - inset) * std::sin(a), corners[q][1],
                  centre.z() + (depth - inset) * std::cos(a));
      section[s][q] = mesh.AddVertex(v);
    }
    for (int q = 0; q <= 4; ++q) {
      section_uv[s][q] = mesh.AddUv(island, {static_cast<double>(s) / (kSamples - 1), 0.1 + 0.2 * q});
    }
  }
  for (int s = 0; s + 1 < kSamples; ++s) {
    for (int q = 0; q < 4; ++q) {
      const int q1 = (q + 1) % 4;
      mesh.AddTriangle({section[s][q], section[s][q1], section[s + 1][q1]},
                       {section_uv[s][q], section_uv[s][q + 1], section_uv[s + 1][q + 1]}, island);
      mesh.AddTriangle({section[s][q], section[s + 1][q1], section[s + 1][q]},
                       {section_uv[s][q], section_uv[s + 1][q + 1], section_uv[s + 1][q]}, island);
    }
  }
  for (int s : {0, kSamples - 1}) {  // end caps, UVs in the strip's margin
    const double u = s == 0 ? 0.02 : 0.98;
    const int a = mesh.AddUv(island, {u, 0.01}), b = mesh.AddUv(island, {u + (s == 0 ? 0.01 : -0.01), 0.04});
    const int c = mesh.AddUv(island, {u, 0.07});
    mesh.AddTriangle({section[s][0], section[s][1], section[s][2]}, {a, b, c}, island);
    const int d = mesh.AddUv(island, {u, 0.92}), e = mesh.AddUv(island, {u + (s == 0 ? 0.01 : -0.01), 0.95});
    const int f = mesh.AddUv(island, {u, 0.98});
    mesh.AddTriangle({section[s][0], section[s][2], section[s][3]}, {d, e, f}, island);
  }
}

}  // namespace

void BuildEyeballs(Mesh& mesh) {
  for (int eye = 0; eye < 2; ++eye) BuildEyeball(mesh, eye);
}

void BuildEars(Mesh& mesh) {
  for (int ear = 0; ear < 2; ++ear) BuildEar(mesh, ear);
}

void BuildMouth(Mesh& mesh) {
  double lip_z = -1.0;
  for (int v : mesh.mouth_rim) lip_z = std::max(lip_z, mesh.vertices[v].p.z());
  BuildCavity(mesh);
  BuildTeeth(mesh, /*upper=*/true, lip_z - 0.0075);
  BuildTeeth(mesh, /*upper=*/false, lip_z - 0.0100);
}

}  // namespace gaia::procedural
