// File: landmark_embedding_test.cc
//
// Tests of the 68-point landmark embedding (core/head/landmark_embedding.h) and of the procedural
// head's (docs/procedural-head.md, "Landmarks"): the closest point on a triangle against a dense
// sampling; LandmarkPoints against a plain double-precision sum; the procedural points on the
// rest head — all 68 defined, left/right mirror pairs symmetric, the iBUG order of the features
// (eye corners, lids, brows, nose, lips, chin), eye points on the almonds; under animation — the
// jaw moves the lower lip and chin points and nothing above the mouth, closed eyelids bring the
// upper lid points onto the lower ones; the npz form — a round trip keeps the embedding bit for
// bit, a 51-point FLAME static embedding fills 17–67 only, and malformed arrays are refused
// naming the key.
//
//   ./build/release/tests/gaia_tests --gtest_filter='LandmarkEmbedding*'
#include "core/head/landmark_embedding.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/head/head_model_npz.h"
#include "core/head/lbs.h"
#include "core/head/procedural/landmark_detector_offsets.h"
#include "core/head/procedural/procedural_mesh.h"
#include "core/head/procedural_head.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// iBUG-68 left/right mirror partner of each point (self for the midline).
std::array<int, kNumLandmarks> MirrorPartners() {
  std::array<int, kNumLandmarks> m{};
  for (int i = 0; i <= 16; ++i) m[i] = 16 - i;
  for (int i = 17; i <= 26; ++i) m[i] = 43 - i;
  for (int i = 27; i <= 30; ++i) m[i] = i;
  for (int i = 31; i <= 35; ++i) m[i] = 66 - i;
  const int eyes[12] = {45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40};
  for (int i = 0; i < 12; ++i) m[36 + i] = eyes[i];
  for (int i = 48; i <= 54; ++i) m[i] = 102 - i;
  for (int i = 55; i <= 59; ++i) m[i] = 114 - i;
  for (int i = 60; i <= 64; ++i) m[i] = 124 - i;
  for (int i = 65; i <= 67; ++i) m[i] = 132 - i;
  return m;
}

Points3f Posed(const HeadModel& head, const FlameParams& params) {
  LbsEngine lbs(head);
  PosedHead posed;
  lbs.Pose(params, posed);
  return LandmarkPoints(head.landmarks, head.faces, posed.vertices);
}

Vec3d P(const Points3f& l, int i) { return l.row(i).transpose().cast<double>(); }

TEST(LandmarkEmbedding, ClosestPointOnTriangleMatchesDenseSampling) {
  SplitMix64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Vec3d a, b, c, p;
    for (Vec3d* v : {&a, &b, &c}) *v = Vec3d(rng.Normal(), rng.Normal(), rng.Normal());
    p = 2.0 * Vec3d(rng.Normal(), rng.Normal(), rng.Normal());
    const SurfacePoint s = ClosestPointOnTriangle(p, a, b, c, 5);
    EXPECT_EQ(s.face, 5);
    ASSERT_GE(s.bary.minCoeff(), -1e-6f);
    EXPECT_NEAR(s.bary.sum(), 1.0f, 1e-5f);
    const Vec3d q = s.bary.cast<double>().x() * a + s.bary.cast<double>().y() * b + s.bary.cast<double>().z() * c;
    EXPECT_NEAR((p - q).squaredNorm(), s.distance2, 1e-5);
    double best = 1e300;
    constexpr int kN = 300;
    for (int i = 0; i <= kN; ++i) {
      for (int j = 0; i + j <= kN; ++j) {
        const double u = double(i) / kN, v = double(j) / kN;
        best = std::min(best, (p - ((1 - u - v) * a + u * b + v * c)).norm());
      }
    }
    const double edge = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
    EXPECT_LE(std::sqrt(s.distance2), best + 1e-9) << trial;
    EXPECT_GE(std::sqrt(s.distance2), best - edge / kN) << trial;
  }
}

TEST(LandmarkEmbedding, PointsAreTheBarycentricSumsAndNaNWhereUndefined) {
  const HeadModel& head = ProceduralHead();
  Points3f v = head.v_template;
  SplitMix64 rng(9);
  for (int i = 0; i < v.size(); ++i) v.data()[i] += static_cast<float>(0.01 * rng.Normal());
  LandmarkEmbedding e = head.landmarks;
  e.face[3] = -1;
  const Points3f l = LandmarkPoints(e, head.faces, v);
  ASSERT_EQ(l.rows(), kNumLandmarks);
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (i == 3) {
      EXPECT_TRUE(std::isnan(l(i, 0)) && std::isnan(l(i, 1)) && std::isnan(l(i, 2)));
      continue;
    }
    Vec3d want = Vec3d::Zero(), c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = v.row(head.faces(e.face[i], k)).transpose().cast<double>();
      want += double(e.bary[i][k]) * c[k];
    }
    // The offset in the triangle's frame: along the first edge, across it in the plane, along the normal.
    const Vec3d t = (c[1] - c[0]).normalized(), n = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
    const Vec3d o = e.offset[i].cast<double>();
    want += o.x() * t + o.y() * n.cross(t) + o.z() * n;
    EXPECT_LT((P(l, i) - want).norm(), 1e-6) << i;
  }
}

TEST(LandmarkEmbedding, OffsetsTurnWithTheSkin) {
  // One triangle in the xy plane: its frame is the world's axes, so the offset is read as it is.
  Faces3i faces(1, 3);
  faces << 0, 1, 2;
  Points3f v(3, 3);
  v << 0, 0, 0, 2, 0, 0, 0, 1, 0;
  LandmarkEmbedding e;
  e.face[20] = 0;
  e.bary[20] = Eigen::Vector3f(0.5f, 0.25f, 0.25f);
  e.offset[20] = Eigen::Vector3f(0.001f, 0.002f, 0.003f);
  ASSERT_TRUE(ValidateLandmarkEmbedding(e, 1).ok());
  EXPECT_LT((P(LandmarkPoints(e, faces, v), 20) - Vec3d(0.501, 0.252, 0.003)).norm(), 1e-7);
  // Turned and moved rigidly, the landmark turns and moves with it.
  const Mat3d r = Eigen::AngleAxisd(0.7, Vec3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vec3d shift(0.1, -0.2, 0.3);
  Points3f turned(3, 3);
  for (int k = 0; k < 3; ++k) turned.row(k) = (r * v.row(k).transpose().cast<double>() + shift).transpose().cast<float>();
  const Vec3d want = r * Vec3d(0.501, 0.252, 0.003) + shift;
  EXPECT_LT((P(LandmarkPoints(e, faces, turned), 20) - want).norm(), 1e-6);
  // Too long, not finite, or on an undefined point: named.
  e.offset[20] = Eigen::Vector3f(0, 0, 2 * kMaxLandmarkOffset);
  EXPECT_THAT(std::string(ValidateLandmarkEmbedding(e, 1).message()), HasSubstr("landmarks[20]: offset"));
  e.offset[20] = Eigen::Vector3f(0, NAN, 0);
  EXPECT_THAT(std::string(ValidateLandmarkEmbedding(e, 1).message()), HasSubstr("landmarks[20]: offset"));
  e.offset[20].setZero();
  e.offset[3] = Eigen::Vector3f(0, 0, 0.001f);
  EXPECT_THAT(std::string(ValidateLandmarkEmbedding(e, 1).message()), HasSubstr("landmarks[3]: an offset on an undefined point"));
}

TEST(LandmarkEmbedding, ProceduralHeadDefinesAll68) {
  const HeadModel& head = ProceduralHead();
  EXPECT_EQ(head.landmarks.count(), kNumLandmarks);
  EXPECT_FALSE(head.landmarks.inner_only());
  EXPECT_TRUE(ValidateHeadModel(head).ok());
  for (int i = 0; i < kNumLandmarks; ++i) {
    const int f = head.landmarks.face[i];
    ASSERT_GE(f, 0) << i;
    for (int k = 0; k < 3; ++k) {
      // Skin only: no landmark sits on an eyeball, the teeth or the mouth cavity.
      const int v = head.faces(f, k);
      for (const char* part : {"left_eyeball", "right_eyeball", "mouth_interior"}) {
        const auto& mask = head.masks.at(part);
        EXPECT_FALSE(std::binary_search(mask.begin(), mask.end(), v)) << i << " on " << part;
      }
    }
  }
}

TEST(LandmarkEmbedding, ProceduralPointsAreSymmetricAndInIbugOrder) {
  const HeadModel& head = ProceduralHead();
  const Points3f l = LandmarkPoints(head.landmarks, head.faces, head.v_template);
  const std::array<int, kNumLandmarks> mirror = MirrorPartners();
  for (int i = 0; i < kNumLandmarks; ++i) {
    const Vec3d a = P(l, i), b = P(l, mirror[i]);
    EXPECT_NEAR(a.x(), -b.x(), 1.5e-3) << i << " vs " << mirror[i];
    EXPECT_NEAR(a.y(), b.y(), 1.5e-3) << i << " vs " << mirror[i];
    EXPECT_NEAR(a.z(), b.z(), 1.5e-3) << i << " vs " << mirror[i];
    if (mirror[i] == i) {
      EXPECT_NEAR(a.x(), 0.0, 1e-3) << i;
    }
  }
  auto x = [&](int i) { return l(i, 0); };
  auto y = [&](int i) { return l(i, 1); };
  // The image's left is the subject's right (−x): every contour runs left to right.
  for (int i = 0; i < 8; ++i) EXPECT_LT(x(i), x(i + 1)) << i;
  for (int i = 17; i < 26; ++i) EXPECT_LT(x(i), x(i + 1)) << i;
  EXPECT_LT(x(36), x(39));
  EXPECT_LT(x(39), x(42));
  EXPECT_LT(x(42), x(45));
  EXPECT_LT(x(48), x(51));
  EXPECT_LT(x(51), x(54));
  // Upper lids above lower lids; brows above the eyes; the nose between the eyes and the mouth.
  for (const auto& [up, down] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) EXPECT_GT(y(up) - y(down), 0.008) << up;
  for (int i = 17; i <= 26; ++i) EXPECT_GT(y(i), y(38) + 0.01) << i;
  for (int i = 27; i < 30; ++i) EXPECT_GT(y(i), y(i + 1)) << i;
  EXPECT_GT(y(30), y(33));
  EXPECT_GT(y(33), y(51));
  EXPECT_GT(y(51), y(62));
  EXPECT_NEAR(y(62), y(66), 1e-4);  // the closed mouth: inner lips on the slit
  EXPECT_GT(y(66), y(57));
  EXPECT_GT(y(57), y(8));
  // The nose (27–30, where face-api reads the dorsum and tip, a little below the geometric tip) is
  // in front of every other inner point.
  for (int i = 31; i < kNumLandmarks; ++i) EXPECT_LT(l(i, 2), l(30, 2)) << i;
  // Eye points on their almond, within the width; the canthi where face-api reads them, inside the
  // almond's corners by their offsets (landmark_detector_offsets.h).
  for (int i = 36; i < 48; ++i) {
    const double centre = i < 42 ? -procedural::kEyeX : procedural::kEyeX;
    EXPECT_LE(std::abs(x(i) - centre), procedural::kAlmondHalfWidth + 1e-3) << i;
  }
  const double inset = procedural::kDetectorOffset[36][0] - procedural::kDetectorOffset[39][0];
  EXPECT_GT(inset, 0.0);
  EXPECT_NEAR(std::abs(x(36) - x(39)), 2 * procedural::kAlmondHalfWidth - inset, 2.5e-3);  // snapped to the lid skin
}

TEST(LandmarkEmbedding, JawMovesTheLowerLipAndChinOnly) {
  const HeadModel& head = ProceduralHead();
  FlameParams open;
  open.jaw_pose = {0.3f, 0, 0};
  const Points3f rest = Posed(head, {}), moved = Posed(head, open);
  for (int i : {57, 58, 56, 65, 66, 67, 7, 8, 9}) EXPECT_LT(moved(i, 1), rest(i, 1) - 0.005) << i;
  for (int i = 17; i <= 47; ++i) EXPECT_LT((P(moved, i) - P(rest, i)).norm(), 1e-4) << i;
  for (int i : {49, 50, 51, 52, 53, 61, 62, 63}) EXPECT_LT((P(moved, i) - P(rest, i)).norm(), 1e-4) << i;
  // The inner lips part: the mouth opens by more than a centimetre at 0.3 rad.
  EXPECT_GT(moved(62, 1) - moved(66, 1), 0.01);
}

TEST(LandmarkEmbedding, ClosedEyelidsBringTheLidsTogether) {
  const HeadModel& head = ProceduralHead();
  FlameParams closed;
  closed.eyelids = {1, 1};
  const Points3f open = Posed(head, {}), shut = Posed(head, closed);
  for (const auto& [up, down] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) {
    EXPECT_GT((P(open, up) - P(open, down)).norm(), 0.008) << up;
    EXPECT_LT((P(shut, up) - P(shut, down)).norm(), 0.001) << up;
  }
}

TEST(LandmarkEmbedding, NpzRoundTripKeepsTheEmbedding) {
  const std::string path = (ScratchDir() / "procedural.npz").string();
  ASSERT_TRUE(SaveHeadModelNpz(ProceduralHead(), path).ok());
  absl::StatusOr<HeadModel> loaded = LoadHeadModelNpz(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->landmarks.face, ProceduralHead().landmarks.face);
  for (int i = 0; i < kNumLandmarks; ++i) {
    EXPECT_EQ(loaded->landmarks.bary[i], ProceduralHead().landmarks.bary[i]) << i;
    EXPECT_EQ(loaded->landmarks.offset[i], ProceduralHead().landmarks.offset[i]) << i;
  }
}

// The procedural head's npz with the given landmark arrays (and offsets only if given).
Npz WithLandmarks(const NpyArray& faces, const NpyArray& bary, const NpyArray* offsets = nullptr) {
  absl::StatusOr<Npz> head = HeadModelToNpz(ProceduralHead());
  EXPECT_TRUE(head.ok());
  Npz npz;
  for (const std::string& k : head->Keys()) {
    if (k != "lmk_offsets") npz.Set(k, **head->Get(k));
  }
  npz.Set("lmk_faces_idx", faces);
  npz.Set("lmk_bary_coords", bary);
  if (offsets != nullptr) npz.Set("lmk_offsets", *offsets);
  return npz;
}

TEST(LandmarkEmbedding, FlameStaticEmbeddingFillsTheInnerPoints) {
  const LandmarkEmbedding& e = ProceduralHead().landmarks;
  std::vector<int32_t> faces;
  std::vector<float> bary;
  for (int i = kFirstInnerLandmark; i < kNumLandmarks; ++i) {
    faces.push_back(e.face[i]);
    bary.insert(bary.end(), e.bary[i].data(), e.bary[i].data() + 3);
  }
  const Npz npz = WithLandmarks(MakeNpy({kNumInnerLandmarks}, faces.data()), MakeNpy({kNumInnerLandmarks, 3}, bary.data()));
  absl::StatusOr<HeadModel> m = HeadModelFromNpz(npz, "flame-like");
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_TRUE(m->landmarks.inner_only());
  for (int i = kFirstInnerLandmark; i < kNumLandmarks; ++i) EXPECT_EQ(m->landmarks.face[i], e.face[i]);
  // And it saves back as 51 points.
  absl::StatusOr<Npz> saved = HeadModelToNpz(*m);
  ASSERT_TRUE(saved.ok());
  EXPECT_EQ((*saved->Get("lmk_faces_idx"))->shape, std::vector<int64_t>{kNumInnerLandmarks});
}

TEST(LandmarkEmbedding, MalformedNpzArraysNameTheKey) {
  const int f = ProceduralHead().num_faces();
  std::vector<int32_t> faces(kNumLandmarks, 0);
  std::vector<float> bary(3 * kNumLandmarks, 1.0f / 3);
  const NpyArray good_faces = MakeNpy({kNumLandmarks}, faces.data());
  const NpyArray good_bary = MakeNpy({kNumLandmarks, 3}, bary.data());
  ASSERT_TRUE(HeadModelFromNpz(WithLandmarks(good_faces, good_bary), "ok").ok());

  absl::StatusOr<Npz> lone = HeadModelToNpz(ProceduralHead());
  ASSERT_TRUE(lone.ok());
  Npz only_faces;
  for (const std::string& k : lone->Keys()) {
    if (k != "lmk_bary_coords") only_faces.Set(k, **lone->Get(k));
  }
  absl::Status s = HeadModelFromNpz(only_faces, "x").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_faces_idx: present without lmk_bary_coords"));

  std::vector<int32_t> fifty(50, 0);
  s = HeadModelFromNpz(WithLandmarks(MakeNpy({50}, fifty.data()), good_bary), "x").status();
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_faces_idx: expected shape (51,)"));

  faces[7] = f;
  s = HeadModelFromNpz(WithLandmarks(MakeNpy({kNumLandmarks}, faces.data()), good_bary), "x").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_faces_idx: index"));

  std::vector<float> offsets(3 * kNumLandmarks, 0.0f);
  offsets[3 * 9 + 2] = 0.2f;  // 20 cm off the skin
  const NpyArray far = MakeNpy({kNumLandmarks, 3}, offsets.data());
  s = HeadModelFromNpz(WithLandmarks(good_faces, good_bary, &far), "x").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_offsets[9]: offset"));
  const NpyArray short_offsets = MakeNpy({kNumInnerLandmarks, 3}, offsets.data());
  s = HeadModelFromNpz(WithLandmarks(good_faces, good_bary, &short_offsets), "x").status();
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_offsets: expected shape (68, 3)"));

  bary[3 * 5] = 0.9f;
  s = HeadModelFromNpz(WithLandmarks(good_faces, MakeNpy({kNumLandmarks, 3}, bary.data())), "x").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("lmk_bary_coords[5]"));
}

}  // namespace
}  // namespace gaia
