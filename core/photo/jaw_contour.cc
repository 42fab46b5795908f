#include "core/photo/jaw_contour.h"

#include <cmath>

namespace gaia {
namespace {

bool IsCheekPoint(int i) { return i < 6 || (i > 10 && i < kFirstInnerLandmark); }

Vec2d ProjectPoint(const Camera& camera, const Vec3d& world) {
  const Vec3d c = camera.rotation() * world + camera.translation();
  return Vec2d(camera.fx * c.x() / c.z() + camera.cx, camera.fy * c.y() / c.z() + camera.cy);
}

}  // namespace

JawContour::JawContour(const HeadModel& head)
    : faces_(head.faces), vertex_face_(head.num_vertices(), -1), vertex_corner_(head.num_vertices(), 0) {
  for (int f = 0; f < head.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (vertex_face_[head.faces(f, k)] < 0) {
        vertex_face_[head.faces(f, k)] = f;
        vertex_corner_[head.faces(f, k)] = k;
      }
    }
  }
  const auto face = head.masks.find("face");
  if (face == head.masks.end()) return;
  for (int i = 0; i < 17; ++i) {
    if (!IsCheekPoint(i) || !head.landmarks.defined(i)) continue;
    const Vec3d rest = LandmarkPoint(head.landmarks, head.faces, head.v_template, i);
    for (int v : face->second) {
      const Vec3d p = head.v_template.row(v).transpose().cast<double>();
      const bool same_side = p.x() * rest.x() > 0 && std::abs(p.x()) <= std::abs(rest.x());
      if (same_side && std::abs(p.y() - rest.y()) <= kBandHalfHeight && vertex_face_[v] >= 0) bands_[i].push_back(v);
    }
  }
}

LandmarkEmbedding JawContour::Rebind(const LandmarkEmbedding& embedding, const Points3f& vertices,
                                     const Camera& camera) const {
  LandmarkEmbedding out = embedding;
  if (!embedding.defined(27) || !embedding.defined(8)) return out;
  // The face's horizontal image axis: perpendicular to the nose bridge → chin line.
  const Faces3i& faces = faces_;
  const Vec2d top = ProjectPoint(camera, LandmarkPoint(embedding, faces, vertices, 27));
  const Vec2d chin = ProjectPoint(camera, LandmarkPoint(embedding, faces, vertices, 8));
  const Vec2d down = (chin - top).normalized();
  const Vec2d axis(-down.y(), down.x());
  const Vec2d centre = 0.5 * (top + chin);
  for (int i = 0; i < 17; ++i) {
    if (bands_[i].empty()) continue;
    const double embedded = axis.dot(ProjectPoint(camera, LandmarkPoint(embedding, faces, vertices, i)) - centre);
    const double side = embedded >= 0 ? 1 : -1;
    double best = side * embedded;  // the embedded point stays unless a candidate lies further out
    int best_vertex = -1;
    for (int v : bands_[i]) {
      const double outward = side * axis.dot(ProjectPoint(camera, vertices.row(v).transpose().cast<double>()) - centre);
      if (outward > best) {
        best = outward;
        best_vertex = v;
      }
    }
    if (best_vertex < 0) continue;
    out.face[i] = vertex_face_[best_vertex];
    out.bary[i] = Eigen::Vector3f::Zero();
    out.bary[i][vertex_corner_[best_vertex]] = 1.0f;
    out.offset[i] = Eigen::Vector3f::Zero();  // a silhouette point lies on the skin
  }
  return out;
}

}  // namespace gaia
