#include "core/generator/procedural/lid_edges.h"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

namespace gaia {
namespace {

struct Segment {
  Vec3f a, b;
};

bool MovesWithEyelid(const HeadModel& head, int v) {
  return head.l_eyelid.row(v).squaredNorm() > 0 || head.r_eyelid.row(v).squaredNorm() > 0;
}

std::vector<Segment> LidEdges(const HeadModel& head, const Points3f& vertices) {
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < head.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = head.faces(f, k), b = head.faces(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<Segment> edges;
  for (const auto& [edge, count] : uses) {
    if (count != 1 || !MovesWithEyelid(head, edge.first) || !MovesWithEyelid(head, edge.second)) continue;
    edges.push_back({vertices.row(edge.first).transpose(), vertices.row(edge.second).transpose()});
  }
  return edges;
}

float DistanceToSegment(const Segment& s, const Vec3f& p) {
  const Vec3f d = s.b - s.a;
  const float len2 = d.squaredNorm();
  const float t = len2 > 0 ? Clamp((p - s.a).dot(d) / len2, 0.0f, 1.0f) : 0.0f;
  return (s.a + t * d - p).norm();
}

}  // namespace

std::vector<float> LidEdgeDistances(const HeadModel& head, const Points3f& vertices, const std::vector<Vec3f>& points) {
  std::vector<float> out(points.size(), std::numeric_limits<float>::infinity());
  if (!head.has_eyelids()) return out;
  const std::vector<Segment> edges = LidEdges(head, vertices);
  for (size_t i = 0; i < points.size(); ++i) {
    for (const Segment& s : edges) out[i] = std::min(out[i], DistanceToSegment(s, points[i]));
  }
  return out;
}

}  // namespace gaia
