#include "core/head/landmark_embedding.h"

#include <array>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"

namespace gaia {

int LandmarkEmbedding::count() const {
  int n = 0;
  for (int f : face) n += f >= 0 ? 1 : 0;
  return n;
}

bool LandmarkEmbedding::inner_only() const {
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (defined(i) != (i >= kFirstInnerLandmark)) return false;
  }
  return true;
}

absl::Status ValidateLandmarkEmbedding(const LandmarkEmbedding& e, int num_faces, const char* field) {
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (e.face[i] < -1 || e.face[i] >= num_faces) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: triangle %d is outside [0, %d) (F = %d)", field, i,
                                                        e.face[i], num_faces, num_faces));
    }
    const Eigen::Vector3f& o = e.offset[i];
    if (!e.defined(i)) {
      if (!o.isZero()) {
        return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: an offset on an undefined point", field, i));
      }
      continue;
    }
    if (!o.allFinite() || o.norm() > kMaxLandmarkOffset) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s[%d]: offset (%g, %g, %g) must be finite and at most %g long", field, i, o.x(), o.y(),
                          o.z(), kMaxLandmarkOffset));
    }
    const Eigen::Vector3f& b = e.bary[i];
    if (!b.allFinite() || b.minCoeff() < -1e-4f || std::abs(b.sum() - 1.0f) > 1e-4f) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s[%d]: barycentric (%g, %g, %g) must be finite, each ≥ 0 and sum to 1 (±1e-4)", field, i,
                          b.x(), b.y(), b.z()));
    }
  }
  return absl::OkStatus();
}

Vec3d LandmarkPoint(const LandmarkEmbedding& e, const Faces3i& faces, const Points3f& vertices, int i) {
  std::array<Vec3d, 3> corner;
  Vec3d p = Vec3d::Zero();
  for (int k = 0; k < 3; ++k) {
    corner[k] = vertices.row(faces(e.face[i], k)).transpose().cast<double>();
    p += e.bary[i][k] * corner[k];
  }
  if (!e.offset[i].isZero()) p += TriangleFrame(corner[0], corner[1], corner[2]) * e.offset[i].cast<double>();
  return p;
}

Points3f LandmarkPoints(const LandmarkEmbedding& e, const Faces3i& faces, const Points3f& vertices) {
  Points3f out(kNumLandmarks, 3);
  for (int i = 0; i < kNumLandmarks; ++i) {
    if (e.defined(i)) {
      out.row(i) = LandmarkPoint(e, faces, vertices, i).transpose().cast<float>();
    } else {
      out.row(i).setConstant(std::numeric_limits<float>::quiet_NaN());
    }
  }
  return out;
}

SurfacePoint ClosestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c, int face) {
  // Real-Time Collision Detection (Ericson, 2005), 5.1.5: test the Voronoi regions of the
  // vertices, then of the edges, else the interior.
  auto result = [&](double u, double v, double w) {
    SurfacePoint s;
    s.face = face;
    s.bary = Eigen::Vector3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(w));
    s.distance2 = (p - (u * a + v * b + w * c)).squaredNorm();
    return s;
  };
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return result(1, 0, 0);
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return result(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return result(1 - v, v, 0);
  }
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return result(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return result(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return result(0, 1 - w, w);
  }
  if (!(va + vb + vc > 0)) return result(1, 0, 0);  // degenerate triangle
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return result(1 - v - w, v, w);
}

}  // namespace gaia
