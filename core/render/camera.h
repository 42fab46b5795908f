// File: camera.h
//
// Camera: a pinhole with intrinsics (width, height, fx, fy, cx, cy) and world→camera extrinsics
// in OpenCV axes (x right, y down, z forward). Pixel (i, j) has its centre at (i + 0.5, j + 0.5),
// so a camera-space point projects to u = fx·x/z + cx, v = fy·y/z + cy (gsplat's convention).
// znear/zfar follow 3DGS (0.01, 100); the splatting near cull (z ≤ 0.2) is the renderer's.
//
// Its JSON form, used by every tool, is core/io/camera_json.h.
//
//   Camera cam = OrbitCamera({.yaw = 0.3, .pitch = 0.1, .radius = 2.7}, 512, 512);
#pragma once

#include "absl/status/statusor.h"
#include "core/util/math.h"

namespace gaia {

struct Camera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Mat4d camera_from_world = Mat4d::Identity();  // world → camera, OpenCV axes
  double znear = 0.01, zfar = 100.0;

  Mat3d rotation() const { return camera_from_world.topLeftCorner<3, 3>(); }
  Vec3d translation() const { return camera_from_world.topRightCorner<3, 1>(); }
  // Camera centre in world coordinates: −Rᵀ t.
  Vec3d position() const { return -(rotation().transpose() * translation()); }
  double tan_half_fov_x() const { return 0.5 * width / fx; }
  double tan_half_fov_y() const { return 0.5 * height / fy; }
};

// EG3D-style orbit: the camera sits at target + radius·(cos p·sin y, sin p, cos p·cos y) for
// yaw y (about world +y; 0 = on the +z axis, in front of a head facing +z) and pitch p (positive
// = above), looking at the target with world +y up (camera x = forward × up, y = forward × x).
// The focal length is normalized to the image size: fx = normalized_focal·width,
// fy = normalized_focal·height, principal point at the image centre.
struct OrbitParams {
  double yaw = 0.0, pitch = 0.0, radius = 2.7;
  Vec3d target = Vec3d::Zero();
  double normalized_focal = 4.2647;
};
Camera OrbitCamera(const OrbitParams& orbit, int width, int height);

inline constexpr int kMaxCameraSide = 16384;

// Checks positive sizes (≤ kMaxCameraSide), finite positive focal lengths, finite principal point and a
// rigid world_to_camera (orthonormal rotation to 1e-4, last row 0 0 0 1). INVALID_ARGUMENT names
// the field.
absl::Status ValidateCamera(const Camera& camera);

}  // namespace gaia
