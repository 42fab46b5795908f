// Every field of gaia.v1's FlameFrame, OutputConfig, Camera and StreamConfig, end to end: frames
// with distinct non-zero values in all of them go through the real gaia-server (Animate, and
// Render for the frames that carry a camera), and what comes back is compared with the
// in-process pipeline fed the same numbers directly (not through server/proto_convert): Gaussian
// buffers bit for bit (GAUSSIANS_F32), PNG frames pixel for pixel, GAUSSIANS_F16 within half
// precision of GAUSSIANS_F32 in every field of the decoded buffer, and sequence, time code, size
// and the accepted config echoed. The values are checked to matter: zeroing any one pose or
// expression field changes the Gaussians.
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "client/rgb8_image.h"
#include "core/encode/gaussian_buffer.h"
#include "gtest/gtest.h"
#include "tests/server/animate_client.h"
#include "tests/server/in_process_avatar.h"
#include "tests/server/server_process.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kUv = 64;
constexpr int kExprDim = 12;
constexpr int kWidth = 104, kHeight = 72;
constexpr int kJpegQuality = 77;
const Vec3f kBackground(0.25f, 0.6f, 0.4f);

struct TestFrame {
  v1::FlameFrame proto;  // what the client sends
  FlameParams params;    // the same frame, written directly
};

// Frame k: every FlameFrame field set, each value distinct and non-zero (so a swapped, dropped or
// misrouted component changes the result). Poses are small enough to keep the head in view.
TestFrame FullFrame(int k) {
  const float s = 1.0f + 0.25f * static_cast<float>(k);
  TestFrame f;
  f.proto.set_sequence(7 + static_cast<uint64_t>(k));
  f.proto.set_time_code(0.37 + 0.04 * k);
  for (int i = 0; i < kExprDim; ++i) {
    const float v = s * (0.9f - 0.13f * static_cast<float>(i)) * (i % 2 ? -1.0f : 1.0f);
    f.proto.add_expr(v);
    f.params.expr.push_back(v);
  }
  auto fill = [&](auto* repeated, auto& array, std::vector<float> values) {
    for (size_t i = 0; i < values.size(); ++i) {
      repeated->Add(s * values[i]);
      array[i] = s * values[i];
    }
  };
  fill(f.proto.mutable_eyelids(), f.params.eyelids, {0.35f, 0.6f});
  fill(f.proto.mutable_rotation(), f.params.rotation, {0.06f, -0.09f, 0.035f});
  fill(f.proto.mutable_neck_pose(), f.params.neck_pose, {0.11f, 0.045f, -0.065f});
  fill(f.proto.mutable_jaw_pose(), f.params.jaw_pose, {0.19f, 0.015f, -0.025f});
  fill(f.proto.mutable_eyes_pose(), f.params.eyes_pose, {0.12f, -0.055f, 0.025f, -0.075f, 0.085f, 0.03f});
  fill(f.proto.mutable_translation(), f.params.translation, {0.012f, -0.021f, 0.017f});
  return f;
}

// Each pose and expression field zeroed in turn: the Gaussians must change each time.
const std::vector<std::pair<std::string, std::function<void(FlameParams&)>>>& FieldZeroers() {
  static const auto* fields = new std::vector<std::pair<std::string, std::function<void(FlameParams&)>>>{
      {"expr", [](FlameParams& p) { p.expr.assign(p.expr.size(), 0.0f); }},
      {"expr[last]", [](FlameParams& p) { p.expr.back() = 0; }},
      {"eyelids[0]", [](FlameParams& p) { p.eyelids[0] = 0; }},
      {"eyelids[1]", [](FlameParams& p) { p.eyelids[1] = 0; }},
      {"rotation", [](FlameParams& p) { p.rotation = {}; }},
      {"neck_pose", [](FlameParams& p) { p.neck_pose = {}; }},
      {"jaw_pose", [](FlameParams& p) { p.jaw_pose = {}; }},
      {"eyes_pose[0:3]", [](FlameParams& p) { std::fill_n(p.eyes_pose.begin(), 3, 0.0f); }},
      {"eyes_pose[3:6]", [](FlameParams& p) { std::fill_n(p.eyes_pose.begin() + 3, 3, 0.0f); }},
      {"translation", [](FlameParams& p) { p.translation = {}; }},
  };
  return *fields;
}

class ServerEveryField : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = ServerProcess::Start({"--uv-resolution", std::to_string(kUv), "--threads", "2"});
    ASSERT_NE(server_, nullptr);
    stub_ = server_->Stub();
    v1::IdentitySpec spec;
    spec.set_seed(52);
    for (float b : {0.5f, -0.25f, 0.3f}) spec.add_shape(b);
    id_ = CreateIdentityId(*stub_, spec);
    expected_ = InProcessAvatar::Create(kUv, IdentitySpec{.seed = 52, .z = {}, .beta = {0.5f, -0.25f, 0.3f}});
    ASSERT_NE(expected_, nullptr);
    for (int k = 0; k < 4; ++k) frames_.push_back(FullFrame(k));
    // Frame 0 takes the config's orbit, frame 1 carries a pinhole update, frame 2 none (the
    // pinhole stays), frame 3 an orbit update.
    Camera pinhole = expected_->Orbit(-0.3, 0.08, 1.05, kWidth, kHeight);
    pinhole.fx *= 1.07;
    pinhole.fy *= 0.96;
    pinhole.cx += 3.5;
    pinhole.cy -= 2.25;
    v1::Camera::Pinhole* p = frames_[1].proto.mutable_camera()->mutable_pinhole();
    p->set_fx(pinhole.fx);
    p->set_fy(pinhole.fy);
    p->set_cx(pinhole.cx);
    p->set_cy(pinhole.cy);
    for (int i = 0; i < 16; ++i) p->add_world_to_camera(pinhole.camera_from_world(i / 4, i % 4));
    v1::Camera::Orbit* o = frames_[3].proto.mutable_camera()->mutable_orbit();
    o->set_yaw(0.45);
    o->set_pitch(-0.15);
    o->set_radius(1.2);
    cameras_ = {expected_->Orbit(0.2, 0.1, 1.4, kWidth, kHeight), pinhole, pinhole,
                expected_->Orbit(0.45, -0.15, 1.2, kWidth, kHeight)};
  }

  // Every StreamConfig and OutputConfig field set; the config camera is an orbit with every field.
  v1::StreamConfig Config(v1::OutputFormat format, bool neutral = false) const {
    v1::StreamConfig c;
    c.set_identity_id(id_);
    c.mutable_camera()->mutable_orbit()->set_yaw(0.2);
    c.mutable_camera()->mutable_orbit()->set_pitch(0.1);
    c.mutable_camera()->mutable_orbit()->set_radius(1.4);
    c.mutable_output()->set_format(format);
    c.mutable_output()->set_width(kWidth);
    c.mutable_output()->set_height(kHeight);
    c.mutable_output()->set_jpeg_quality(kJpegQuality);
    for (int ch = 0; ch < 3; ++ch) c.mutable_output()->add_background(kBackground[ch]);
    c.mutable_output()->set_neutral_appearance(neutral);
    c.set_policy(v1::LOSSLESS);
    c.set_expr_dim(kExprDim);
    return c;
  }

  AnimateResult Stream(v1::OutputFormat format, bool neutral = false) {
    std::vector<v1::FlameFrame> protos;
    for (const TestFrame& f : frames_) protos.push_back(f.proto);
    AnimateResult r = Animate(*stub_, Config(format, neutral), protos);
    EXPECT_TRUE(r.status.ok()) << r.status.error_message();
    EXPECT_EQ(r.frames.size(), frames_.size());
    const v1::StreamConfig& echo = r.accepted;
    EXPECT_EQ(echo.identity_id(), id_);
    EXPECT_EQ(echo.output().format(), format);
    EXPECT_EQ(echo.output().width(), kWidth);
    EXPECT_EQ(echo.output().height(), kHeight);
    EXPECT_EQ(echo.output().jpeg_quality(), kJpegQuality);
    EXPECT_EQ(echo.output().background_size(), 3);
    for (int ch = 0; ch < echo.output().background_size(); ++ch) EXPECT_EQ(echo.output().background(ch), kBackground[ch]);
    EXPECT_EQ(echo.output().neutral_appearance(), neutral);
    EXPECT_EQ(echo.policy(), v1::LOSSLESS);
    EXPECT_EQ(echo.expr_dim(), kExprDim);
    EXPECT_EQ(echo.camera().orbit().radius(), 1.4);
    for (size_t i = 0; i < std::min(r.frames.size(), frames_.size()); ++i) {
      EXPECT_EQ(r.frames[i].sequence(), frames_[i].proto.sequence());
      EXPECT_EQ(r.frames[i].time_code(), frames_[i].proto.time_code());
      EXPECT_EQ(r.frames[i].format(), format);
    }
    return r;
  }

  // The Gaussian clouds of a GAUSSIANS_* stream, frame by frame.
  std::vector<GaussianCloud> DecodedClouds(const AnimateResult& r) {
    std::vector<GaussianCloud> clouds;
    auto part = DecodeGaussianStatic(r.gaussian_static);
    EXPECT_TRUE(part.ok()) << part.status();
    if (!part.ok()) return clouds;
    for (const v1::Frame& f : r.frames) {
      auto sequence = ApplyGaussianDynamic(f.payload(), part->dynamic_index, part->cloud);
      EXPECT_TRUE(sequence.ok()) << sequence.status();
      EXPECT_EQ(sequence.value_or(0), f.sequence());
      clouds.push_back(part->cloud);
    }
    return clouds;
  }

  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<v1::AvatarService::Stub> stub_;
  std::string id_;
  std::unique_ptr<InProcessAvatar> expected_;
  std::vector<TestFrame> frames_;
  std::vector<Camera> cameras_;
};

TEST_F(ServerEveryField, EveryPoseAndExpressionFieldChangesTheGaussians) {
  for (const TestFrame& frame : frames_) {
    const GaussianCloud full = expected_->Gaussians(frame.params);
    for (const auto& [field, zero] : FieldZeroers()) {
      FlameParams without = frame.params;
      zero(without);
      EXPECT_TRUE(expected_->Gaussians(without).positions != full.positions) << field << " has no effect";
    }
  }
}

// "equal", or how many values differ and the first that does.
std::string Difference(const std::vector<float>& got, const std::vector<float>& want) {
  if (got.size() != want.size()) return std::to_string(got.size()) + " values, expected " + std::to_string(want.size());
  size_t differing = 0, first = 0;
  for (size_t i = want.size(); i-- > 0;) {
    if (std::memcmp(&got[i], &want[i], sizeof(float)) != 0) {
      ++differing;
      first = i;
    }
  }
  if (differing == 0) return "equal";
  return std::to_string(differing) + " of " + std::to_string(want.size()) + " differ, first [" + std::to_string(first) +
         "]: " + std::to_string(got[first]) + " vs " + std::to_string(want[first]);
}

TEST_F(ServerEveryField, GaussiansF32MatchTheInProcessPipelineBitForBit) {
  const AnimateResult r = Stream(v1::GAUSSIANS_F32);
  const std::vector<GaussianCloud> clouds = DecodedClouds(r);
  ASSERT_EQ(clouds.size(), frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const GaussianCloud& want = expected_->Gaussians(frames_[i].params);
    EXPECT_EQ(Difference(clouds[i].positions, want.positions), "equal") << "positions";
    EXPECT_EQ(Difference(clouds[i].rotations, want.rotations), "equal") << "rotations";
    EXPECT_EQ(Difference(clouds[i].scales, want.scales), "equal") << "scales";
    EXPECT_EQ(Difference(clouds[i].opacities, want.opacities), "equal") << "opacities";
    EXPECT_EQ(Difference(clouds[i].sh, want.sh), "equal") << "sh";
  }
}

// OutputConfig.neutral_appearance: the in-process pipeline without its expression branch, bit for
// bit; and the field matters (the expression's colour is gone).
TEST_F(ServerEveryField, NeutralAppearanceMatchesThePipelineWithoutTheExpressionBranch) {
  const std::vector<GaussianCloud> clouds = DecodedClouds(Stream(v1::GAUSSIANS_F32, /*neutral=*/true));
  ASSERT_EQ(clouds.size(), frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const GaussianCloud& want = expected_->NeutralGaussians(frames_[i].params);
    EXPECT_EQ(Difference(clouds[i].positions, want.positions), "equal") << "positions";
    EXPECT_EQ(Difference(clouds[i].rotations, want.rotations), "equal") << "rotations";
    EXPECT_EQ(Difference(clouds[i].scales, want.scales), "equal") << "scales";
    EXPECT_EQ(Difference(clouds[i].sh, want.sh), "equal") << "sh";
    EXPECT_NE(Difference(clouds[i].sh, expected_->Gaussians(frames_[i].params).sh), "equal") << "the field matters";
  }
}

// |f16 − f32| ≤ 2⁻¹¹·|f32| (round to nearest, 11 significant bits), or ≤ 2⁻²⁵ below half's
// normal range (half the subnormal spacing 2⁻²⁴).
void ExpectWithinHalfPrecision(const std::vector<float>& f16, const std::vector<float>& f32, const std::string& what) {
  ASSERT_EQ(f16.size(), f32.size()) << what;
  size_t worst = 0;
  double worst_excess = 0;
  for (size_t i = 0; i < f32.size(); ++i) {
    const double bound = std::max(std::ldexp(std::abs(static_cast<double>(f32[i])), -11), std::ldexp(1.0, -25));
    const double excess = std::abs(static_cast<double>(f16[i]) - f32[i]) / bound;
    if (excess > worst_excess) {
      worst_excess = excess;
      worst = i;
    }
  }
  EXPECT_LE(worst_excess, 1.0) << what << "[" << worst << "]: f16 " << f16[worst] << ", f32 " << f32[worst];
}

TEST_F(ServerEveryField, GaussiansF16AreWithinHalfPrecisionOfF32InEveryField) {
  const std::vector<GaussianCloud> f32 = DecodedClouds(Stream(v1::GAUSSIANS_F32));
  const AnimateResult r16 = Stream(v1::GAUSSIANS_F16);
  const std::vector<GaussianCloud> f16 = DecodedClouds(r16);
  ASSERT_EQ(f32.size(), frames_.size());
  ASSERT_EQ(f16.size(), frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(f16[i].sh_degree, f32[i].sh_degree);
    ExpectWithinHalfPrecision(f16[i].positions, f32[i].positions, "positions");
    ExpectWithinHalfPrecision(f16[i].rotations, f32[i].rotations, "rotations");
    ExpectWithinHalfPrecision(f16[i].scales, f32[i].scales, "scales");
    ExpectWithinHalfPrecision(f16[i].opacities, f32[i].opacities, "opacities");
    ExpectWithinHalfPrecision(f16[i].sh, f32[i].sh, "sh");
  }
}

TEST_F(ServerEveryField, PngMatchesTheInProcessRendererPixelForPixel) {
  const AnimateResult r = Stream(v1::PNG);
  ASSERT_EQ(r.frames.size(), frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(r.frames[i].width(), kWidth);
    EXPECT_EQ(r.frames[i].height(), kHeight);
    auto got = client::DecodeImage(r.frames[i].payload(), "frame.png");
    ASSERT_TRUE(got.ok()) << got.status();
    const client::Rgb8Image want = expected_->Image(frames_[i].params, cameras_[i], kBackground);
    EXPECT_GE(CoveredFraction(want, kBackground), 0.15) << "the test camera misses the head";
    EXPECT_EQ(ImageDifference(*got, want), "equal");
  }
}

// The unary Render of the frames that carry a camera (pinhole, orbit), every field set.
TEST_F(ServerEveryField, RenderMatchesTheInProcessPipelineToo) {
  for (size_t i : {1u, 3u}) {
    SCOPED_TRACE("frame " + std::to_string(i));
    v1::RenderRequest request;
    request.set_identity_id(id_);
    *request.mutable_frame() = frames_[i].proto;
    *request.mutable_output() = Config(v1::PNG).output();
    const v1::RenderResponse png = Render(*stub_, request);
    EXPECT_EQ(png.frame().sequence(), frames_[i].proto.sequence());
    EXPECT_EQ(png.frame().time_code(), frames_[i].proto.time_code());
    auto got = client::DecodeImage(png.frame().payload(), "frame.png");
    ASSERT_TRUE(got.ok()) << got.status();
    EXPECT_EQ(ImageDifference(*got, expected_->Image(frames_[i].params, cameras_[i], kBackground)), "equal");

    request.mutable_output()->set_format(v1::GAUSSIANS_F32);
    const v1::RenderResponse gaussians = Render(*stub_, request);
    auto part = DecodeGaussianStatic(gaussians.gaussian_static().payload());
    ASSERT_TRUE(part.ok()) << part.status();
    ASSERT_TRUE(ApplyGaussianDynamic(gaussians.frame().payload(), part->dynamic_index, part->cloud).ok());
    const GaussianCloud& want = expected_->Gaussians(frames_[i].params);
    EXPECT_EQ(Difference(part->cloud.positions, want.positions), "equal") << "positions";
    EXPECT_EQ(Difference(part->cloud.rotations, want.rotations), "equal") << "rotations";
    EXPECT_EQ(Difference(part->cloud.scales, want.scales), "equal") << "scales";
    EXPECT_EQ(Difference(part->cloud.opacities, want.opacities), "equal") << "opacities";
    EXPECT_EQ(Difference(part->cloud.sh, want.sh), "equal") << "sh";
  }
}

}  // namespace
}  // namespace gaia
