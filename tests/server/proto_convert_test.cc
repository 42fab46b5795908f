// server/proto_convert: each gaia.v1 field lands in the core field its documentation names
// (proto/gaia/v1/avatar.proto), with distinct values so a swap, a drop or a wrong index shows;
// defaults for unset fields; the echoes (OutputToProto, SpecToProto) give the values back.
// Rejections are tested end to end in ServerIntegration.BadInputsAreRejectedNamingTheField.
#include "server/proto_convert.h"

#include <cmath>

#include "gtest/gtest.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

ServerLimits Limits() { return ServerLimits{300, 100, 512, 2048, {"procedural"}}; }

TEST(ProtoConvert, ParamsFromFrameMapsEveryField) {
  v1::FlameFrame f;
  for (float v : {0.5f, -1.25f, 2.0f}) f.add_expr(v);
  for (float v : {0.2f, 0.7f}) f.add_eyelids(v);
  for (float v : {0.11f, 0.12f, 0.13f}) f.add_rotation(v);
  for (float v : {0.21f, 0.22f, 0.23f}) f.add_neck_pose(v);
  for (float v : {0.31f, 0.32f, 0.33f}) f.add_jaw_pose(v);
  for (float v : {0.41f, 0.42f, 0.43f, 0.51f, 0.52f, 0.53f}) f.add_eyes_pose(v);
  for (float v : {0.61f, 0.62f, 0.63f}) f.add_translation(v);
  f.set_time_code(1.5);
  auto p = ParamsFromFrame(f, 3, "frame");
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->expr, (std::vector<float>{0.5f, -1.25f, 2.0f}));
  EXPECT_EQ(p->eyelids, (std::array<float, 2>{0.2f, 0.7f})) << "[left, right]";
  EXPECT_EQ(p->rotation, (std::array<float, 3>{0.11f, 0.12f, 0.13f})) << "the root joint";
  EXPECT_EQ(p->neck_pose, (std::array<float, 3>{0.21f, 0.22f, 0.23f}));
  EXPECT_EQ(p->jaw_pose, (std::array<float, 3>{0.31f, 0.32f, 0.33f}));
  EXPECT_EQ(p->eyes_pose, (std::array<float, 6>{0.41f, 0.42f, 0.43f, 0.51f, 0.52f, 0.53f})) << "left eye, then right";
  EXPECT_EQ(p->translation, (std::array<float, 3>{0.61f, 0.62f, 0.63f}));
  EXPECT_TRUE(p->shape.empty()) << "β is the identity's, never the frame's";
}

TEST(ProtoConvert, ParamsFromAnEmptyFrameAreTheNeutralPose) {
  auto p = ParamsFromFrame(v1::FlameFrame(), 100, "frame");
  ASSERT_TRUE(p.ok()) << p.status();
  const FlameParams neutral;
  EXPECT_TRUE(p->expr.empty());
  EXPECT_EQ(p->eyelids, neutral.eyelids);
  EXPECT_EQ(p->rotation, neutral.rotation);
  EXPECT_EQ(p->neck_pose, neutral.neck_pose);
  EXPECT_EQ(p->jaw_pose, neutral.jaw_pose);
  EXPECT_EQ(p->eyes_pose, neutral.eyes_pose);
  EXPECT_EQ(p->translation, neutral.translation);
}

TEST(ProtoConvert, ParamsFromFrameHoldsTheDeclaredExprDim) {
  v1::FlameFrame f;
  for (int i = 0; i < 4; ++i) f.add_expr(0.1f * static_cast<float>(i + 1));
  EXPECT_TRUE(ParamsFromFrame(f, 4, "frame").ok());
  const auto over = ParamsFromFrame(f, 3, "frame");
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(std::string(over.status().message()), "frame.expr: 4 values, the stream declared expr_dim = 3");
}

TEST(ProtoConvert, OutputFromProtoMapsEveryFieldAndEchoesIt) {
  v1::OutputConfig p;
  p.set_format(v1::PNG);
  p.set_width(320);
  p.set_height(96);
  p.set_jpeg_quality(37);
  for (float v : {0.1f, 0.5f, 0.9f}) p.add_background(v);
  auto o = OutputFromProto(p, Limits(), "config.output");
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->format, v1::PNG);
  EXPECT_EQ(o->width, 320);
  EXPECT_EQ(o->height, 96);
  EXPECT_EQ(o->jpeg_quality, 37);
  EXPECT_EQ(o->background, Vec3f(0.1f, 0.5f, 0.9f));
  v1::OutputConfig echo;
  OutputToProto(*o, &echo);
  EXPECT_EQ(echo.SerializeAsString(), p.SerializeAsString());
  for (v1::OutputFormat format : {v1::JPEG, v1::GAUSSIANS_F32, v1::GAUSSIANS_F16, v1::GAUSSIANS_Q}) {
    p.set_format(format);
    EXPECT_EQ(OutputFromProto(p, Limits(), "config.output")->format, format);
  }
}

TEST(ProtoConvert, OutputDefaultsAreDocumented) {
  auto o = OutputFromProto(v1::OutputConfig(), Limits(), "output");
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->format, v1::JPEG) << "OUTPUT_FORMAT_UNSPECIFIED = JPEG";
  EXPECT_EQ(o->width, 512);
  EXPECT_EQ(o->height, 512);
  EXPECT_EQ(o->jpeg_quality, 90);
  EXPECT_EQ(o->background, Vec3f::Ones()) << "white";
  v1::OutputConfig wide;
  wide.set_width(200);
  EXPECT_EQ(OutputFromProto(wide, Limits(), "output")->height, 200) << "height 0 = width";
}

TEST(ProtoConvert, PinholeCameraMapsEveryFieldRowMajor) {
  v1::Camera p;
  v1::Camera::Pinhole* h = p.mutable_pinhole();
  h->set_fx(410.5);
  h->set_fy(395.25);
  h->set_cx(61.5);
  h->set_cy(44.75);
  // A rotation of 0.3 rad about a skew axis and a translation: every entry of the top rows differs.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Vec3d(0.2, 1, -0.4).normalized()).toRotationMatrix();
  const Vec3d t(0.05, -0.12, 2.7);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      h->add_world_to_camera(row == 3 ? (col == 3 ? 1.0 : 0.0) : col == 3 ? t[row] : r(row, col));
    }
  }
  const FaceAnchors anchors = ComputeFaceAnchors(*ProceduralHeadShared());
  auto c = CameraFromProto(p, 128, 96, anchors, "config.camera");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->width, 128);
  EXPECT_EQ(c->height, 96);
  EXPECT_EQ(c->fx, 410.5);
  EXPECT_EQ(c->fy, 395.25);
  EXPECT_EQ(c->cx, 61.5);
  EXPECT_EQ(c->cy, 44.75);
  EXPECT_EQ(Mat3d(c->rotation()), r);
  EXPECT_EQ(Vec3d(c->translation()), t);
}

// The orbit's camera sits at target + radius·R₀·(cos p·sin y, sin p, cos p·cos y), R₀ the
// default framing distance, and looks at the target (which projects to the image centre).
TEST(ProtoConvert, OrbitCameraMapsYawPitchAndRadius) {
  const FaceAnchors anchors = ComputeFaceAnchors(*ProceduralHeadShared());
  const OrbitParams framing = FramingOrbit(anchors, 0, 0, 1);
  v1::Camera p;
  p.mutable_orbit()->set_yaw(0.7);
  p.mutable_orbit()->set_pitch(-0.3);
  p.mutable_orbit()->set_radius(1.6);
  auto c = CameraFromProto(p, 160, 120, anchors, "config.camera");
  ASSERT_TRUE(c.ok()) << c.status();
  const Vec3d direction(std::cos(-0.3) * std::sin(0.7), std::sin(-0.3), std::cos(-0.3) * std::cos(0.7));
  EXPECT_LT((c->position() - (framing.target + 1.6 * framing.radius * direction)).norm(), 1e-9);
  const Vec3d target = c->rotation() * framing.target + c->translation();
  EXPECT_NEAR(c->fx * target.x() / target.z() + c->cx, 80.0, 1e-6);
  EXPECT_NEAR(c->fy * target.y() / target.z() + c->cy, 60.0, 1e-6);
  EXPECT_EQ(c->width, 160);
  EXPECT_EQ(c->height, 120);
  // radius 0 is the default distance, and an unset camera is the frontal default orbit.
  p.mutable_orbit()->set_radius(0);
  EXPECT_LT((CameraFromProto(p, 160, 120, anchors, "c")->position() - (framing.target + framing.radius * direction))
                .norm(),
            1e-9);
  EXPECT_LT((CameraFromProto(v1::Camera(), 160, 120, anchors, "c")->position() -
             (framing.target + framing.radius * Vec3d::UnitZ()))
                .norm(),
            1e-9);
}

TEST(ProtoConvert, SpecFromProtoMapsEveryFieldAndEchoesTheCanonicalForm) {
  v1::IdentitySpec p;
  p.set_generator("procedural");
  p.set_seed(987654321);
  for (float b : {0.25f, -0.5f, 0.0f, 0.0f}) p.add_shape(b);
  p.set_truncation(0.55f);
  auto s = SpecFromProto(p, Limits());
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->generator, "procedural");
  EXPECT_EQ(s->spec.seed, 987654321u);
  EXPECT_TRUE(s->spec.z.empty());
  EXPECT_EQ(s->spec.beta, (std::vector<float>{0.25f, -0.5f})) << "trailing zeros dropped";
  EXPECT_EQ(s->spec.truncation, 0.55f);
  v1::IdentitySpec echo;
  SpecToProto(*s, &echo);
  EXPECT_EQ(echo.seed(), 987654321u);
  EXPECT_EQ(echo.shape_size(), 2);
  EXPECT_EQ(echo.truncation(), 0.55f);
  EXPECT_EQ(echo.generator(), "procedural");

  v1::IdentitySpec z;
  z.set_seed(5);  // ignored when z is given
  for (int i = 0; i < 512; ++i) z.add_z(0.001f * static_cast<float>(i) - 0.2f);
  auto with_z = SpecFromProto(z, Limits());
  ASSERT_TRUE(with_z.ok()) << with_z.status();
  EXPECT_EQ(with_z->spec.seed, 0u);
  ASSERT_EQ(with_z->spec.z.size(), 512u);
  EXPECT_EQ(with_z->spec.z[511], z.z(511));
  EXPECT_EQ(with_z->generator, "procedural") << "empty = the served generator";
  EXPECT_EQ(with_z->spec.truncation, 0.7f) << "0 = the default 0.7";
}

TEST(ProtoConvert, OnlyLosslessIsLossless) {
  EXPECT_TRUE(IsLossless(v1::LOSSLESS));
  EXPECT_FALSE(IsLossless(v1::LATEST));
  EXPECT_FALSE(IsLossless(v1::DELIVERY_POLICY_UNSPECIFIED));
}

}  // namespace
}  // namespace gaia
