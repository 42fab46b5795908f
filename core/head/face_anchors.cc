#include "core/head/face_anchors.h"

#include <algorithm>
#include <string>
#include <vector>

namespace gaia {
namespace {

const std::vector<int>* Region(const HeadModel& head, const std::string& name) {
  auto it = head.masks.find(name);
  return it == head.masks.end() || it->second.empty() ? nullptr : &it->second;
}

Vec3f Vertex(const HeadModel& head, int v) { return head.v_template.row(v).transpose(); }

}  // namespace

FaceAnchors ComputeFaceAnchors(const HeadModel& head) {
  FaceAnchors a;
  const Eigen::Matrix<float, kNumJoints, 3> joints = head.j_regressor * head.v_template;
  a.eye[0] = joints.row(kLeftEyeJoint).transpose();
  a.eye[1] = joints.row(kRightEyeJoint).transpose();
  a.origin = 0.5f * (a.eye[0] + a.eye[1]);
  a.unit = std::max(1e-4f, (a.eye[0] - a.eye[1]).norm());
  if (const auto* eyeball = Region(head, "left_eyeball")) {
    double sum = 0;
    for (int v : *eyeball) sum += (Vertex(head, v) - a.eye[0]).norm();
    a.eyeball_radius = static_cast<float>(sum / eyeball->size());
  } else {
    a.eyeball_radius = 0.2f * a.unit;
  }
  a.mouth = a.origin + Vec3f(0, -1.15f, 0.45f) * a.unit;
  a.mouth_half_width = 0.4f * a.unit;
  if (const auto* lips = Region(head, "lips")) {
    Vec3f sum = Vec3f::Zero();
    for (int v : *lips) sum += Vertex(head, v);
    a.mouth = sum / static_cast<float>(lips->size());
    a.mouth_half_width = 0;
    for (int v : *lips) a.mouth_half_width = std::max(a.mouth_half_width, std::abs(Vertex(head, v).x() - a.mouth.x()));
  }
  a.nose_tip = a.origin + Vec3f(0, -0.6f, 0.8f) * a.unit;
  a.nose_base_y = a.origin.y() - 0.9f * a.unit;
  a.nose_half_width = 0.3f * a.unit;
  if (const auto* nose = Region(head, "nose")) {
    a.nose_tip = Vertex(head, nose->front());
    a.nose_base_y = a.nose_tip.y();
    a.nose_half_width = 0;
    for (int v : *nose) {
      const Vec3f p = Vertex(head, v);
      if (p.z() > a.nose_tip.z()) a.nose_tip = p;
      a.nose_base_y = std::min(a.nose_base_y, p.y());
      a.nose_half_width = std::max(a.nose_half_width, std::abs(p.x() - a.origin.x()));
    }
  }
  a.ears = a.origin + Vec3f(0, -0.35f, -1.6f) * a.unit;
  const auto* left_ear = Region(head, "left_ear");
  const auto* right_ear = Region(head, "right_ear");
  if (left_ear && right_ear) {
    Vec3f sum = Vec3f::Zero();
    for (int v : *left_ear) sum += Vertex(head, v);
    for (int v : *right_ear) sum += Vertex(head, v);
    a.ears = sum / static_cast<float>(left_ear->size() + right_ear->size());
  }
  return a;
}

OrbitParams FramingOrbit(const FaceAnchors& a, double yaw, double pitch, double radius_scale) {
  OrbitParams orbit;
  orbit.yaw = yaw;
  orbit.pitch = pitch;
  orbit.target = (a.origin + Vec3f(0, -0.6f, -0.9f) * a.unit).cast<double>();
  orbit.radius = 23.0 * a.unit * radius_scale;
  return orbit;
}

}  // namespace gaia
