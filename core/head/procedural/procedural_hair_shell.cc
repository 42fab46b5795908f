// The hair shell of the procedural head: a surface around the skull that hair Gaussians are
// bound to. The generator places each of them on the identity's own hair by a position offset
// (or hides it), so the shell is only their rest place and skinning: a cap kHairLift above the
// scalp from the crown down to the widest ring of the skull, continued as a curtain that hangs
// straight down the sides and back, clear of the ears, to the shoulders. In front the cap
// reaches down to kFringeY (room for a fringe) and the curtain leaves the face open. Rows are
// cosine-spaced over the cap, even on the curtain; UVs are (longitude, arc length from the
// crown), the face opening left as a hole in the island.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/head/procedural/procedural_mesh.h"
#include "core/head/procedural/skin_surface.h"

namespace gaia::procedural {
namespace {

constexpr double kHairLift = 0.008;          // cap above the scalp
constexpr double kWideY = 0.040;             // the cap becomes the curtain here
constexpr double kFringeY = 0.062;           // lowest cap row in front
constexpr double kCurtainBottomY = -0.215;
constexpr double kFaceOpening = 62.0 * kDeg;  // |λ| of the curtain's front edges
constexpr int kColumns = 72;
constexpr int kCapRows = 14, kCurtainRows = 14;

const Vec3d kShellCentre(0.0, 0.035, -0.014);

// Cap point: the skin pushed out by kHairLift away from the skull's centre.
Vec3d CapPoint(double lambda, double y, const Mesh& mesh) {
  const Vec3d skin = SkinPoint(lambda, y, mesh.eye_centre);
  const Vec3d radial = skin - kShellCentre;
  return skin + kHairLift * radial.normalized();
}

// Curtain point: below the cap, straight down from the widest ring, at least kHairLift outside
// the skin beneath it (the neck, the shoulders) and outside the ears. Radii are horizontal, about
// the skull's vertical axis.
Vec3d CurtainPoint(double lambda, double y, const Mesh& mesh) {
  const Vec3d wide = CapPoint(lambda, kWideY, mesh);
  const Vec2d wide_xz(wide.x(), wide.z() - kShellCentre.z());
  Vec3d normal;
  const Vec3d ring = RingPoint(lambda, y, &normal);
  const double skin_r = std::hypot(ring.x(), ring.z() - kShellCentre.z()) + kHairLift;
  const double ears = 0.096 * std::abs(std::sin(lambda)) * SmoothStep(-0.03, -0.015, y);
  const Vec2d xz = wide_xz.normalized() * std::max({wide_xz.norm(), skin_r, ears});
  return {xz.x(), y, kShellCentre.z() + xz.y()};
}

}  // namespace

void BuildHairShell(Mesh& mesh) {
  std::vector<double> ys;
  const double top = kCraniumBaseY + kCraniumHalfHeight;
  for (int k = 1; k <= kCapRows; ++k) {
    const double phi = std::acos((kWideY - kCraniumBaseY) / kCraniumHalfHeight) * k / kCapRows;
    ys.push_back(std::min(top, kCraniumBaseY + kCraniumHalfHeight * std::cos(phi)));
  }
  for (int k = 1; k <= kCurtainRows; ++k) ys.push_back(kWideY + (kCurtainBottomY - kWideY) * k / kCurtainRows);
  const int nr = static_cast<int>(ys.size());
  // Columns at even longitudes from −180°; a point exists unless it is in the face opening.
  auto lambda_of = [](int c) { return -kPi + 2 * kPi * c / kColumns; };
  auto exists = [&](int r, int c) {
    return ys[r] >= kFringeY || std::abs(lambda_of(c)) >= kFaceOpening - 1e-9;
  };
  VertexInfo v;
  v.part = Part::kHairShell;
  v.p = Vec3d(0, top, kShellCentre.z()) + Vec3d(0, kHairLift, 0);
  const int pole = mesh.AddVertex(v);
  std::vector<std::vector<int>> id(nr, std::vector<int>(kColumns, -1));
  for (int r = 0; r < nr; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      if (!exists(r, c)) continue;
      v.p = ys[r] >= kWideY ? CapPoint(lambda_of(c), ys[r], mesh) : CurtainPoint(lambda_of(c), ys[r], mesh);
      id[r][c] = mesh.AddVertex(v);
    }
  }
  // v by the mean arc length down the back columns.
  std::vector<double> arc(nr, 0.0);
  double length = 0;
  for (int r = 0; r < nr; ++r) {
    double sum = 0;
    int n = 0;
    for (int c = 0; c < kColumns; ++c) {
      if (std::abs(lambda_of(c)) < 90 * kDeg) continue;
      const Vec3d& above = r == 0 ? mesh.vertices[pole].p : mesh.vertices[id[r - 1][c]].p;
      sum += (mesh.vertices[id[r][c]].p - above).norm();
      ++n;
    }
    length += sum / n;
    arc[r] = length;
  }
  auto uv = [&](int r, double lambda) {
    return mesh.AddUv(Island::kHairShell, {(lambda + kPi) / (2 * kPi), r < 0 ? 1.0 : 1.0 - arc[r] / length});
  };
  for (int c = 0; c < kColumns; ++c) {
    const int c1 = (c + 1) % kColumns;
    const double l0 = lambda_of(c), l1 = c1 == 0 ? kPi : lambda_of(c1);
    mesh.AddTriangle({pole, id[0][c], id[0][c1]}, {uv(-1, 0.5 * (l0 + l1)), uv(0, l0), uv(0, l1)}, Island::kHairShell);
    for (int r = 0; r + 1 < nr; ++r) {
      const int a = id[r][c], b = id[r][c1], cc = id[r + 1][c], d = id[r + 1][c1];
      if (a < 0 || b < 0 || cc < 0 || d < 0) continue;
      const int ta = uv(r, l0), tb = uv(r, l1), tc = uv(r + 1, l0), td = uv(r + 1, l1);
      mesh.AddTriangle({a, cc, b}, {ta, tc, tb}, Island::kHairShell);
      mesh.AddTriangle({b, cc, d}, {tb, tc, td}, Island::kHairShell);
    }
  }
}

}  // namespace gaia::procedural
