// File: displacement_field.h (internal to the procedural head)
//
// The building blocks of the procedural head's semantic blendshapes: a displacement field
// d(p, jaw) over the neutral mesh, written as sums of Gaussian bump terms
//
//   d(p) = Σ_t Bump(p; c_t, s_t) · ((1 − jaw)·d_upper + jaw·d_lower)      (mirrored across x = 0
//                                                                          for symmetric terms)
//
// (the jaw weight separates the two lips at the mouth slit) or as any other function of the
// point. procedural_expressions.cc (ψ) and procedural_shapes.cc (β) define the components.
#pragma once

#include <functional>
#include <vector>

#include "core/head/procedural/procedural_mesh.h"
#include "core/util/math.h"

namespace gaia::procedural {

struct BumpTerm {
  Vec3d c, s, d_upper, d_lower;
  bool mirror = false;
};

// Symmetric pair (the term at c and its mirror at −c.x, displacement mirrored), one term, and a
// term that moves the upper and lower lip differently.
inline BumpTerm Sym(Vec3d c, Vec3d s, Vec3d d) { return {c, s, d, d, true}; }
inline BumpTerm One(Vec3d c, Vec3d s, Vec3d d) { return {c, s, d, d, false}; }
inline BumpTerm Lips(Vec3d c, Vec3d s, Vec3d du, Vec3d dl) { return {c, s, du, dl, false}; }

inline Vec3d EvaluateTerms(const std::vector<BumpTerm>& terms, const Vec3d& p, double jaw) {
  Vec3d d = Vec3d::Zero();
  for (const BumpTerm& t : terms) {
    const Vec3d dir = (1.0 - jaw) * t.d_upper + jaw * t.d_lower;
    d += Bump(p, t.c, t.s) * dir;
    if (t.mirror) {
      const Vec3d mc(-t.c.x(), t.c.y(), t.c.z());
      d += Bump(p, mc, t.s) * Vec3d(-dir.x(), dir.y(), dir.z());
    }
  }
  return d;
}

// A displacement field at a point (the part's anchor for rigid parts) with its jaw weight.
using DisplacementField = std::function<Vec3d(const Vec3d& p, double jaw)>;

inline DisplacementField TermsField(std::vector<BumpTerm> terms) {
  return [terms = std::move(terms)](const Vec3d& p, double jaw) { return EvaluateTerms(terms, p, jaw); };
}

// Surface points the components are placed by (neutral head, metres).
inline const Vec3d kLipCentre(0.0, kMouthY, 0.090);
inline const Vec3d kLipCorner(kMouthHalfWidth, kMouthY, 0.079);

// ψ_k's terms for the semantic expressions (k < kProceduralNumSemanticExpr), empty otherwise.
std::vector<BumpTerm> ExpressionTerms(int k);
// β_k's field for the semantic shape components (k < kProceduralNumSemanticShape); ear_size
// is handled by the caller (it scales the ears about their anchors).
DisplacementField ShapeField(int k);

}  // namespace gaia::procedural
