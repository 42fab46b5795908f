// The procedural head: validity, determinism, UV islands, and that each rig control does what
// it says (jaw opens the mouth and moves only jaw-weighted vertices, eyes move only eyeballs,
// eyelids occlude the irises, semantic components move the right features).
#include "core/head/procedural_head.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <tuple>

#include "core/head/head_model_npz.h"
#include "core/head/lbs.h"
#include "gtest/gtest.h"
#include "tests/ray_triangle.h"

namespace gaia {
namespace GAIA_TEST_FILE {

const HeadModel& Head() { return ProceduralHead(); }

Points3f Pose(const FlameParams& p) {
  LbsEngine lbs(Head());
  PosedHead out;
  lbs.Pose(p, out);
  return out.vertices;
}

const std::vector<int>& Mask(const std::string& name) {
  auto it = Head().masks.find(name);
  EXPECT_NE(it, Head().masks.end()) << name;
  static const std::vector<int> empty;
  return it == Head().masks.end() ? empty : it->second;
}

bool InMask(const std::string& name, int v) {
  const auto& m = Mask(name);
  return std::binary_search(m.begin(), m.end(), v);
}

// Distance along the ray to the nearest triangle hit (Möller–Trumbore), with the face index.
std::optional<std::pair<double, int>> CastRay(const Points3f& vertices, const Faces3i& faces,
                                              const Vec3d& origin, const Vec3d& dir) {
  std::optional<std::pair<double, int>> best;
  for (int f = 0; f < faces.rows(); ++f) {
    const std::optional<double> t =
        RayTriangle(vertices.row(faces(f, 0)).transpose().cast<double>(), vertices.row(faces(f, 1)).transpose().cast<double>(),
                    vertices.row(faces(f, 2)).transpose().cast<double>(), origin, dir);
    if (t && (!best || *t < best->first)) best = std::pair{*t, f};
  }
  return best;
}

// Fraction of rays aimed at the iris of `eye` whose first hit is that eyeball.
double IrisVisibility(const Points3f& vertices, int eye) {
  const std::string eyeball = eye == 0 ? "left_eyeball" : "right_eyeball";
  const Vec3f c = (Head().j_regressor.row(kLeftEyeJoint + eye) * Head().v_template).transpose();
  int visible = 0, total = 0;
  for (double dx : {-0.003, 0.0, 0.003}) {
    for (double dy : {-0.0025, 0.0, 0.0025}) {
      const Vec3d origin(c.x() + dx, c.y() + dy, 0.5);
      const auto hit = CastRay(vertices, Head().faces, origin, Vec3d(0, 0, -1));
      ++total;
      if (hit && InMask(eyeball, Head().faces(hit->second, 0))) ++visible;
    }
  }
  return static_cast<double>(visible) / total;
}

TEST(ProceduralHead, IsAValidFlameCompatibleModel) {
  const HeadModel& h = Head();
  EXPECT_TRUE(ValidateHeadModel(h).ok()) << ValidateHeadModel(h);
  EXPECT_EQ(h.n_shape, 300);
  EXPECT_EQ(h.n_expr, 100);
  EXPECT_EQ(h.parents, kFlameParents);
  EXPECT_TRUE(h.has_eyelids());
  EXPECT_GT(h.num_vertices(), 5000);
  EXPECT_TRUE(h.v_template.allFinite() && h.shapedirs.allFinite() && h.uv.allFinite());
}

TEST(ProceduralHead, RegeneratesBitIdentically) {
  const HeadModel a = BuildProceduralHead();
  const HeadModel& b = Head();
  EXPECT_TRUE(a.v_template == b.v_template);
  EXPECT_TRUE(a.shapedirs == b.shapedirs);
  EXPECT_TRUE(a.weights == b.weights);
  EXPECT_TRUE(a.j_regressor == b.j_regressor);
  EXPECT_TRUE(a.uv == b.uv && a.faces == b.faces && a.uv_faces == b.uv_faces);
  EXPECT_TRUE(a.l_eyelid == b.l_eyelid && a.r_eyelid == b.r_eyelid);
  EXPECT_EQ(a.masks, b.masks);
}

TEST(ProceduralHead, HasTheRegionMasksThePipelineUses) {
  for (const char* name : {"face", "left_eyeball", "right_eyeball", "lips", "mouth_interior",
                           "scalp", "neck", "left_ear", "right_ear", "teeth", "nose", "forehead"}) {
    EXPECT_GT(Mask(name).size(), 20u) << name;
  }
  for (int v : Mask("left_eyeball")) EXPECT_EQ(Head().weights(v, kLeftEyeJoint), 1.0f);
  for (int v : Mask("right_eyeball")) EXPECT_EQ(Head().weights(v, kRightEyeJoint), 1.0f);
}

// Rasterizes every UV triangle at 1024² (texel centres strictly inside) and counts texels
// claimed by more than one triangle: islands must not overlap, nor fold over themselves.
TEST(ProceduralHead, UvIslandsDoNotOverlap) {
  constexpr int kRes = 1024;
  const HeadModel& h = Head();
  ASSERT_TRUE((h.uv.array() >= 0).all() && (h.uv.array() <= 1).all());
  std::vector<uint8_t> count(kRes * kRes, 0);
  int overlaps = 0;
  for (int f = 0; f < h.uv_faces.rows(); ++f) {
    const Vec2d a = h.uv.row(h.uv_faces(f, 0)).cast<double>() * kRes;
    const Vec2d b = h.uv.row(h.uv_faces(f, 1)).cast<double>() * kRes;
    const Vec2d c = h.uv.row(h.uv_faces(f, 2)).cast<double>() * kRes;
    auto edge = [](const Vec2d& p, const Vec2d& q, const Vec2d& x) {
      return (q.x() - p.x()) * (x.y() - p.y()) - (q.y() - p.y()) * (x.x() - p.x());
    };
    const double area = edge(a, b, c);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(kRes - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(kRes - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2d p(x + 0.5, y + 0.5);
        const double w0 = edge(b, c, p) / area, w1 = edge(c, a, p) / area, w2 = edge(a, b, p) / area;
        if (w0 > 1e-9 && w1 > 1e-9 && w2 > 1e-9 && ++count[y * kRes + x] == 2) ++overlaps;
      }
    }
  }
  EXPECT_EQ(overlaps, 0);
  const int covered = static_cast<int>(std::count_if(count.begin(), count.end(), [](uint8_t c) { return c > 0; }));
  EXPECT_GT(covered, kRes * kRes / 4) << "the atlas should be well used";
}

TEST(ProceduralHead, NeutralParametersReturnTheTemplate) {
  EXPECT_LT((Pose(FlameParams()) - Head().v_template).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((PoseHeadReference(Head(), FlameParams()).vertices - Head().v_template).cwiseAbs().maxCoeff(), 1e-6f);
}

// The mouth slit's pairs of copies (upper lip's edge, lower lip's), each with its |x|.
std::vector<std::tuple<float, int, int>> SlitPairs() {
  std::vector<std::tuple<float, int, int>> pairs;
  for (int u : Mask("lips")) {
    for (int l : Mask("lips")) {
      if (u < l && Head().v_template.row(u) == Head().v_template.row(l)) {
        pairs.emplace_back(std::abs(Head().v_template(u, 0)), u, l);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// How far the lips part at the slit pair nearest |x| = share × the slit's half-width, relative
// to their parting at the centre.
float PartingAt(const Points3f& posed, float share) {
  const auto pairs = SlitPairs();
  const float half_width = std::get<0>(pairs.back());
  auto parting = [&](float x) {
    const auto it = std::min_element(pairs.begin(), pairs.end(), [&](const auto& a, const auto& b) {
      return std::abs(std::get<0>(a) - x) < std::abs(std::get<0>(b) - x);
    });
    return (posed.row(std::get<1>(*it)) - posed.row(std::get<2>(*it))).norm();
  };
  return parting(share * half_width) / parting(0.0f);
}

TEST(ProceduralHead, JawRotationOpensTheMouthAndMovesOnlyJawWeightedVertices) {
  FlameParams p;
  p.jaw_pose = {0.3f, 0, 0};
  const Points3f open = Pose(p);
  int moved = 0;
  for (int v = 0; v < Head().num_vertices(); ++v) {
    const float d = (open.row(v) - Head().v_template.row(v)).norm();
    if (Head().weights(v, kJawJoint) == 0.0f) {
      ASSERT_LT(d, 1e-6f) << "vertex " << v << " has no jaw weight but moved";
    } else if (Head().weights(v, kJawJoint) > 0.5f) {
      EXPECT_GT(d, 1e-4f) << "jaw vertex " << v << " did not move";
      ++moved;
    }
  }
  EXPECT_GT(moved, 300);
  // The two copies of each mouth-slit vertex (upper lip / lower lip) start together and part.
  double widest = 0.0;
  for (const auto& [x, u, l] : SlitPairs()) {
    widest = std::max(widest, static_cast<double>((open.row(u) - open.row(l)).norm()));
  }
  EXPECT_GT(widest, 0.02) << "the lips should part by more than 2 cm at jaw 0.3 rad";
  // And rays through the mouth now reach the mouth interior.
  const auto hit = CastRay(open, Head().faces, Vec3d(0, -0.047, 0.5), Vec3d(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(InMask("mouth_interior", Head().faces(hit->second, 0)));
  const auto closed_hit = CastRay(Head().v_template, Head().faces, Vec3d(0, -0.047, 0.5), Vec3d(0, 0, -1));
  ASSERT_TRUE(closed_hit.has_value());
  EXPECT_FALSE(InMask("mouth_interior", Head().faces(closed_hit->second, 0)));
}

TEST(ProceduralHead, AnOpeningJawPartsTheLipsInAnOpeningThatTapersToTheCorners) {
  // The commissure holds the corners: a jaw opening parts the lips less toward them (the lips'
  // jaw weights meet at one half there), not a square opening torn to the corners. A smile's
  // expression still parts them nearly to the corners (its fields split the lips sharply).
  FlameParams jaw;
  jaw.jaw_pose = {0.3f, 0, 0};
  const Points3f open = Pose(jaw);
  FlameParams smile;
  smile.expr = {0, 1.1f};
  const Points3f smiling = Pose(smile);
  // Measured: jaw 0.79, 0.29, 0.11, 0.01 at shares 0.5, 0.8, 0.9, 1 (a square opening, before:
  // 0.98 … 0.92); smile 0.57 at the outermost pair.
  EXPECT_GT(PartingAt(open, 0.5f), 0.6f) << "the opening collapsed away from the corners";
  EXPECT_LT(PartingAt(open, 0.8f), 0.5f);
  EXPECT_LT(PartingAt(open, 1.0f), 0.15f) << "the jaw tears the lip corners open";
  for (float share = 0.5f; share < 1.0f; share += 0.1f) {
    EXPECT_LE(PartingAt(open, share + 0.1f), PartingAt(open, share) + 1e-6f) << "at " << share;
  }
  EXPECT_GT(PartingAt(smiling, 1.0f), 0.4f) << "the smile's parted lips stop short of the corners";
}

TEST(ProceduralHead, EyeRotationsMoveOnlyTheirEyeball) {
  FlameParams p;
  p.eyes_pose = {0.0f, 0.4f, 0.0f, 0.0f, 0.0f, 0.0f};  // left eye only, looking toward +x
  const Points3f posed = Pose(p);
  float max_left = 0.0f;
  for (int v = 0; v < Head().num_vertices(); ++v) {
    const float d = (posed.row(v) - Head().v_template.row(v)).norm();
    if (InMask("left_eyeball", v)) {
      max_left = std::max(max_left, d);
    } else {
      ASSERT_LT(d, 1e-6f) << "vertex " << v << " is not in the left eyeball but moved";
    }
  }
  EXPECT_GT(max_left, 0.004f);
  // The front pole (pupil) swings toward +x.
  int front = Mask("left_eyeball").front();
  for (int v : Mask("left_eyeball")) {
    if (Head().v_template(v, 2) > Head().v_template(front, 2)) front = v;
  }
  EXPECT_GT(posed(front, 0) - Head().v_template(front, 0), 0.003f);
}

TEST(ProceduralHead, EyelidsCloseOverTheIrises) {
  EXPECT_GT(IrisVisibility(Head().v_template, 0), 0.99);
  EXPECT_GT(IrisVisibility(Head().v_template, 1), 0.99);
  FlameParams p;
  p.eyelids = {1.0f, 0.0f};
  const Points3f left_closed = Pose(p);
  EXPECT_EQ(IrisVisibility(left_closed, 0), 0.0);
  EXPECT_GT(IrisVisibility(left_closed, 1), 0.99);
  p.eyelids = {1.0f, 1.0f};
  EXPECT_EQ(IrisVisibility(Pose(p), 1), 0.0);
  // Eyelids move only lid skin: eyeballs stay put.
  for (int v : Mask("left_eyeball")) EXPECT_EQ(Head().l_eyelid.row(v).norm(), 0.0f);
}

TEST(ProceduralHead, SemanticExpressionsMoveTheirFeatures) {
  auto mean_y = [](const Points3f& v, const std::vector<int>& idx) {
    double s = 0;
    for (int i : idx) s += v(i, 1);
    return s / idx.size();
  };
  // Lip corners: lip vertices with |x| beyond 80% of the mouth half-width.
  std::vector<int> corners, brows;
  for (int v : Mask("lips")) {
    if (std::abs(Head().v_template(v, 0)) > 0.019f) corners.push_back(v);
  }
  for (int v : Mask("face")) {
    const Vec3f p = Head().v_template.row(v).transpose();
    if (p.y() > 0.044f && p.y() < 0.054f && std::abs(p.x()) > 0.015f && std::abs(p.x()) < 0.045f) brows.push_back(v);
  }
  ASSERT_FALSE(corners.empty());
  ASSERT_FALSE(brows.empty());
  auto with = [](int k, float value) {
    FlameParams p;
    p.expr.assign(kProceduralNumSemanticExpr, 0.0f);
    p.expr[k] = value;
    return Pose(p);
  };
  const double corner_y = mean_y(Head().v_template, corners);
  EXPECT_GT(mean_y(with(kExprSmile, 1.0f), corners) - corner_y, 0.002);
  EXPECT_LT(mean_y(with(kExprFrown, 1.0f), corners) - corner_y, -0.0015);
  EXPECT_GT(mean_y(with(kExprBrowRaise, 1.0f), brows) - mean_y(Head().v_template, brows), 0.002);
  // Expressions leave the back of the head, the eyeballs and the teeth alone.
  for (int k = 0; k < Head().n_expr; ++k) {
    const auto row = Head().shapedirs.row(Head().n_shape + k);
    for (const char* part : {"left_eyeball", "right_eyeball", "teeth", "left_ear"}) {
      for (int v : Mask(part)) {
        ASSERT_EQ(row.segment(3 * v, 3).norm(), 0.0f) << ProceduralExprName(k) << " moves " << part;
      }
    }
    for (int v = 0; v < Head().num_vertices(); ++v) {
      if (Head().v_template(v, 2) < -0.02f) {
        ASSERT_EQ(row.segment(3 * v, 3).norm(), 0.0f);
      }
    }
  }
}

TEST(ProceduralHead, ShapeComponentsChangeTheIdentity) {
  LbsEngine lbs(Head());
  PosedHead out;
  FlameParams p;
  p.shape.assign(kProceduralNumSemanticShape, 0.0f);
  p.shape[kShapeHeadWidth] = 2.0f;
  lbs.Pose(p, out);
  // head_width scales skin x by 3.5% per unit; rigid parts only translate.
  for (int v : Mask("face")) {
    EXPECT_NEAR(out.vertices(v, 0), 1.07f * Head().v_template(v, 0), 1e-6f);
    EXPECT_NEAR(out.vertices(v, 1), Head().v_template(v, 1), 1e-6f);
  }
  p.shape.assign(kProceduralNumSemanticShape, 0.0f);
  p.shape[kShapeEyeSpacing] = 2.0f;
  lbs.Pose(p, out);
  const float spacing = out.joints(kLeftEyeJoint, 0) - out.joints(kRightEyeJoint, 0);
  EXPECT_NEAR(spacing - 2 * 0.0315f, 2 * 0.004f, 0.0005f);
  // Eyeballs stay rigid under any shape: their radius is unchanged.
  p.shape.assign(300, 1.5f);
  lbs.Pose(p, out);
  const Vec3f c = out.joints.row(kLeftEyeJoint).transpose();
  for (int v : Mask("left_eyeball")) {
    const Vec3f c0 = (Head().j_regressor.row(kLeftEyeJoint) * Head().v_template).transpose();
    EXPECT_NEAR((out.vertices.row(v).transpose() - c).norm(),
                (Head().v_template.row(v).transpose() - c0).norm(), 1e-6f);
  }
}

TEST(ProceduralHead, NoShapePartsOrCrossesTheLipsAtRest) {
  // The mouth slit is a row of duplicated vertices (the upper lip's edge and the lower lip's):
  // every shape component moves both copies alike, so a drawn face keeps its lips closed (a
  // shape that crossed them would hide the teeth of every smile; one that parted them would
  // leave the mouth ajar at rest). Expressions may part them.
  const HeadModel& h = Head();
  std::vector<int> row;  // the face's skin between the nose and the chin
  for (int v : Mask("face")) {
    if (h.v_template(v, 1) < -0.02f && h.v_template(v, 1) > -0.05f) row.push_back(v);
  }
  std::vector<std::pair<int, int>> slit;
  for (size_t a = 0; a < row.size(); ++a) {
    for (size_t b = a + 1; b < row.size(); ++b) {
      if ((h.v_template.row(row[a]) - h.v_template.row(row[b])).norm() == 0.0f) slit.push_back({row[a], row[b]});
    }
  }
  ASSERT_GE(slit.size(), 15u);
  for (int k = 0; k < h.n_shape; ++k) {
    for (auto [u, l] : slit) {
      const Vec3f du = h.shapedirs.row(k).segment(3 * u, 3).transpose();
      const Vec3f dl = h.shapedirs.row(k).segment(3 * l, 3).transpose();
      ASSERT_EQ((du - dl).norm(), 0.0f) << "shape " << k << " separates slit vertices " << u << " and " << l
                                        << " by " << 1000 * (du - dl).norm() << " mm per unit";
    }
  }
}

TEST(ProceduralHead, SurvivesTheFlameNpzRoundTrip) {
  const std::string dir = std::string(GAIA_TEST_TMPDIR) + "/procedural";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(SaveHeadModelNpz(Head(), dir + "/head.npz").ok());
  auto loaded = LoadHeadModelNpz(dir + "/head.npz");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  FlameParams p;
  p.expr = {1.0f, 0.5f};
  p.jaw_pose = {0.2f, 0.0f, 0.0f};
  p.eyelids = {0.5f, 0.25f};
  LbsEngine a(Head()), b(*loaded);
  PosedHead pa, pb;
  a.Pose(p, pa);
  b.Pose(p, pb);
  EXPECT_TRUE(pa.vertices == pb.vertices);
  EXPECT_EQ(loaded->masks, Head().masks);
}

}  // namespace
}  // namespace gaia
