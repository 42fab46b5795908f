// The population the procedural generator draws from seeds (issue 16): skin across the six
// Fitzpatrick types, not clustered; facial hair on male-typical faces only, in every style,
// each style covering its region of the face; drawn shapes spread wide within the plausible
// range, the chin never set back far enough to bare the teeth.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>

#include "core/generator/procedural/appearance_painter.h"
#include "core/generator/procedural/identity_shape.h"
#include "core/generator/procedural/identity_traits.h"
#include "core/generator/procedural/shaped_vertices.h"
#include "core/head/face_anchors.h"
#include "core/head/procedural_head.h"
#include "gtest/gtest.h"
#include "tests/ray_triangle.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kSeeds = 3000;

float Luminance(const Vec3f& rgb) { return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z(); }

TEST(IdentityPopulation, SkinCoversTheSixFitzpatrickTypes) {
  // Reference luminances of types I … VI (display RGB of typical skin: pale, fair, light
  // olive, moderate brown, dark brown, deeply pigmented): each seed counts for the nearest.
  const std::array<float, 6> type_luminance = {0.86f, 0.78f, 0.66f, 0.52f, 0.36f, 0.21f};
  std::array<int, 6> count{};
  for (int seed = 0; seed < kSeeds; ++seed) {
    const float y = Luminance(DrawIdentityTraits(seed).skin);
    int nearest = 0;
    for (int k = 1; k < 6; ++k) {
      if (std::abs(y - type_luminance[k]) < std::abs(y - type_luminance[nearest])) nearest = k;
    }
    ++count[nearest];
  }
  for (int k = 0; k < 6; ++k) {
    // The two extreme types take the half of the axis beyond their neighbours' midpoints (≈ 10 %),
    // the four inner ones ≈ 20 % each.
    EXPECT_GT(count[k], kSeeds * 6 / 100) << "type " << k + 1 << " is rare";
    EXPECT_LT(count[k], kSeeds * 30 / 100) << "type " << k + 1 << " dominates";
  }
}

TEST(IdentityPopulation, FacialHairOnMaleTypicalFacesInEveryStyle) {
  std::array<int, static_cast<int>(BeardStyle::kCount)> count{};
  int male = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const IdentityTraits t = DrawIdentityTraits(seed);
    if (t.sex < 0.5f) {
      EXPECT_EQ(t.beard, BeardStyle::kNone) << seed;
      EXPECT_EQ(t.stubble, 0.0f) << seed;
      continue;
    }
    ++male;
    ++count[static_cast<int>(t.beard)];
    if (t.beard != BeardStyle::kNone) {
      EXPECT_GT(t.stubble, 0.0f) << "grown hair without its shadow, seed " << seed;
    }
  }
  ASSERT_GT(male, kSeeds / 3);
  for (int s = 0; s < static_cast<int>(BeardStyle::kCount); ++s) {
    EXPECT_GT(count[s], male / 20) << "beard style " << s << " is rare";
  }
}

// The painter's position offset along the normal at head-frame point q of the face (skin texel
// facing forward) for an identity with `style`.
float BeardOffset(const FaceAnchors& anchors, BeardStyle style, const Vec3f& q) {
  IdentityTraits t;
  t.beard = style;
  t.stubble = 0.5f;
  t.beard_length = 0.005f;
  const AppearancePainter painter(anchors, t);
  TexelSample texel;
  texel.template_position = anchors.origin + anchors.unit * q;
  texel.template_position.z() = anchors.mouth.z();
  texel.lids_closed_position = texel.template_position;
  texel.normal = Vec3f::UnitZ();
  return painter.Paint(texel).offset.dot(texel.normal);
}

TEST(IdentityPopulation, EachBeardStyleGrowsHairWhereItBelongs) {
  const FaceAnchors anchors = ComputeFaceAnchors(*ProceduralHeadShared());
  const Vec3f mouth = anchors.ToHead(anchors.mouth);
  const float nose_base = (anchors.nose_base_y - anchors.origin.y()) / anchors.unit;
  const float lip_x = anchors.mouth_half_width / anchors.unit;
  const Vec3f upper_lip(mouth.x(), 0.5f * (mouth.y() + nose_base), 0);
  const Vec3f chin(mouth.x(), mouth.y() - 0.55f, 0);
  const Vec3f jaw_side(mouth.x() + 1.8f * lip_x, mouth.y() - 0.3f, 0);
  const Vec3f upper_cheek(0.7f, -0.35f, 0);  // below the eye, above any beard
  const float grown = 0.5f * 0.005f;  // at least half the beard length
  struct Case {
    BeardStyle style;
    bool upper_lip, chin, jaw_side;
  };
  for (const Case& c : {Case{BeardStyle::kNone, false, false, false}, Case{BeardStyle::kStubble, false, false, false},
                        Case{BeardStyle::kMoustache, true, false, false}, Case{BeardStyle::kGoatee, true, true, false},
                        Case{BeardStyle::kFull, true, true, true}}) {
    const int s = static_cast<int>(c.style);
    EXPECT_EQ(BeardOffset(anchors, c.style, upper_lip) > grown, c.upper_lip) << "upper lip, style " << s;
    EXPECT_EQ(BeardOffset(anchors, c.style, chin) > grown, c.chin) << "chin, style " << s;
    EXPECT_EQ(BeardOffset(anchors, c.style, jaw_side) > grown, c.jaw_side) << "jaw side, style " << s;
    EXPECT_LT(BeardOffset(anchors, c.style, upper_cheek), 1e-6f) << "upper cheek, style " << s;
  }
}

// Distance along +z from p to the nearest skin triangle in front of it, or +∞ when no skin
// triangle lies in front (the ray leaves through the mouth slit).
double SkinInFront(const Points3f& v, const std::vector<std::array<int, 3>>& skin, const Vec3f& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& f : skin) {
    const float x0 = v(f[0], 0), x1 = v(f[1], 0), x2 = v(f[2], 0), y0 = v(f[0], 1), y1 = v(f[1], 1), y2 = v(f[2], 1);
    if (p.x() < std::min({x0, x1, x2}) || p.x() > std::max({x0, x1, x2}) || p.y() < std::min({y0, y1, y2}) ||
        p.y() > std::max({y0, y1, y2})) {
      continue;  // the ray along z misses the triangle's (x, y) box
    }
    const std::optional<double> t =
        RayTriangle(v.row(f[0]).transpose().cast<double>(), v.row(f[1]).transpose().cast<double>(),
                    v.row(f[2]).transpose().cast<double>(), p.cast<double>(), Vec3d::UnitZ());
    if (t) nearest = std::min(nearest, *t);
  }
  return nearest;
}

// The triangles of the face island (skin only: no eyeball, tooth or cavity vertex) whose
// centroid lies within `radius` of one of `centres` in (x, y).
std::vector<std::array<int, 3>> FaceTrianglesNear(const HeadModel& head, const std::vector<Vec3f>& centres, float radius) {
  const std::set<int> face(head.masks.at("face").begin(), head.masks.at("face").end());
  std::vector<std::array<int, 3>> skin;
  for (int f = 0; f < head.num_faces(); ++f) {
    const std::array<int, 3> t = {head.faces(f, 0), head.faces(f, 1), head.faces(f, 2)};
    if (!face.count(t[0]) || !face.count(t[1]) || !face.count(t[2])) continue;
    const Vec3f m = (head.v_template.row(t[0]) + head.v_template.row(t[1]) + head.v_template.row(t[2])).transpose() / 3.0f;
    for (const Vec3f& c : centres) {
      if ((m - c).head<2>().norm() < radius) {
        skin.push_back(t);
        break;
      }
    }
  }
  return skin;
}

// T + B_S(β) (shaped_vertices.h) at the vertices of `skin` and `extra` only, the template
// elsewhere: the tests below look at a few hundred vertices of hundreds of faces.
Points3f ShapedAt(const HeadModel& head, const std::vector<float>& beta, const std::vector<std::array<int, 3>>& skin,
                  const std::vector<int>& extra) {
  std::set<int> used(extra.begin(), extra.end());
  for (const auto& t : skin) used.insert(t.begin(), t.end());
  Points3f v = head.v_template;
  for (int i : used) {
    for (size_t k = 0; k < beta.size(); ++k) {
      for (int c = 0; c < 3; ++c) v(i, c) += beta[k] * head.shapedirs(static_cast<int>(k), 3 * i + c);
    }
  }
  return v;
}

TEST(IdentityPopulation, TeethStayBehindTheLipsAndChin) {
  // The teeth move rigidly under β while the lips and chin in front of them deform: no drawn
  // face may bring its skin to the front of the teeth (they would show through the chin as a
  // white patch), and none may leave the lips far in front of them.
  const HeadModel& head = *ProceduralHeadShared();
  const FaceAnchors anchors = ComputeFaceAnchors(head);
  const std::vector<std::array<int, 3>> skin = FaceTrianglesNear(head, {anchors.mouth}, 0.035f);
  // The teeth's front row near the midline: the vertices within 12 mm of it that are the most
  // forward at their height.
  std::vector<int> front;
  for (int i : head.masks.at("teeth")) {
    const Vec3f p = head.v_template.row(i).transpose();
    if (std::abs(p.x()) > 0.012f) continue;
    bool foremost = true;
    for (int j : head.masks.at("teeth")) {
      const Vec3f r = head.v_template.row(j).transpose();
      if (std::abs(r.x() - p.x()) < 1e-4f && std::abs(r.y() - p.y()) < 1e-4f && r.z() > p.z() + 1e-4f) foremost = false;
    }
    if (foremost) front.push_back(i);
  }
  ASSERT_GE(front.size(), 8u);
  constexpr int kShapes = 200;
  double worst = std::numeric_limits<double>::infinity();
  for (int seed = 0; seed < kShapes; ++seed) {
    const Points3f v = ShapedAt(head, DrawIdentityShape(head, DrawIdentityTraits(seed), seed), skin, front);
    for (int i : front) {
      const double gap = SkinInFront(v, skin, v.row(i).transpose());
      if (!std::isfinite(gap)) continue;  // seen between parted lips
      worst = std::min(worst, gap);
      // 1 mm: a tooth Gaussian's half-thickness and the skin's, with a margin.
      EXPECT_GT(gap, 0.001) << "tooth vertex " << i << " at y " << v(i, 1) << ", seed " << seed;
    }
  }
  RecordProperty("worst_clearance_mm", std::to_string(1000 * worst));
  std::printf("worst clearance %.2f mm\n", 1000 * worst);
}

TEST(IdentityPopulation, ClosedLidsCoverTheEyeballs) {
  // The eyeballs move rigidly under β while the lids deform with the face: on every drawn face
  // the shut lids (the eyelid blendshapes added to the shaped head) lie in front of the cornea
  // with the lid's thickness to spare, and no skin around the eye lets the eyeball through.
  const HeadModel& head = *ProceduralHeadShared();
  const std::vector<Vec3f> eyes = {(head.j_regressor.row(kLeftEyeJoint) * head.v_template).transpose(),
                                   (head.j_regressor.row(kRightEyeJoint) * head.v_template).transpose()};
  const std::vector<std::array<int, 3>> skin = FaceTrianglesNear(head, eyes, 0.022f);
  struct Front { int vertex; bool cornea; };
  std::vector<Front> front;  // eyeball vertices within 60° of the gaze axis; the cornea within 30°
  std::vector<int> front_vertices;
  for (int eye = 0; eye < 2; ++eye) {
    for (int i : head.masks.at(eye == 0 ? "left_eyeball" : "right_eyeball")) {
      const Vec3f d = head.v_template.row(i).transpose() - eyes[eye];
      if (d.z() > 0.5f * d.norm()) {
        front.push_back({i, d.z() > 0.866f * d.norm()});
        front_vertices.push_back(i);
      }
    }
  }
  ASSERT_GE(front.size(), 40u);
  constexpr int kShapes = 200;
  double worst_cornea = std::numeric_limits<double>::infinity(), worst = worst_cornea;
  for (int seed = 0; seed < kShapes; ++seed) {
    const Points3f v = ShapedAt(head, DrawIdentityShape(head, DrawIdentityTraits(seed), seed), skin, front_vertices) +
                       head.l_eyelid + head.r_eyelid;
    for (const Front& f : front) {
      // A ray along the seam where the lids meet, or along a mesh edge, may pass between
      // triangles: then the nearest of four rays 0.5 mm beside it.
      const Vec3f p = v.row(f.vertex).transpose();
      double gap = SkinInFront(v, skin, p);
      if (!std::isfinite(gap)) {
        for (const Vec3f& o : {Vec3f(0, -5e-4f, 0), Vec3f(0, 5e-4f, 0), Vec3f(-5e-4f, 0, 0), Vec3f(5e-4f, 0, 0)}) {
          gap = std::min(gap, SkinInFront(v, skin, p + o));
        }
      }
      EXPECT_TRUE(std::isfinite(gap)) << "eyeball vertex " << f.vertex << " is in front of the skin, seed " << seed;
      if (!std::isfinite(gap)) continue;
      if (f.cornea) {
        worst_cornea = std::min(worst_cornea, gap);
        EXPECT_GT(gap, 0.0006) << "cornea vertex " << f.vertex << ", seed " << seed;
      } else {
        worst = std::min(worst, gap);
      }
    }
  }
  std::printf("worst lid clearance: cornea %.2f mm, around it %.2f mm\n", 1000 * worst_cornea, 1000 * worst);
}

TEST(IdentityPopulation, ShapesSpreadWideWithinThePlausibleRangeAndKeepTheChinForward) {
  const HeadModel& head = *ProceduralHeadShared();
  constexpr int kShapes = 400;
  double sum = 0, sum_sq = 0;
  for (int seed = 0; seed < kShapes; ++seed) {
    const std::vector<float> beta = DrawIdentityShape(head, DrawIdentityTraits(seed), seed);
    for (int k = 0; k < kProceduralNumSemanticShape; ++k) {
      ASSERT_LE(std::abs(beta[k]), kMaxDrawnBeta) << "component " << k << ", seed " << seed;
    }
    EXPECT_GE(beta[kShapeChin], -0.5f) << seed;
    sum += beta[kShapeEyeSize];
    sum_sq += beta[kShapeEyeSize] * beta[kShapeEyeSize];
  }
  const double mean = sum / kShapes;
  const double sd = std::sqrt(sum_sq / kShapes - mean * mean);
  // N(0, (1.6 · 1.25)²) clipped at ±2.5 has a standard deviation of about 1.5; the sex cue adds.
  EXPECT_GT(sd, 1.3) << "the eye size barely varies";
}

}  // namespace
}  // namespace gaia
