// The pixels of the images the real gaia-server sends: PNG frames of Render and Animate, with an
// explicit pinhole camera, orbit cameras, camera updates mid-stream, non-square sizes and
// non-white backgrounds, decoded and required equal, pixel for pixel, to the in-process
// Renderer's output for the same frame (tests/server/in_process_avatar.h); JPEG frames within
// kMinJpegPsnrDb of it at the default quality, and jpeg_quality trading bytes for error
// monotonically.
#include <string>
#include <vector>

#include "client/rgb8_image.h"
#include "gtest/gtest.h"
#include "tests/server/animate_client.h"
#include "tests/server/in_process_avatar.h"
#include "tests/server/server_process.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kUv = 64;
// PSNR of a quality-90 (the default) JPEG frame against the exact pixels: measured 40.4 dB on
// this frame (quality 75: 37.9 dB, 100: 45.4 dB), so a lower quality than asked for fails.
constexpr double kMinJpegPsnrDb = 39.0;
// A frame must show the head, not only the background, for its comparison to mean something.
constexpr double kMinCovered = 0.15;

std::vector<std::string> ServerArgs() { return {"--uv-resolution", std::to_string(kUv), "--threads", "2"}; }

struct TestFrame {
  v1::FlameFrame proto;  // what the client sends
  FlameParams params;    // the same frame, written directly
};

TestFrame Frame(uint64_t sequence, float smile, float jaw) {
  TestFrame f;
  f.proto.set_sequence(sequence);
  for (float v : {0.4f, smile}) f.proto.add_expr(v);
  for (float v : {jaw, 0.0f, 0.0f}) f.proto.add_jaw_pose(v);
  f.params.expr = {0.4f, smile};
  f.params.jaw_pose = {jaw, 0, 0};
  return f;
}

// An explicit pinhole camera looking at the head: the orbit's extrinsics rolled by 0.1 rad about
// the optical axis, focal lengths and principal point of its own.
Camera Pinhole(const InProcessAvatar& avatar, int width, int height) {
  Camera c = avatar.Orbit(0.35, 0.12, 1.15, width, height);
  c.fx = 4.6 * width;
  c.fy = 4.4 * width;
  c.cx = 0.46 * width;
  c.cy = 0.55 * height;
  Mat4d roll = Mat4d::Identity();
  roll.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.1, Vec3d::UnitZ()).toRotationMatrix();
  c.camera_from_world = roll * c.camera_from_world;
  return c;
}

// The documented wire form of a pinhole camera: world_to_camera row-major.
v1::Camera PinholeProto(const Camera& c) {
  v1::Camera proto;
  v1::Camera::Pinhole* p = proto.mutable_pinhole();
  p->set_fx(c.fx);
  p->set_fy(c.fy);
  p->set_cx(c.cx);
  p->set_cy(c.cy);
  for (int i = 0; i < 16; ++i) p->add_world_to_camera(c.camera_from_world(i / 4, i % 4));
  return proto;
}

v1::Camera OrbitProto(double yaw, double pitch, double radius) {
  v1::Camera proto;
  proto.mutable_orbit()->set_yaw(yaw);
  proto.mutable_orbit()->set_pitch(pitch);
  proto.mutable_orbit()->set_radius(radius);
  return proto;
}

v1::OutputConfig Output(v1::OutputFormat format, int width, int height, const Vec3f& background, int quality = 0) {
  v1::OutputConfig o;
  o.set_format(format);
  o.set_width(width);
  o.set_height(height);
  o.set_jpeg_quality(quality);
  for (int c = 0; c < 3; ++c) o.add_background(background[c]);
  return o;
}

client::Rgb8Image Decoded(const std::string& payload, const std::string& hint) {
  auto image = client::DecodeImage(payload, hint);
  EXPECT_TRUE(image.ok()) << image.status();
  return image.ok() ? *image : client::Rgb8Image();
}

class ServerImages : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = ServerProcess::Start(ServerArgs());
    ASSERT_NE(server_, nullptr);
    stub_ = server_->Stub();
    v1::IdentitySpec spec;
    spec.set_seed(41);
    for (float b : {0.4f, -0.3f}) spec.add_shape(b);
    id_ = CreateIdentityId(*stub_, spec);
    expected_ = InProcessAvatar::Create(kUv, IdentitySpec{.seed = 41, .z = {}, .beta = {0.4f, -0.3f}});
    ASSERT_NE(expected_, nullptr);
  }

  v1::RenderRequest RenderRequest(const TestFrame& frame, const v1::OutputConfig& output) const {
    v1::RenderRequest r;
    r.set_identity_id(id_);
    *r.mutable_frame() = frame.proto;
    *r.mutable_output() = output;
    return r;
  }

  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<v1::AvatarService::Stub> stub_;
  std::string id_;
  std::unique_ptr<InProcessAvatar> expected_;
};

TEST_F(ServerImages, RenderPngEqualsTheInProcessRendererPixelForPixel) {
  struct Case {
    std::string what;
    int width, height;
    Vec3f background;
    bool pinhole;
  };
  for (const Case& c : {Case{"pinhole 100x76", 100, 76, Vec3f(0.15f, 0.3f, 0.55f), true},
                        Case{"orbit 88x120", 88, 120, Vec3f(0.8f, 0.25f, 0.1f), false}}) {
    SCOPED_TRACE(c.what);
    TestFrame frame = Frame(3, 0.9f, 0.15f);
    const Camera camera = c.pinhole ? Pinhole(*expected_, c.width, c.height)
                                    : expected_->Orbit(-0.6, -0.2, 1.3, c.width, c.height);
    *frame.proto.mutable_camera() = c.pinhole ? PinholeProto(camera) : OrbitProto(-0.6, -0.2, 1.3);
    const v1::RenderResponse response = Render(*stub_, RenderRequest(frame, Output(v1::PNG, c.width, c.height,
                                                                                   c.background)));
    EXPECT_EQ(response.frame().width(), c.width);
    EXPECT_EQ(response.frame().height(), c.height);
    const client::Rgb8Image want = expected_->Image(frame.params, camera, c.background);
    EXPECT_GE(CoveredFraction(want, c.background), kMinCovered) << "the test camera misses the head";
    EXPECT_EQ(ImageDifference(Decoded(response.frame().payload(), "frame.png"), want), "equal");
  }
}

TEST_F(ServerImages, AnimatePngFollowsTheConfigCameraAndEveryCameraUpdate) {
  constexpr int kWidth = 96, kHeight = 64;
  const Vec3f background(0.2f, 0.45f, 0.35f);
  v1::StreamConfig config;
  config.set_identity_id(id_);
  *config.mutable_camera() = OrbitProto(0.4, 0.15, 1.1);
  *config.mutable_output() = Output(v1::PNG, kWidth, kHeight, background);
  config.set_policy(v1::LOSSLESS);
  // 0: the config's orbit; 1: a pinhole update; 2: no update (the pinhole stays); 3: an orbit update.
  std::vector<TestFrame> frames = {Frame(0, 0.0f, 0.0f), Frame(1, 1.2f, 0.1f), Frame(2, -0.7f, 0.2f),
                                   Frame(3, 0.5f, 0.05f)};
  const Camera pinhole = Pinhole(*expected_, kWidth, kHeight);
  *frames[1].proto.mutable_camera() = PinholeProto(pinhole);
  *frames[3].proto.mutable_camera() = OrbitProto(-0.5, 0.3, 0.9);
  const std::vector<Camera> cameras = {expected_->Orbit(0.4, 0.15, 1.1, kWidth, kHeight), pinhole, pinhole,
                                       expected_->Orbit(-0.5, 0.3, 0.9, kWidth, kHeight)};
  std::vector<v1::FlameFrame> protos;
  for (const TestFrame& f : frames) protos.push_back(f.proto);
  const AnimateResult r = Animate(*stub_, config, protos);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_EQ(r.frames.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(r.frames[i].sequence(), i);
    EXPECT_EQ(r.frames[i].width(), kWidth);
    EXPECT_EQ(r.frames[i].height(), kHeight);
    const client::Rgb8Image want = expected_->Image(frames[i].params, cameras[i], background);
    EXPECT_GE(CoveredFraction(want, background), kMinCovered) << "the test camera misses the head";
    EXPECT_EQ(ImageDifference(Decoded(r.frames[i].payload(), "frame.png"), want), "equal");
  }
}

TEST_F(ServerImages, JpegIsWithinPsnrAndQualityTradesBytesForErrorMonotonically) {
  constexpr int kWidth = 112, kHeight = 80;
  const Vec3f background(0.3f, 0.3f, 0.6f);
  TestFrame frame = Frame(5, 0.8f, 0.12f);
  const Camera camera = Pinhole(*expected_, kWidth, kHeight);
  *frame.proto.mutable_camera() = PinholeProto(camera);
  const client::Rgb8Image exact = expected_->Image(frame.params, camera, background);
  ASSERT_GE(CoveredFraction(exact, background), kMinCovered);

  const std::string default_quality =
      Render(*stub_, RenderRequest(frame, Output(v1::JPEG, kWidth, kHeight, background))).frame().payload();
  const client::Rgb8Image decoded = Decoded(default_quality, "frame.jpg");
  ASSERT_EQ(decoded.width, kWidth);
  ASSERT_EQ(decoded.height, kHeight);
  const double psnr = PsnrDb(decoded, exact);
  std::printf("JPEG quality 90 (default): %zu bytes, PSNR %.2f dB\n", default_quality.size(), psnr);
  EXPECT_GE(psnr, kMinJpegPsnrDb);

  size_t previous_bytes = 0;
  double previous_error = 1e30;
  for (int quality : {20, 50, 75, 90, 100}) {
    const std::string jpeg =
        Render(*stub_, RenderRequest(frame, Output(v1::JPEG, kWidth, kHeight, background, quality))).frame().payload();
    const double error = MeanSquaredError(Decoded(jpeg, "frame.jpg"), exact);
    std::printf("JPEG quality %3d: %zu bytes, MSE %.3f, PSNR %.2f dB\n", quality, jpeg.size(), error,
                PsnrDb(Decoded(jpeg, "frame.jpg"), exact));
    EXPECT_GT(jpeg.size(), previous_bytes) << "quality " << quality << " should take more bytes";
    EXPECT_LT(error, previous_error) << "quality " << quality << " should be closer to the exact frame";
    if (quality == 90) {
      EXPECT_TRUE(jpeg == default_quality) << "jpeg_quality 0 means 90: " << jpeg.size() << " bytes vs " << default_quality.size();
    }
    previous_bytes = jpeg.size();
    previous_error = error;
  }
}

}  // namespace
}  // namespace gaia
