#include "core/head/procedural/procedural_blendshapes.h"

#include <array>
#include <vector>

#include "core/head/procedural/displacement_field.h"
#include "core/head/procedural_head.h"
#include "core/util/rng.h"

namespace gaia::procedural {
namespace {

// Smooth generic field: amplitude · cos(k1 π u1) · cos(k2 π u2) · direction, where u are the
// vertex coordinates normalized over the head's bounding box and k ∈ {1, 2, 3}. The nine
// cosines are tabulated per vertex once ([feature][vertex]) so each component is a tight loop.
constexpr int kNumCosines = 9;  // [axis * 3 + k − 1]
using CosineTable = std::array<std::vector<float>, kNumCosines>;

template <typename PointOf>
CosineTable Cosines(int num_vertices, PointOf point_of) {
  static const Vec3d lo(-0.10, -0.14, -0.13), extent(0.20, 0.30, 0.26);  // the head
  CosineTable table;
  for (auto& column : table) column.resize(num_vertices);
  for (int i = 0; i < num_vertices; ++i) {
    const Vec3d u = (point_of(i) - lo).cwiseQuotient(extent);
    for (int axis = 0; axis < 3; ++axis) {
      for (int k = 1; k <= 3; ++k) {
        table[axis * 3 + k - 1][i] = static_cast<float>(std::cos(k * kPi * u[axis]));
      }
    }
  }
  return table;
}

struct SmoothField {
  int feature1, feature2;
  Vec3d direction;
  double amplitude;
};

SmoothField RandomSmoothField(SplitMix64& rng, double amplitude) {
  const int axis1 = static_cast<int>(rng.NextU64() % 3);
  const int axis2 = (axis1 + 1 + static_cast<int>(rng.NextU64() % 2)) % 3;
  const int freq1 = static_cast<int>(rng.NextU64() % 3), freq2 = static_cast<int>(rng.NextU64() % 3);
  const Vec3d direction = Vec3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  return {axis1 * 3 + freq1, axis2 * 3 + freq2, direction, amplitude};
}

// dirs.row(row)[3i + k] = mask[i] · amplitude · cos1[i] · cos2[i] · direction[k].
void WriteSmoothField(const SmoothField& f, const CosineTable& cosines,
                      const std::vector<float>& mask, float* row) {
  const float* a = cosines[f.feature1].data();
  const float* b = cosines[f.feature2].data();
  const Eigen::Vector3f d = (f.amplitude * f.direction).cast<float>();
  for (size_t i = 0; i < mask.size(); ++i) {
    const float s = mask[i] * a[i] * b[i];
    row[3 * i] = s * d.x();
    row[3 * i + 1] = s * d.y();
    row[3 * i + 2] = s * d.z();
  }
}

// Where a vertex samples the shape field: rigid parts use one anchor for the whole part. An
// eyeball samples it at its corneal apex, beside the lids that cover it: a field that scales
// depth (head_length) moves the front of the face further than the eyes' centres, and an
// eyeball moved by its centre would push its cornea through the shut lids.
Vec3d ShapeAnchor(const Mesh& mesh, const VertexInfo& v) {
  switch (v.part) {
    case Part::kLeftEyeball: return mesh.eye_centre[0] + Vec3d(0, 0, kEyeballRadius);
    case Part::kRightEyeball: return mesh.eye_centre[1] + Vec3d(0, 0, kEyeballRadius);
    case Part::kLeftEar: return mesh.ear_anchor[0];
    case Part::kRightEar: return mesh.ear_anchor[1];
    case Part::kUpperTeeth: return mesh.upper_teeth_front;
    case Part::kLowerTeeth: return mesh.lower_teeth_front;
    default: return v.p;
  }
}

bool IsEar(const VertexInfo& v) { return v.part == Part::kLeftEar || v.part == Part::kRightEar; }

// Ears move rigidly with every field (sampled at their anchor) except their own: ear_size scales
// an ear 12% about its anchor, ear_protrusion swings its back edge out from the head.
Vec3d EarField(int k, const VertexInfo& v, const Vec3d& anchor) {
  if (k == kShapeEarSize) return 0.12 * (v.p - anchor);
  if (k == kShapeEarProtrusion) return {std::copysign(0.2 * std::max(0.0, anchor.z() - v.p.z()), anchor.x()), 0, 0};
  return ShapeField(k)(anchor, v.FieldJaw());
}

// Expression mask: the front of the face between the hairline and the throat; eyeballs,
// teeth and ears are excluded (they move only with their joints).
double ExpressionMask(const VertexInfo& v) {
  if (v.part != Part::kSkin && v.part != Part::kMouthCavity) return 0.0;
  return v.front * SmoothStep(-0.105, -0.085, v.p.y()) * (1.0 - SmoothStep(0.075, 0.10, v.p.y()));
}

void SetRow(MatXfR& dirs, int row, int vertex, const Vec3d& d) {
  for (int k = 0; k < 3; ++k) dirs(row, 3 * vertex + k) = static_cast<float>(d[k]);
}

void FillShape(const Mesh& mesh, int n_shape, MatXfR& dirs) {
  const int nv = static_cast<int>(mesh.vertices.size());
  SplitMix64 rng(0x5EEDBA5Eull);
  const CosineTable cosines =
      Cosines(nv, [&](int i) { return ShapeAnchor(mesh, mesh.vertices[i]); });
  std::vector<float> head_only(nv);  // the smooth fields fade out down the neck
  for (int i = 0; i < nv; ++i) {
    head_only[i] = static_cast<float>(1.0 - SmoothStep(-0.10, -0.14, ShapeAnchor(mesh, mesh.vertices[i]).y()));
  }
  for (int k = 0; k < n_shape; ++k) {
    const SmoothField smooth =
        RandomSmoothField(rng, 0.0012 / (1.0 + 0.02 * (k - kProceduralNumSemanticShape)));
    if (k >= kProceduralNumSemanticShape) {
      WriteSmoothField(smooth, cosines, head_only, dirs.row(k).data());
      continue;
    }
    const DisplacementField field = ShapeField(k);
    for (int i = 0; i < nv; ++i) {
      const VertexInfo& v = mesh.vertices[i];
      const Vec3d anchor = ShapeAnchor(mesh, v);
      SetRow(dirs, k, i, IsEar(v) ? EarField(k, v, anchor) : field(anchor, v.FieldJaw()));
    }
  }
}

void FillExpression(const Mesh& mesh, int n_shape, int n_expr, MatXfR& dirs) {
  const int nv = static_cast<int>(mesh.vertices.size());
  SplitMix64 rng(0xE4E55104ull);
  const CosineTable cosines = Cosines(nv, [&](int i) { return mesh.vertices[i].p; });
  std::vector<float> mask(nv);
  for (int i = 0; i < nv; ++i) mask[i] = static_cast<float>(ExpressionMask(mesh.vertices[i]));
  for (int k = 0; k < n_expr; ++k) {
    const SmoothField smooth =
        RandomSmoothField(rng, 0.0006 / (1.0 + 0.03 * (k - kProceduralNumSemanticExpr)));
    if (k >= kProceduralNumSemanticExpr) {
      WriteSmoothField(smooth, cosines, mask, dirs.row(n_shape + k).data());
      continue;
    }
    const std::vector<BumpTerm> terms = ExpressionTerms(k);
    for (int i = 0; i < nv; ++i) {
      const VertexInfo& v = mesh.vertices[i];
      if (mask[i] != 0.0f) SetRow(dirs, n_shape + k, i, mask[i] * EvaluateTerms(terms, v.p, v.FieldJaw()));
    }
  }
}

}  // namespace

void FillBlendshapes(const Mesh& mesh, int n_shape, int n_expr, MatXfR& shapedirs) {
  shapedirs.setZero(n_shape + n_expr, 3 * static_cast<int>(mesh.vertices.size()));
  FillShape(mesh, n_shape, shapedirs);
  FillExpression(mesh, n_shape, n_expr, shapedirs);
}

Points3f EyelidBlendshape(const Mesh& mesh, int eye) {
  Points3f out = Points3f::Zero(static_cast<int>(mesh.vertices.size()), 3);
  for (int i = 0; i < static_cast<int>(mesh.vertices.size()); ++i) {
    const VertexInfo& v = mesh.vertices[i];
    if (v.lid_eye == eye) out.row(i) = (v.lid_closed - v.p).cast<float>().transpose();
  }
  return out;
}

}  // namespace gaia::procedural
