// FaceAnchors (core/head/face_anchors.h): landmarks of the head alone, and the default framing
// built from them — on the procedural head, and on a head without the named regions (the
// typical-proportion fallbacks).
#include "core/head/face_anchors.h"

#include "gtest/gtest.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(FaceAnchors, ProceduralHeadLandmarksSitWhereAFaceHasThem) {
  const auto head = ProceduralHeadShared();
  const FaceAnchors a = ComputeFaceAnchors(*head);
  EXPECT_GT(a.eye[0].x(), 0.0f) << "the left eye is on +x";
  EXPECT_NEAR(a.eye[0].x(), -a.eye[1].x(), 1e-6f) << "the eyes are symmetric";
  EXPECT_NEAR(a.unit, (a.eye[0] - a.eye[1]).norm(), 1e-6f);
  EXPECT_LT(a.mouth.y(), a.origin.y() - 0.5f * a.unit) << "the mouth is below the eyes";
  EXPECT_GT(a.nose_tip.z(), a.origin.z()) << "the nose points forward";
  EXPECT_GT(a.nose_base_y, a.mouth.y());
  EXPECT_LT(a.ears.z(), a.origin.z()) << "the ears are behind the eyes";
  EXPECT_GT(a.eyeball_radius, 0.0f);
  EXPECT_EQ(a.ToHead(a.origin), Vec3f::Zero());
}

TEST(FaceAnchors, FramingOrbitsTheHeadCentreAtADistanceInInterocularUnits) {
  const FaceAnchors a = ComputeFaceAnchors(*ProceduralHeadShared());
  const OrbitParams near = FramingOrbit(a, 0.3, -0.1, 1.0), far = FramingOrbit(a, 0.3, -0.1, 2.0);
  EXPECT_EQ(near.yaw, 0.3);
  EXPECT_EQ(near.pitch, -0.1);
  EXPECT_NEAR(near.radius, 23.0 * a.unit, 1e-9);
  EXPECT_NEAR(far.radius, 2.0 * near.radius, 1e-9);
  EXPECT_LT(near.target.y(), a.origin.y()) << "below the eyes";
  EXPECT_LT(near.target.z(), a.origin.z()) << "behind the eyes";
}

TEST(FaceAnchors, AHeadWithoutRegionsFallsBackToTypicalProportions) {
  auto head = std::make_shared<HeadModel>(*SyntheticFlameHead());
  head->masks.clear();
  const FaceAnchors a = ComputeFaceAnchors(*head);
  EXPECT_NEAR(a.eyeball_radius, 0.2f * a.unit, 1e-6f);
  EXPECT_NEAR(a.mouth_half_width, 0.4f * a.unit, 1e-6f);
  EXPECT_NEAR((a.mouth - (a.origin + Vec3f(0, -1.15f, 0.45f) * a.unit)).norm(), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace gaia
