#include "core/head/procedural/procedural_blendshapes.h"

#include <array>
#include <functional>
#include <vector>
#include <vector>

#include "core/head/procedural/skin_surface.h"
#include "core/head/procedural_head.h"
#include "core/util/rng.h"

namespace gaia::procedural {
namespace {

// Gaussian displacement term: Bump(p; c, s) · ((1 − jaw)·d_upper + jaw·d_lower), optionally
// mirrored across x = 0. The jaw weight separates the two lips at the slit.
struct Term {
  Vec3d c, s, d_upper, d_lower;
  bool mirror = false;
};

Term Sym(Vec3d c, Vec3d s, Vec3d d) { return {c, s, d, d, true}; }
Term One(Vec3d c, Vec3d s, Vec3d d) { return {c, s, d, d, false}; }
Term Lips(Vec3d c, Vec3d s, Vec3d du, Vec3d dl) { return {c, s, du, dl, false}; }

Vec3d Evaluate(const std::vector<Term>& terms, const Vec3d& p, double jaw) {
  Vec3d d = Vec3d::Zero();
  for (const Term& t : terms) {
    const Vec3d dir = (1.0 - jaw) * t.d_upper + jaw * t.d_lower;
    d += Bump(p, t.c, t.s) * dir;
    if (t.mirror) {
      const Vec3d mc(-t.c.x(), t.c.y(), t.c.z());
      d += Bump(p, mc, t.s) * Vec3d(-dir.x(), dir.y(), dir.z());
    }
  }
  return d;
}

const Vec3d kLipCentre(0.0, kMouthY, 0.097);
const Vec3d kCorner(kMouthHalfWidth, kMouthY, 0.090);

std::vector<Term> ExpressionTerms(int k) {
  switch (k) {
    case kExprMouthOpen:
      return {Lips(kLipCentre, {0.022, 0.012, 0.02}, {0, 0.0035, -0.0005}, {0, -0.0050, -0.001})};
    case kExprSmile:
      return {Sym(kCorner, {0.012, 0.011, 0.025}, {0.004, 0.0055, -0.003}),
              Sym({0.036, -0.012, 0.085}, {0.014, 0.012, 0.025}, {0.001, 0.003, 0.0025})};
    case kExprFrown:
      return {Sym(kCorner + Vec3d(0, -0.003, 0), {0.011, 0.012, 0.025}, {0.0005, -0.0045, 0}),
              One({0, -0.065, 0.09}, {0.015, 0.010, 0.02}, {0, 0.0015, 0.0015})};
    case kExprBrowRaise:
      return {Sym({0.030, 0.050, 0.08}, {0.020, 0.012, 0.03}, {0, 0.0045, 0.0005}),
              One({0, 0.070, 0.07}, {0.045, 0.015, 0.03}, {0, 0.002, 0})};
    case kExprBrowFurrow:
      return {Sym({0.014, 0.047, 0.085}, {0.010, 0.008, 0.02}, {-0.002, -0.003, 0.001})};
    case kExprPucker:
      return {Lips(kLipCentre, {0.018, 0.011, 0.02}, {0, -0.001, 0.006}, {0, 0.001, 0.006}),
              Sym(kCorner, {0.008, 0.008, 0.02}, {-0.006, 0, 0.002})};
    case kExprCheekPuff:
      return {Sym({0.045, -0.032, 0.07}, {0.014, 0.014, 0.03}, {0.007, 0, 0.004})};
    case kExprMouthLeft:
      return {One(kLipCentre, {0.026, 0.014, 0.025}, {0.005, 0, 0})};
    case kExprMouthRight:
      return {One(kLipCentre, {0.026, 0.014, 0.025}, {-0.005, 0, 0})};
    case kExprNoseWrinkle:
      return {Sym({0.012, 0.0, 0.095}, {0.008, 0.012, 0.02}, {0, 0.003, 0.001}),
              Lips(kLipCentre + Vec3d(0, 0.006, 0), {0.018, 0.006, 0.02}, {0, 0.002, 0}, {0, 0, 0}),
              Sym({0.012, 0.045, 0.085}, {0.010, 0.008, 0.02}, {0, -0.002, 0})};
    case kExprLipPress:
      return {Lips(kLipCentre, {0.020, 0.006, 0.015}, {0, -0.0015, -0.001}, {0, 0.0015, -0.001})};
    case kExprSquint:
      return {Sym({kEyeX, 0.018, 0.08}, {0.014, 0.007, 0.02}, {0, 0.0025, 0.001})};
    case kExprMouthStretch:
      return {Sym(kCorner, {0.010, 0.010, 0.025}, {0.005, -0.001, -0.002})};
    case kExprLipFunnel:
      return {Lips(kLipCentre, {0.018, 0.010, 0.02}, {0, 0.002, 0.004}, {0, -0.002, 0.004})};
  }
  return {};
}

using Field = std::function<Vec3d(const Vec3d& p, double jaw)>;

Field TermsField(std::vector<Term> terms) {
  return [terms = std::move(terms)](const Vec3d& p, double jaw) { return Evaluate(terms, p, jaw); };
}

Field ShapeField(int k) {
  switch (k) {
    case kShapeHeadWidth: return [](const Vec3d& p, double) { return Vec3d(0.035 * p.x(), 0, 0); };
    case kShapeHeadLength:
      return [](const Vec3d& p, double) { return Vec3d(0, 0, 0.04 * (p.z() + 0.012)); };
    case kShapeHeadHeight:
      return [](const Vec3d& p, double) { return Vec3d(0, 0.05 * std::max(0.0, p.y() - 0.02), 0); };
    case kShapeJawWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.06 * p.x() * SmoothStep(-0.02, -0.08, p.y()), 0, 0);
      };
    case kShapeNoseLength:
      return TermsField({One({0, -0.008, 0.105}, {0.010, 0.015, 0.015}, {0, -0.002, 0.003})});
    case kShapeNoseWidth:
      return [](const Vec3d& p, double) {
        return Vec3d(0.15 * p.x() * Bump(p, {0, -0.012, 0.1}, {0.015, 0.015, 0.02}), 0, 0);
      };
    case kShapeEyeSpacing:
      return TermsField({Sym({kEyeX, 0.03, 0.07}, {0.016, 0.012, 0.03}, {0.002, 0, 0})});
    case kShapeChin:
      return TermsField({One({0, -0.075, 0.085}, {0.018, 0.012, 0.02}, {0, -0.001, 0.004})});
    case kShapeCheekbones:
      return TermsField({Sym({0.047, 0.006, 0.07}, {0.013, 0.010, 0.03}, {0.002, 0, 0.002})});
    case kShapeLipFullness:
      return TermsField({Lips(kLipCentre, {0.020, 0.008, 0.015}, {0, 0.0007, 0.0015},
                              {0, -0.0007, 0.0015})});
    case kShapeForehead:
      return TermsField({One({0, 0.075, 0.07}, {0.040, 0.020, 0.03}, {0, 0, -0.004})});
    case kShapeEarSize: return [](const Vec3d&, double) { return Vec3d(0, 0, 0); };  // ears only
    case kShapeBrowRidge:
      return TermsField({Sym({0.025, 0.047, 0.085}, {0.020, 0.006, 0.02}, {0, 0, 0.002})});
    case kShapeFaceLength:
      return [](const Vec3d& p, double) {
        return Vec3d(0, 0.05 * std::min(0.0, std::max(p.y(), -0.11) - 0.03), 0);
      };
  }
  return [](const Vec3d&, double) { return Vec3d(0, 0, 0); };
}

// Smooth generic field: amplitude · cos(k1 π u1) · cos(k2 π u2) · direction, where u are the
// vertex coordinates normalized over the head's bounding box and k ∈ {1, 2, 3}. The nine
// cosines are tabulated per vertex once ([feature][vertex]) so each component is a tight loop.
constexpr int kNumCosines = 9;  // [axis * 3 + k − 1]
using CosineTable = std::array<std::vector<float>, kNumCosines>;

template <typename PointOf>
CosineTable Cosines(int num_vertices, PointOf point_of) {
  static const Vec3d lo(-0.11, -0.23, -0.13), extent(0.22, 0.36, 0.26);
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

// Where a vertex samples the shape field: rigid parts use one anchor for the whole part.
Vec3d ShapeAnchor(const Mesh& mesh, const VertexInfo& v) {
  switch (v.part) {
    case Part::kLeftEyeball: return mesh.eye_centre[0];
    case Part::kRightEyeball: return mesh.eye_centre[1];
    case Part::kLeftEar: return mesh.ear_anchor[0];
    case Part::kRightEar: return mesh.ear_anchor[1];
    case Part::kUpperTeeth: return mesh.upper_teeth_centre;
    case Part::kLowerTeeth: return mesh.lower_teeth_centre;
    default: return v.p;
  }
}

// Expression mask: the front of the face between the hairline and the throat; eyeballs,
// teeth and ears are excluded (they move only with their joints).
double ExpressionMask(const VertexInfo& v) {
  if (v.part != Part::kSkin && v.part != Part::kMouthCavity) return 0.0;
  return v.front * SmoothStep(-0.112, -0.092, v.p.y()) * (1.0 - SmoothStep(0.065, 0.09, v.p.y()));
}

void SetRow(MatXfR& dirs, int row, int vertex, const Vec3d& d) {
  for (int k = 0; k < 3; ++k) dirs(row, 3 * vertex + k) = static_cast<float>(d[k]);
}

void FillShape(const Mesh& mesh, int n_shape, MatXfR& dirs) {
  const int nv = static_cast<int>(mesh.vertices.size());
  SplitMix64 rng(0x5EEDBA5Eull);
  const CosineTable cosines =
      Cosines(nv, [&](int i) { return ShapeAnchor(mesh, mesh.vertices[i]); });
  const std::vector<float> everywhere(nv, 1.0f);
  for (int k = 0; k < n_shape; ++k) {
    const SmoothField smooth =
        RandomSmoothField(rng, 0.0012 / (1.0 + 0.02 * (k - kProceduralNumSemanticShape)));
    if (k >= kProceduralNumSemanticShape) {
      WriteSmoothField(smooth, cosines, everywhere, dirs.row(k).data());
      continue;
    }
    const Field field = ShapeField(k);
    for (int i = 0; i < nv; ++i) {
      const VertexInfo& v = mesh.vertices[i];
      const Vec3d anchor = ShapeAnchor(mesh, v);
      const bool ear = v.part == Part::kLeftEar || v.part == Part::kRightEar;
      SetRow(dirs, k, i, k == kShapeEarSize && ear ? Vec3d(0.12 * (v.p - anchor)) : field(anchor, v.jaw));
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
    const std::vector<Term> terms = ExpressionTerms(k);
    for (int i = 0; i < nv; ++i) {
      const VertexInfo& v = mesh.vertices[i];
      if (mask[i] != 0.0f) SetRow(dirs, n_shape + k, i, mask[i] * Evaluate(terms, v.p, v.jaw));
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
