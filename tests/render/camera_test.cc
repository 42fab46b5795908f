// Camera: the orbit camera's geometry (looks at the target, yaw 0 on +z, OpenCV axes) and camera
// validation (the JSON form: tests/io/camera_json_test.cc).
#include "core/render/camera.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// Pixel coordinates (u, v) and camera depth z of world point p.
Eigen::Vector3d Project(const Camera& cam, const Vec3d& p) {
  const Vec3d c = cam.rotation() * p + cam.translation();
  return {cam.fx * c.x() / c.z() + cam.cx, cam.fy * c.y() / c.z() + cam.cy, c.z()};
}

TEST(Camera, OrbitLooksAtTheTargetFromTheRadius) {
  for (double yaw : {0.0, 0.3, -1.2, 2.9}) {
    for (double pitch : {0.0, 0.25, -0.6, 1.4}) {
      OrbitParams orbit{.yaw = yaw, .pitch = pitch, .radius = 2.7, .target = Vec3d(0.1, -0.2, 0.3)};
      const Camera cam = OrbitCamera(orbit, 320, 240);
      ASSERT_TRUE(ValidateCamera(cam).ok()) << ValidateCamera(cam);
      const Eigen::Vector3d uvz = Project(cam, orbit.target);
      EXPECT_NEAR(uvz.x(), cam.cx, 1e-9) << yaw << " " << pitch;
      EXPECT_NEAR(uvz.y(), cam.cy, 1e-9) << yaw << " " << pitch;
      EXPECT_NEAR(uvz.z(), 2.7, 1e-12);
      const Vec3d expected_position =
          orbit.target + 2.7 * Vec3d(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                     std::cos(pitch) * std::cos(yaw));
      EXPECT_LT((cam.position() - expected_position).norm(), 1e-12);
      const Mat3d r = cam.rotation();
      EXPECT_LT((r * r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_NEAR(r(0, 1), 0.0, 1e-12) << "camera x stays horizontal";
    }
  }
}

TEST(Camera, OrbitIntrinsicsAreNormalizedToTheImage) {
  const Camera cam = OrbitCamera({.normalized_focal = 4.2647}, 512, 256);
  EXPECT_EQ(cam.width, 512);
  EXPECT_EQ(cam.height, 256);
  EXPECT_DOUBLE_EQ(cam.fx, 4.2647 * 512);
  EXPECT_DOUBLE_EQ(cam.fy, 4.2647 * 256);
  EXPECT_DOUBLE_EQ(cam.cx, 256);
  EXPECT_DOUBLE_EQ(cam.cy, 128);
  EXPECT_EQ(cam.camera_from_world.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(Camera, YawZeroSitsOnPlusZWithOpenCvAxes) {
  const Camera cam = OrbitCamera({.yaw = 0, .pitch = 0, .radius = 2.0}, 100, 100);
  EXPECT_LT((cam.position() - Vec3d(0, 0, 2)).norm(), 1e-15);
  Mat3d expected;
  expected << 1, 0, 0,  //
      0, -1, 0,         //
      0, 0, -1;
  EXPECT_LT((cam.rotation() - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((cam.translation() - Vec3d(0, 0, 2)).norm(), 1e-15);
}

TEST(Camera, WorldUpIsUpInTheImage) {
  for (double yaw : {0.0, 0.7, -2.0}) {
    const Camera cam = OrbitCamera({.yaw = yaw, .pitch = 0.2}, 200, 200);
    const Eigen::Vector3d up = Project(cam, Vec3d(0, 0.1, 0));
    EXPECT_LT(up.y(), cam.cy) << "a point above the target has a smaller v";
    EXPECT_NEAR(up.x(), cam.cx, 1e-9);
  }
  // From the front (yaw 0) the world's +x is the image's right.
  const Camera front = OrbitCamera({}, 200, 200);
  EXPECT_GT(Project(front, Vec3d(0.1, 0, 0)).x(), front.cx);
}

TEST(Camera, OrbitStraightDownStaysFinite) {
  for (double pitch : {kPi / 2, -kPi / 2}) {
    const Camera cam = OrbitCamera({.yaw = 0.4, .pitch = pitch}, 64, 64);
    EXPECT_TRUE(cam.camera_from_world.allFinite());
    EXPECT_TRUE(ValidateCamera(cam).ok()) << ValidateCamera(cam);
    const Eigen::Vector3d uvz = Project(cam, Vec3d::Zero());
    EXPECT_NEAR(uvz.x(), 32, 1e-9);
    EXPECT_NEAR(uvz.y(), 32, 1e-9);
  }
}

TEST(Camera, FovFollowsTheFocalLength) {
  const Camera cam = OrbitCamera({.normalized_focal = 2.0}, 400, 200);
  EXPECT_DOUBLE_EQ(cam.tan_half_fov_x(), 0.25);
  EXPECT_DOUBLE_EQ(cam.tan_half_fov_y(), 0.25);
}

TEST(Camera, ValidateRejectsBadFields) {
  const Camera good = OrbitCamera({.yaw = 0.3}, 64, 32);
  ASSERT_TRUE(ValidateCamera(good).ok());
  struct Case {
    void (*mutate)(Camera&);
    const char* message;
  } cases[] = {
      {[](Camera& c) { c.width = 0; }, "width 0 is outside [1, 16384]"},
      {[](Camera& c) { c.height = 16385; }, "height 16385 is outside [1, 16384]"},
      {[](Camera& c) { c.fx = 0; }, "fx = 0 must be finite and > 0"},
      {[](Camera& c) { c.fy = NAN; }, "fy = nan must be finite and > 0"},
      {[](Camera& c) { c.cx = INFINITY; }, "cx = inf is not finite"},
      {[](Camera& c) { c.znear = 0; }, "znear = 0"},
      {[](Camera& c) { c.camera_from_world(1, 3) = NAN; }, "world_to_camera[7]"},
      {[](Camera& c) { c.camera_from_world(3, 2) = 0.5; }, "last row"},
      {[](Camera& c) { c.camera_from_world(0, 0) *= 1.01; }, "not orthonormal"},
      {[](Camera& c) { c.camera_from_world.row(0) *= -1; }, "reflection"},
  };
  for (const Case& c : cases) {
    Camera cam = good;
    c.mutate(cam);
    const absl::Status status = ValidateCamera(cam);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace gaia
