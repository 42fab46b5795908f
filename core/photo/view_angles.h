// File: view_angles.h
//
// ViewAngles: where a camera sits around a head, as OrbitCamera's yaw and pitch (camera.h: the
// camera at target + r·(cos p·sin y, sin p, cos p·cos y) in the head's own frame, looking at it)
// plus the roll of its image about the viewing axis (0 = OrbitCamera's upright image, positive =
// the camera's x axis turned toward its y axis). A fitted head pose is reported this way: the
// rotation R of the camera_from_head transform determines all three,
//
//   d = −R.row(2)   (camera → head is R's z row; d points from the head to the camera)
//   yaw = atan2(d_x, d_z), pitch = asin(d_y), roll = the angle from OrbitCamera's x axis to R.row(0).
//
//   ViewAngles v = ViewAnglesOf(fit.camera.rotation());   // radians
#pragma once

#include <algorithm>
#include <cmath>

#include "core/render/camera.h"
#include "core/util/math.h"

namespace gaia {

struct ViewAngles {
  double yaw = 0, pitch = 0, roll = 0;  // radians
};

inline ViewAngles ViewAnglesOf(const Mat3d& camera_from_head) {
  const Vec3d d = -camera_from_head.row(2).transpose();
  ViewAngles v;
  v.yaw = std::atan2(d.x(), d.z());
  v.pitch = std::asin(std::clamp(d.y(), -1.0, 1.0));
  const Mat3d upright = OrbitCamera({.yaw = v.yaw, .pitch = v.pitch, .radius = 1.0}, 1, 1).rotation();
  const Vec3d x = camera_from_head.row(0).transpose();
  v.roll = std::atan2(x.dot(upright.row(1).transpose()), x.dot(upright.row(0).transpose()));
  return v;
}

}  // namespace gaia
