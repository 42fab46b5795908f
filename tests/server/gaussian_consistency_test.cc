// A client that renders the server's raw Gaussian buffers sees the server's image: the real
// gaia-server renders a turned head (global and neck rotation) with an open jaw to a PNG, and
// the same frame as GAUSSIANS_F32 buffers; the decoded buffers, drawn by the plain reference
// renderer at the same pinhole camera and background, give the PNG's pixels within float rounding
// (docs/gaussian-buffers.md: every frame carries SH band 1 turned by each Gaussian's skinning
// rotation, as the image path draws it).
//
// Bound: the server draws with the fast Renderer, which differs from RenderReference by ~1e-6
// except at ties (tests/render/renderer_test.cc: at most 1 + pixels/4096 pixels, by ≤ 0.02); the
// PNG rounds to 8 bits, so a pixel differs by at most 1 level, and a tie pixel by ≤ 6 levels. The
// control: the same buffers with band 1 left in world axes (the previous format) miss the PNG on
// many pixels by several levels where the head turns, so the frames exercise what the test checks.
#include <cmath>
#include <cstdlib>

#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "core/head/face_anchors.h"
#include "core/render/camera.h"
#include "core/render/render_reference.h"
#include "core/rig/rig_animator.h"
#include "gtest/gtest.h"
#include "tests/server/animate_client.h"
#include "tests/server/server_process.h"
#include "tests/uv/uv_test_support.h"
// OpenImageIO after protobuf (OIIO's byte-swap macros break protobuf's port.h).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kUv = 64;
constexpr int kWidth = 160;
constexpr int kHeight = 160;
constexpr float kBackground[3] = {0.15f, 0.35f, 0.6f};

std::string Create(v1::AvatarService::Stub& stub, uint64_t seed) {
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest request;
  request.mutable_spec()->set_seed(seed);
  request.mutable_spec()->add_shape(0.4f);
  v1::Identity identity;
  const grpc::Status status = stub.CreateIdentity(&ctx, request, &identity);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return identity.id();
}

// The stream's camera: a pinhole given explicitly (the client knows it exactly).
Camera TestCamera() {
  return OrbitCamera(FramingOrbit(ComputeFaceAnchors(*ProceduralHeadShared()), 0.35, 0.1, 1.0), kWidth, kHeight);
}

v1::FlameFrame TurnedFrame(float yaw, float neck, float jaw) {
  v1::FlameFrame f;
  f.add_expr(0.5f);
  f.add_expr(-0.8f);
  for (float v : {0.05f, yaw, 0.0f}) f.add_rotation(v);
  for (float v : {0.1f, neck, 0.05f}) f.add_neck_pose(v);
  for (float v : {jaw, 0.0f, 0.0f}) f.add_jaw_pose(v);
  const Camera c = TestCamera();
  v1::Camera::Pinhole* p = f.mutable_camera()->mutable_pinhole();
  p->set_fx(c.fx);
  p->set_fy(c.fy);
  p->set_cx(c.cx);
  p->set_cy(c.cy);
  for (int i = 0; i < 16; ++i) p->add_world_to_camera(c.camera_from_world(i / 4, i % 4));
  return f;
}

v1::RenderResponse Render(v1::AvatarService::Stub& stub, const std::string& id, const v1::FlameFrame& frame,
                          v1::OutputFormat format) {
  grpc::ClientContext ctx;
  v1::RenderRequest request;
  request.set_identity_id(id);
  *request.mutable_frame() = frame;
  request.mutable_output()->set_format(format);
  request.mutable_output()->set_width(kWidth);
  request.mutable_output()->set_height(kHeight);
  for (float b : kBackground) request.mutable_output()->add_background(b);
  v1::RenderResponse response;
  const grpc::Status s = stub.Render(&ctx, request, &response);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return response;
}

// The PNG's 8-bit RGB samples.
std::vector<unsigned char> DecodePng(const std::string& bytes) {
  OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
  auto in = OIIO::ImageInput::open("frame.png", nullptr, &reader);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  EXPECT_EQ(in->spec().width, kWidth);
  EXPECT_EQ(in->spec().height, kHeight);
  EXPECT_EQ(in->spec().nchannels, 3);
  std::vector<unsigned char> pixels(static_cast<size_t>(kWidth) * kHeight * 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, pixels.data()));
  return pixels;
}

// The decoded cloud drawn by the reference renderer, rounded to 8 bits as the server's encoder does.
std::vector<unsigned char> RenderToBytes(const GaussianCloud& cloud) {
  RenderOptions options;
  options.background = Vec3f(kBackground[0], kBackground[1], kBackground[2]);
  const RenderOutput out = RenderReference(cloud, TestCamera(), options);
  std::vector<unsigned char> bytes(out.rgb.size());
  for (size_t i = 0; i < out.rgb.size(); ++i) {
    bytes[i] = static_cast<unsigned char>(std::lround(std::clamp(out.rgb[i], 0.0f, 1.0f) * 255.0f));
  }
  return bytes;
}

struct PixelDifference {
  int worst = 0;      // levels, over every channel
  int off_by_more = 0;  // pixels with a channel more than 1 level off
};

PixelDifference Compare(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  PixelDifference d;
  for (size_t p = 0; p + 2 < a.size() && p + 2 < b.size(); p += 3) {
    int pixel = 0;
    for (int c = 0; c < 3; ++c) pixel = std::max(pixel, std::abs(int{a[p + c]} - int{b[p + c]}));
    d.worst = std::max(d.worst, pixel);
    if (pixel > 1) ++d.off_by_more;
  }
  return d;
}

TEST(GaussianConsistency, DecodedBuffersOfATurnedHeadRenderToTheServersPng) {
  auto server = ServerProcess::Start({"--uv-resolution", std::to_string(kUv), "--threads", "2"});
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 21);
  const int max_ties = 1 + kWidth * kHeight / 4096;
  struct Case {
    const char* name;
    float yaw, neck, jaw;
  };
  for (const Case& c : {Case{"turned head", 0.25f, 0.2f, 0.0f}, Case{"open jaw", 0.0f, 0.0f, 0.15f},
                        Case{"turned head, open jaw", -0.3f, 0.15f, 0.2f}}) {
    SCOPED_TRACE(c.name);
    const v1::FlameFrame frame = TurnedFrame(c.yaw, c.neck, c.jaw);
    const std::vector<unsigned char> png = DecodePng(Render(*stub, id, frame, v1::PNG).frame().payload());
    const v1::RenderResponse buffers = Render(*stub, id, frame, v1::GAUSSIANS_F32);
    auto part = DecodeGaussianStatic(buffers.gaussian_static().payload());
    ASSERT_TRUE(part.ok()) << part.status();
    const GaussianCloud canonical = part->cloud;
    auto sequence = ApplyGaussianDynamic(buffers.frame().payload(), part->dynamic_index, part->cloud);
    ASSERT_TRUE(sequence.ok()) << sequence.status();

    const PixelDifference d = Compare(RenderToBytes(part->cloud), png);
    EXPECT_LE(d.off_by_more, max_ties) << "pixels more than 1 level from the server's PNG";
    EXPECT_LE(d.worst, 6) << "levels";

    // Control: band 1 in world axes (the canonical coefficients) where the expression left SH alone.
    GaussianCloud world_fixed = part->cloud;
    std::vector<bool> dynamic(canonical.size(), false);
    for (int g : part->dynamic_index) dynamic[g] = true;
    for (int g = 0; g < canonical.size(); ++g) {
      for (int i = 3; i < 12 && !dynamic[g]; ++i) world_fixed.sh[12 * g + i] = canonical.sh[12 * g + i];
    }
    const PixelDifference control = Compare(RenderToBytes(world_fixed), png);
    // (The jaw alone turns mostly face-masked Gaussians, whose SH every format always carried.)
    if (c.yaw != 0) {
      EXPECT_GT(control.off_by_more, 20 * max_ties) << "the frame must turn band 1 visibly";
    }
  }
}

// GAUSSIANS_Q from the server: its static part and frame decode (band 1 turned by the decoder),
// and the reference render of the decoded Gaussians is within 45 dB PSNR of the server's PNG.
TEST(GaussianConsistency, QuantizedBuffersRenderToTheServersPngWithin45Db) {
  auto server = ServerProcess::Start({"--uv-resolution", std::to_string(kUv), "--threads", "2"});
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 22);
  const v1::FlameFrame frame = TurnedFrame(0.25f, 0.2f, 0.15f);
  const std::vector<unsigned char> png = DecodePng(Render(*stub, id, frame, v1::PNG).frame().payload());
  const v1::RenderResponse buffers = Render(*stub, id, frame, v1::GAUSSIANS_Q);
  auto part = DecodeGaussianQuantizedStatic(buffers.gaussian_static().payload());
  ASSERT_TRUE(part.ok()) << part.status();
  GaussianCloud cloud;
  ASSERT_TRUE(ApplyGaussianQuantized(buffers.frame().payload(), *part, cloud).ok());
  const std::vector<unsigned char> got = RenderToBytes(cloud);
  ASSERT_EQ(got.size(), png.size());
  double sum = 0;
  for (size_t i = 0; i < got.size(); ++i) sum += std::pow((int{got[i]} - int{png[i]}) / 255.0, 2);
  EXPECT_GE(10 * std::log10(got.size() / sum), 45.0);
}

// RIG from the server: the client animates the static part with the frame (RigAnimator) and gets
// GAUSSIANS_F32's Gaussians of the same frame (positions within 1e-6 m and the colour within the
// frame's 8-bit steps, tests/rig/rig_test.cc has the exact bounds); drawn at the camera the static
// part carries, they give the server's PNG within 45 dB PSNR.
TEST(GaussianConsistency, RigAnimatedByTheClientGivesTheServersGaussiansAndPng) {
  auto server = ServerProcess::Start({"--uv-resolution", std::to_string(kUv), "--threads", "2"});
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 23);
  const v1::FlameFrame frame = TurnedFrame(-0.2f, 0.1f, 0.2f);
  const std::vector<unsigned char> png = DecodePng(Render(*stub, id, frame, v1::PNG).frame().payload());
  const v1::RenderResponse f32 = Render(*stub, id, frame, v1::GAUSSIANS_F32);
  auto f32_part = DecodeGaussianStatic(f32.gaussian_static().payload());
  ASSERT_TRUE(f32_part.ok()) << f32_part.status();
  ASSERT_TRUE(ApplyGaussianDynamic(f32.frame().payload(), f32_part->dynamic_index, f32_part->cloud).ok());
  const GaussianCloud& expected = f32_part->cloud;

  // Over Animate (the static part is chunked: at T = 64 it is 4.9 MB, most of it the ψ bases).
  v1::StreamConfig config;
  config.set_identity_id(id);
  *config.mutable_camera() = frame.camera();
  config.mutable_output()->set_format(v1::RIG);
  config.mutable_output()->set_width(kWidth);
  config.mutable_output()->set_height(kHeight);
  for (float b : kBackground) config.mutable_output()->add_background(b);
  config.set_policy(v1::LOSSLESS);
  v1::FlameFrame plain = frame;
  plain.clear_camera();
  const AnimateResult rig = Animate(*stub, config, {plain});
  ASSERT_TRUE(rig.status.ok()) << rig.status.error_message();
  ASSERT_EQ(rig.frames.size(), 1u);
  EXPECT_LE(rig.frames[0].payload().size(), 100'000u);
  auto part = DecodeRigStatic(rig.gaussian_static);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ((*part)->camera.camera_from_world, TestCamera().camera_from_world);
  RigAnimator animator(*part, nullptr);
  ASSERT_TRUE(animator.Apply(rig.frames[0].payload()).ok());
  const GaussianCloud& got = animator.cloud();
  ASSERT_EQ(got.size(), expected.size());
  float position = 0, dc = 0;
  for (size_t i = 0; i < got.positions.size(); ++i) position = std::max(position, std::abs(got.positions[i] - expected.positions[i]));
  for (int g = 0; g < got.size(); ++g) {
    for (int c = 0; c < 3; ++c) dc = std::max(dc, std::abs(got.sh[12 * g + c] - expected.sh[12 * g + c]));
  }
  EXPECT_LE(position, 1e-6f);
  EXPECT_LE(dc, 0.01f);

  const std::vector<unsigned char> drawn = RenderToBytes(got);
  ASSERT_EQ(drawn.size(), png.size());
  double sum = 0;
  for (size_t i = 0; i < drawn.size(); ++i) sum += std::pow((int{drawn[i]} - int{png[i]}) / 255.0, 2);
  EXPECT_GE(10 * std::log10(drawn.size() / std::max(sum, 1e-12)), 45.0);

  // Without expression-dependent appearance every frame is the parameters alone.
  config.mutable_output()->set_neutral_appearance(true);
  const AnimateResult neutral = Animate(*stub, config, {plain, plain});
  ASSERT_TRUE(neutral.status.ok()) << neutral.status.error_message();
  EXPECT_TRUE(neutral.accepted.output().neutral_appearance());
  ASSERT_EQ(neutral.frames.size(), 2u);
  for (const v1::Frame& f : neutral.frames) EXPECT_LE(f.payload().size(), 1024u);
}

}  // namespace
}  // namespace gaia
