#include "core/generator/procedural/texel_surface.h"

namespace gaia {
namespace {

Points3f VertexNormals(const HeadModel& head, const Points3f& v) {
  Points3f n = Points3f::Zero(v.rows(), 3);
  for (int f = 0; f < head.num_faces(); ++f) {
    const Vec3f a = v.row(head.faces(f, 0)), b = v.row(head.faces(f, 1)), c = v.row(head.faces(f, 2));
    const Vec3f area_normal = (b - a).cross(c - a);  // length = 2·area
    for (int k = 0; k < 3; ++k) n.row(head.faces(f, k)) += area_normal.transpose();
  }
  for (int i = 0; i < n.rows(); ++i) {
    const float len = n.row(i).norm();
    if (len > 0) n.row(i) /= len;
  }
  return n;
}

}  // namespace

Eigen::Matrix<float, 3, 2> FaceUvJacobian(const HeadModel& head, const Points3f& v, int face) {
  Eigen::Matrix<float, 3, 2> e3;
  Eigen::Matrix2f e2;
  const Vec3f p0 = v.row(head.faces(face, 0));
  const Vec2f t0 = head.uv.row(head.uv_faces(face, 0));
  for (int k = 1; k <= 2; ++k) {
    e3.col(k - 1) = v.row(head.faces(face, k)).transpose() - p0;
    e2.col(k - 1) = head.uv.row(head.uv_faces(face, k)).transpose() - t0;
  }
  const float det = e2.determinant();
  if (std::abs(det) < 1e-12f) return Eigen::Matrix<float, 3, 2>::Zero();
  return e3 * e2.inverse();
}

TexelSurface ComputeTexelSurface(const HeadModel& head, const UvBindings& b, const Points3f& v) {
  const Points3f normals = VertexNormals(head, v);
  TexelSurface s;
  s.position.resize(b.size());
  s.normal.resize(b.size());
  s.tangent.resize(b.size());
  s.spacing.resize(b.size());
  for (int g = 0; g < b.size(); ++g) {
    s.position[g] = InterpolateVertices(b, g, v);
    Vec3f n = InterpolateVertices(b, g, normals);
    n = n.norm() > 0 ? n.normalized() : Vec3f::UnitZ();
    const Eigen::Matrix<float, 3, 2> j = FaceUvJacobian(head, v, b.face[g]);
    Vec3f t = j.col(0) - n * n.dot(j.col(0));
    if (t.norm() < 1e-9f) t = n.unitOrthogonal();
    s.normal[g] = n;
    s.tangent[g] = t.normalized();
    s.spacing[g] = Vec2f(j.col(0).norm(), j.col(1).norm()) / static_cast<float>(b.resolution);
  }
  return s;
}

Vec2f TexelSpacing(const HeadModel& head, const UvBindings& b, const Points3f& v, int g) {
  const Eigen::Matrix<float, 3, 2> j = FaceUvJacobian(head, v, b.face[g]);
  return Vec2f(j.col(0).norm(), j.col(1).norm()) / static_cast<float>(b.resolution);
}

std::optional<Mat3f> TriangleFrame(const Eigen::Matrix<float, 3, 2>& j) {
  Vec3f n = j.col(0).cross(j.col(1));
  if (!(n.norm() > 1e-12f)) return std::nullopt;
  n.normalize();
  Vec3f t = j.col(0) - n * n.dot(j.col(0));
  if (!(t.norm() > 1e-9f)) return std::nullopt;
  t.normalize();
  Mat3f frame;
  frame << t, n.cross(t), n;
  return frame;
}

void UseTriangleFrames(const HeadModel& head, const UvBindings& b, const Points3f& v, const std::vector<bool>& which,
                       TexelSurface& s) {
  for (int g = 0; g < b.size(); ++g) {
    if (!which[g]) continue;
    const std::optional<Mat3f> frame = TriangleFrame(FaceUvJacobian(head, v, b.face[g]));
    if (!frame) continue;
    s.normal[g] = frame->col(2).dot(s.normal[g]) < 0 ? Vec3f(-frame->col(2)) : Vec3f(frame->col(2));
    s.tangent[g] = frame->col(0);
  }
}

}  // namespace gaia
