// The skin of the procedural head: a lofted surface (horizontal superellipse rings whose radii
// follow a cranium profile above the ears and a knot table down through the neck to the
// shoulders and upper torso), facial relief added along the ring normals, eye sockets wrapped
// around lid ellipsoids, two eyelid slits and the mouth slit cut along grid rows. Eyelid
// vertices are stored folded onto the open lid margins, with their closed positions beside them
// for the eyelid blendshapes.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/head/procedural/procedural_mesh.h"
#include "core/head/procedural/skin_surface.h"

namespace gaia::procedural {
namespace {

constexpr double kFaceHalfAngle = 60.0 * kDeg;
constexpr double kLidTuck = 0.0008;  // folded lid skin tucks this far behind the margin
// A shut lid bulges this much further over the cornea, fading to the margins and canthi: the
// lid's thickness, so that no drawn shape brings the cornea through it.
constexpr double kClosedLidBulge = 0.0004;

std::vector<double> Linspace(double a, double b, int intervals) {
  std::vector<double> out;
  for (int i = 1; i <= intervals; ++i) out.push_back(a + (b - a) * i / intervals);
  return out;
}

// Row heights from the crown down: cosine-spaced over the cranium, then bands that land exactly
// on the eye and mouth slits (denser around the eyes and lips), the neck and the torso.
std::vector<double> RowHeights() {
  std::vector<double> ys;
  const double phi_end = std::acos((kHairlineY - kCraniumBaseY) / kCraniumHalfHeight);
  constexpr int kCraniumRows = 16;
  for (int k = 1; k <= kCraniumRows; ++k) {
    ys.push_back(kCraniumBaseY + kCraniumHalfHeight * std::cos(phi_end * k / kCraniumRows));
  }
  for (auto [a, b, n] : {std::tuple{kHairlineY, 0.042, 14}, {0.042, kEyeCutY, 8}, {kEyeCutY, 0.018, 7},
                         {0.018, -0.024, 17}, {-0.024, kMouthY, 6}, {kMouthY, -0.050, 7},
                         {-0.050, kNeckY, 18}, {kNeckY, -0.160, 7}, {-0.160, -0.245, 9},
                         {-0.245, kTorsoBottomY, 3}}) {
    for (double y : Linspace(a, b, n)) ys.push_back(y);
  }
  return ys;
}

// Column longitudes, ascending from −180°: dense on the face, sparse at the back.
std::vector<double> ColumnAngles() {
  std::vector<double> half;  // 0 < λ < 180 (degrees)
  for (int d = 2; d <= 50; d += 2) half.push_back(d);
  for (int d = 55; d <= 100; d += 5) half.push_back(d);
  for (int d = 110; d <= 170; d += 10) half.push_back(d);
  std::vector<double> cols = {-180.0};
  for (auto it = half.rbegin(); it != half.rend(); ++it) cols.push_back(-*it);
  cols.push_back(0.0);
  cols.insert(cols.end(), half.begin(), half.end());
  for (double& c : cols) c *= kDeg;
  return cols;
}

int NearestIndex(const std::vector<double>& values, double target) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(values.size()); ++i) {
    if (std::abs(values[i] - target) < std::abs(values[best] - target)) best = i;
  }
  return best;
}

struct Grid {
  std::vector<double> ys, lambdas;
  int eye_row = 0, mouth_row = 0, neck_row = 0;
  // Island v of each row by arc length: the scalp's (crown 1 → neck row 0, measured behind the
  // ears) and the neck island's (neck row 1 → torso bottom 0, mean over all columns).
  std::vector<double> scalp_v, neck_v;
  std::vector<std::vector<int>> upper, lower;  // [row][col] vertex; lower differs on slits
  std::vector<std::vector<bool>> slit;         // [row][col] duplicated on a slit row
};

// Eyelid state of a skin vertex: folded onto the open margin, closed over the eyeball.
void FoldEyelid(VertexInfo& v, double y, bool below_slit, const Mesh& mesh) {
  for (int eye = 0; eye < 2; ++eye) {
    const double x = v.p.x();
    const double u = AlmondU(x, eye);
    if (std::abs(u) >= 1.0 || v.front <= 0.0) continue;
    const double upper = UpperMarginY(u, eye), lower = LowerMarginY(u, eye);
    const bool inside = y == kEyeCutY || (y < upper && y > lower);
    if (!inside) continue;
    const Vec3d& c = mesh.eye_centre[eye];
    v.lid_eye = eye;
    const double f = below_slit ? (kEyeCutY - y) / (kEyeCutY - lower) : (y - kEyeCutY) / (upper - kEyeCutY);
    v.lid_closed = Vec3d(x, y, LidZ(x, y, c) + kClosedLidBulge * (1.0 - f * f) * (1.0 - u * u));
    if (!below_slit) {
      v.p = Vec3d(x, upper, LidZ(x, upper, c) - kLidTuck * f);
    } else {
      v.p = Vec3d(x, lower, LidZ(x, lower, c) - kLidTuck * f);
    }
    return;
  }
}

// Jaw weight: 1 below the mouth slit (sharp between the lips, meeting at ½ toward the corners,
// soft at the cheeks), fading under the chin toward the throat and toward the ears.
double SkinJawWeight(double x, double y, double lambda, bool on_mouth_slit, bool below_slit) {
  double vertical;
  if (on_mouth_slit) {
    // Toward the commissure the two lips' weights meet at ½, so an opening jaw parts the lips
    // in an opening that tapers to the corners instead of tearing them open square.
    const double corner = SmoothStep(kMouthHalfWidth - 0.016, kMouthHalfWidth, std::abs(x));
    vertical = below_slit ? 1.0 - 0.5 * corner : 0.5 * corner;
  } else {
    const double m = 1.0 - SmoothStep(kMouthHalfWidth - 0.004, kMouthHalfWidth + 0.012, std::abs(x));
    const double band = 0.0005 + (1.0 - m) * 0.010;
    vertical = SmoothStep(kMouthY + band, kMouthY - band, y);
  }
  const double throat = SmoothStep(-0.110, -0.088, y);
  const double sides = SmoothStep(0.17, 0.57, std::cos(lambda));
  return vertical * throat * sides;
}

void AddGridVertices(Mesh& mesh, Grid& g) {
  const int nr = static_cast<int>(g.ys.size()), nc = static_cast<int>(g.lambdas.size());
  g.upper.assign(nr, std::vector<int>(nc, -1));
  g.lower = g.upper;
  g.slit.assign(nr, std::vector<bool>(nc, false));
  for (int r = 0; r < nr; ++r) {
    const double y = g.ys[r];
    for (int c = 0; c < nc; ++c) {
      const double lambda = g.lambdas[c];
      VertexInfo v;
      v.p = SkinPoint(lambda, y, mesh.eye_centre);
      v.front = FrontWeight(lambda);
      const double x = v.p.x();
      const bool eye_slit = r == g.eye_row && v.front > 0.0 &&
                            (std::abs(AlmondU(x, 0)) < 1.0 || std::abs(AlmondU(x, 1)) < 1.0);
      const bool mouth_slit = r == g.mouth_row && v.front > 0.0 && std::abs(x) < kMouthHalfWidth;
      g.slit[r][c] = eye_slit || mouth_slit;
      for (bool below : {false, true}) {
        if (below && !g.slit[r][c]) break;
        VertexInfo copy = v;
        copy.jaw = SkinJawWeight(x, y, lambda, mouth_slit, below);
        if (mouth_slit) copy.lip_split = below ? 1.0 : 0.0;
        FoldEyelid(copy, y, below || (y < kEyeCutY), mesh);
        (below ? g.lower : g.upper)[r][c] = mesh.AddVertex(copy);
      }
      if (!g.slit[r][c]) g.lower[r][c] = g.upper[r][c];
    }
  }
}

Island CellIsland(double lambda_mid, double y_top, double y_bottom) {
  if (y_bottom < kNeckY - 1e-9) return Island::kNeck;
  if (std::abs(lambda_mid) < kFaceHalfAngle && y_top <= kHairlineY + 1e-9) return Island::kFace;
  return Island::kScalp;
}

// Per-corner UV of grid point (r, c); `lambda` is the unwrapped longitude of that corner.
Vec2d GridUv(Island island, const Grid& g, int r, double lambda) {
  switch (island) {
    case Island::kFace:
      return {(lambda + kFaceHalfAngle) / (2 * kFaceHalfAngle), (g.ys[r] - kNeckY) / (kHairlineY - kNeckY)};
    case Island::kNeck:
      return {(lambda + kPi) / (2 * kPi), g.neck_v[r]};
    default:
      return {(lambda + kPi) / (2 * kPi), r < 0 ? 1.0 : g.scalp_v[r]};
  }
}

// v of rows r0 … r1 by the mean arc length down the given columns from `top` (the crown pole,
// or row r0 itself when null): 1 at the top, 0 at row r1.
std::vector<double> ArcV(const Mesh& mesh, const Grid& g, int r0, int r1, const std::vector<int>& cols,
                         const Vec3d* top) {
  std::vector<double> arc(g.ys.size(), 0.0);
  double length = 0;
  for (int r = r0; r <= r1; ++r) {
    double sum = 0;
    for (int c : cols) {
      const Vec3d& p = mesh.vertices[g.upper[r][c]].p;
      if (r > r0) {
        sum += (p - mesh.vertices[g.lower[r - 1][c]].p).norm();
      } else if (top != nullptr) {
        sum += (p - *top).norm();
      }
    }
    length += sum / static_cast<double>(cols.size());
    arc[r] = length;
  }
  std::vector<double> v(g.ys.size(), 0.0);
  for (int r = r0; r <= r1; ++r) v[r] = 1.0 - arc[r] / length;
  return v;
}

void AddGridFaces(Mesh& mesh, const Grid& g, int pole) {
  const int nr = static_cast<int>(g.ys.size()), nc = static_cast<int>(g.lambdas.size());
  std::map<std::tuple<int, int, int, int>, int> uv_ids;  // (island, row, col, wrapped)
  auto uv = [&](Island island, int r, int c, bool wrapped, double lambda) {
    auto key = std::tuple{static_cast<int>(island), r, c, wrapped ? 1 : 0};
    auto it = uv_ids.find(key);
    if (it != uv_ids.end()) return it->second;
    return uv_ids[key] = mesh.AddUv(island, GridUv(island, g, r, lambda));
  };
  for (int c = 0; c < nc; ++c) {
    const int c1 = (c + 1) % nc;
    const bool wrap = c1 == 0;
    const double l0 = g.lambdas[c], l1 = wrap ? kPi : g.lambdas[c1];
    // Crown fan: the pole gets one UV per column.
    const Island top = CellIsland(0.5 * (l0 + l1), 1.0, g.ys[0]);
    mesh.AddTriangle({pole, g.upper[0][c], g.upper[0][c1]},
                     {uv(top, -1, c, false, 0.5 * (l0 + l1)), uv(top, 0, c, false, l0),
                      uv(top, 0, c1, wrap, l1)},
                     top);
    for (int r = 0; r + 1 < nr; ++r) {
      const Island island = CellIsland(0.5 * (l0 + l1), g.ys[r], g.ys[r + 1]);
      // Top corners sit below a slit on row r: use the lower copies there.
      const int a = g.lower[r][c], b = g.lower[r][c1];
      const int cc = g.upper[r + 1][c], d = g.upper[r + 1][c1];
      const int ta = uv(island, r, c, false, l0), tb = uv(island, r, c1, wrap, l1);
      const int tc = uv(island, r + 1, c, false, l0), td = uv(island, r + 1, c1, wrap, l1);
      mesh.AddTriangle({a, cc, b}, {ta, tc, tb}, island);
      mesh.AddTriangle({b, cc, d}, {tb, tc, td}, island);
    }
  }
}

// Rim of the mouth slit: left corner, upper lip copies left→right, right corner, lower copies
// right→left; θ runs π → 0 over the upper lip and 0 → −π under it.
void RecordMouthRim(Mesh& mesh, const Grid& g) {
  const int r = g.mouth_row, nc = static_cast<int>(g.lambdas.size());
  std::vector<int> cols;
  for (int c = 0; c < nc; ++c) if (g.slit[r][c]) cols.push_back(c);
  const int left = cols.front() - 1, right = cols.back() + 1;
  const double xl = mesh.vertices[g.upper[r][left]].p.x();
  const double xr = mesh.vertices[g.upper[r][right]].p.x();
  auto theta = [&](int v) { return kPi * (xr - mesh.vertices[v].p.x()) / (xr - xl); };
  mesh.mouth_rim.push_back(g.upper[r][left]);
  mesh.mouth_rim_theta.push_back(kPi);
  for (int c : cols) {
    mesh.mouth_rim.push_back(g.upper[r][c]);
    mesh.mouth_rim_theta.push_back(theta(g.upper[r][c]));
  }
  mesh.mouth_rim.push_back(g.upper[r][right]);
  mesh.mouth_rim_theta.push_back(0.0);
  for (auto it = cols.rbegin(); it != cols.rend(); ++it) {
    mesh.mouth_rim.push_back(g.lower[r][*it]);
    mesh.mouth_rim_theta.push_back(-kPi + theta(g.lower[r][*it]));
  }
}

void RecordRegressorSets(Mesh& mesh, const Grid& g) {
  const int nc = static_cast<int>(g.lambdas.size());
  const int root_row = NearestIndex(g.ys, -0.16), neck_row = NearestIndex(g.ys, -0.115);
  for (int c = 0; c < nc; ++c) {
    mesh.root_ring.push_back(g.upper[root_row][c]);
    mesh.neck_ring.push_back(g.upper[neck_row][c]);
  }
  // Jaw pivot: skin patches in front of each ear, averaged left with right.
  const int jaw_row = NearestIndex(g.ys, -0.002);
  for (double side : {1.0, -1.0}) {
    const int col = NearestIndex(g.lambdas, side * 85.0 * kDeg);
    for (int dr : {-1, 0}) {
      for (int dc : {0, 1}) mesh.jaw_anchors.push_back(g.upper[jaw_row + dr][col + dc]);
    }
  }
}

}  // namespace

void BuildSkin(Mesh& mesh) {
  for (int eye = 0; eye < 2; ++eye) mesh.eye_centre[eye] = EyeCentre(eye);
  for (int ear = 0; ear < 2; ++ear) mesh.ear_anchor[ear] = EarAnchor(ear);
  Grid g;
  g.ys = RowHeights();
  g.lambdas = ColumnAngles();
  g.eye_row = NearestIndex(g.ys, kEyeCutY);
  g.mouth_row = NearestIndex(g.ys, kMouthY);
  g.neck_row = NearestIndex(g.ys, kNeckY);
  VertexInfo crown;
  crown.p = SkinPoint(0.0, kCraniumBaseY + kCraniumHalfHeight, mesh.eye_centre);
  const int pole = mesh.AddVertex(crown);
  AddGridVertices(mesh, g);
  std::vector<int> back, all;
  for (int c = 0; c < static_cast<int>(g.lambdas.size()); ++c) {
    all.push_back(c);
    if (std::abs(g.lambdas[c]) >= 90.0 * kDeg) back.push_back(c);
  }
  g.scalp_v = ArcV(mesh, g, 0, g.neck_row, back, &crown.p);
  g.neck_v = ArcV(mesh, g, g.neck_row, static_cast<int>(g.ys.size()) - 1, all, nullptr);
  AddGridFaces(mesh, g, pole);
  RecordMouthRim(mesh, g);
  RecordRegressorSets(mesh, g);
}

}  // namespace gaia::procedural
