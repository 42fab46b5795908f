#include "core/generator/procedural/crease_patterns.h"

#include <cmath>

namespace gaia {
namespace {

// 1 on the integers, falling to 0 at ±width.
float LineAt(float t, float width) { return 1.0f - SmoothStep(0.0f, width, std::abs(t - std::round(t))); }

// Crease line with a faint lit ridge just beside it.
float Profile(float t, float width) { return -LineAt(t, width) + 0.35f * LineAt(t - 2.2f * width, width); }

float Window(float x, float lo, float hi, float fade) {
  return SmoothStep(lo, lo + fade, x) * (1.0f - SmoothStep(hi - fade, hi, x));
}

}  // namespace

int CreasesAt(const FaceAnchors& a, const Vec3f& p, const Vec3f& normal, bool on_lips,
              std::array<CreasePattern, kMaxCreases>& out) {
  if (normal.z() < 0.0f) return 0;
  const Vec3f q = a.ToHead(p);
  const float x = std::abs(q.x());
  int n = 0;
  auto add = [&](const Vec3f& axis, float profile, float weight) {
    if (weight <= 1e-3f || profile == 0.0f || n == kMaxCreases) return;
    out[n++] = CreasePattern{axis, profile, weight};
  };
  // Forehead lines.
  add(Vec3f::UnitY(), Profile(q.y() / 0.12f + 0.1f * std::sin(2.5f * q.x()), 0.14f),
      Window(q.y(), 0.47f, 1.0f, 0.1f) * (1.0f - SmoothStep(0.65f, 0.95f, x)));
  // Glabella lines.
  add(Vec3f::UnitX(), -LineAt((x - 0.09f) / 0.2f, 0.16f) * (x < 0.19f ? 1.0f : 0.0f),
      Window(q.y(), 0.14f, 0.52f, 0.1f));
  // Crow's feet: rays from the outer canthus.
  const float corner_x = 0.5f + 0.23f, dx = x - corner_x, dy = q.y() + 0.02f;
  const float r = std::sqrt(dx * dx + dy * dy);
  if (dx > -0.02f) {
    const float angle = std::atan2(dy, dx);
    add(Vec3f::UnitY(), 0.6f * Profile(angle / 0.33f, 0.16f),
        Window(r, 0.04f, 0.26f, 0.07f) * (1.0f - SmoothStep(0.7f, 1.0f, std::abs(angle))));
  }
  // Nasolabial folds: from the nose wing to below the mouth corner, signed distance s > 0 on the
  // cheek side.
  const Vec3f nose = a.ToHead(Vec3f(a.nose_half_width + a.origin.x(), a.nose_base_y, 0));
  const Vec3f mouth = a.ToHead(a.mouth);
  const Vec2f start(nose.x() + 0.08f, nose.y() + 0.08f);
  const Vec2f end(a.mouth_half_width / a.unit + 0.14f, mouth.y() - 0.28f);
  const Vec2f along = (end - start).normalized();
  const Vec2f across(-along.y(), along.x());  // points outward (+x side) for a downward fold
  const Vec2f rel = Vec2f(x, q.y()) - start;
  const float t = rel.dot(along) / (end - start).norm();
  const float s = rel.dot(across) * (across.x() > 0 ? 1.0f : -1.0f);
  const float fold = -(1.0f - SmoothStep(0.0f, 0.045f, std::abs(s))) +
                     0.4f * SmoothStep(0.03f, 0.07f, s) * (1.0f - SmoothStep(0.1f, 0.2f, s));
  const float side = q.x() >= 0 ? 1.0f : -1.0f;
  add(Vec3f(side * across.x(), across.y(), 0.0f).normalized(), fold, Window(t, -0.05f, 1.05f, 0.15f));
  // Lip lines.
  if (on_lips) add(Vec3f::UnitX(), -LineAt(q.x() / 0.055f, 0.2f), 1.0f);
  return n;
}

}  // namespace gaia
