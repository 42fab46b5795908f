#include "core/generator/procedural/baked_light.h"

#include <algorithm>

namespace gaia {

// Cavity occlusion of each template vertex: how far the neighbours' mean lies above the vertex
// along its normal, relative to the edge length (concave → darker), smoothed twice.
std::vector<float> VertexOcclusion(const HeadModel& head, const Points3f& vertices) {
  const int nv = head.num_vertices();
  std::vector<std::vector<int>> neighbours(nv);
  for (int f = 0; f < head.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      neighbours[head.faces(f, k)].push_back(head.faces(f, (k + 1) % 3));
      neighbours[head.faces(f, k)].push_back(head.faces(f, (k + 2) % 3));
    }
  }
  Points3f normals = Points3f::Zero(nv, 3);
  for (int f = 0; f < head.num_faces(); ++f) {
    const Vec3f a = vertices.row(head.faces(f, 0)), b = vertices.row(head.faces(f, 1)),
                c = vertices.row(head.faces(f, 2));
    for (int k = 0; k < 3; ++k) normals.row(head.faces(f, k)) += (b - a).cross(c - a).transpose();
  }
  std::vector<float> cavity(nv, 0.0f);
  for (int v = 0; v < nv; ++v) {
    if (neighbours[v].empty() || normals.row(v).norm() == 0) continue;
    Vec3f mean = Vec3f::Zero();
    float edge = 0;
    for (int u : neighbours[v]) {
      mean += vertices.row(u).transpose();
      edge += (vertices.row(u) - vertices.row(v)).norm();
    }
    mean /= static_cast<float>(neighbours[v].size());
    edge /= static_cast<float>(neighbours[v].size());
    const Vec3f n = normals.row(v).normalized();
    cavity[v] = edge > 0 ? n.dot(mean - vertices.row(v).transpose()) / edge : 0.0f;
  }
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<float> smooth(nv);
    for (int v = 0; v < nv; ++v) {
      float sum = cavity[v];
      for (int u : neighbours[v]) sum += cavity[u];
      smooth[v] = sum / static_cast<float>(neighbours[v].size() + 1);
    }
    cavity.swap(smooth);
  }
  std::vector<float> occlusion(nv);
  for (int v = 0; v < nv; ++v) occlusion[v] = 1.0f - Clamp(3.0f * cavity[v], 0.0f, 0.45f);
  return occlusion;
}

// Soft key and fill light from the upper front, in the head's canonical frame.
float BakedLight(const Vec3f& n) {
  const Vec3f key = Vec3f(0.35f, 0.55f, 0.76f).normalized();
  const Vec3f fill = Vec3f(-0.6f, 0.1f, 0.8f).normalized();
  return 0.52f + 0.4f * std::max(0.0f, n.dot(key)) + 0.12f * std::max(0.0f, n.dot(fill));
}

}  // namespace gaia
