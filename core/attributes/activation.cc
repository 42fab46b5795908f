#include "core/attributes/activation.h"

#include <cmath>

namespace gaia {
namespace {

// tanh to ~1e-7 absolute (|x| ≥ 1/8: 1 − 2/(e^{2|x|} + 1) through expf; below: the Taylor series
// to x⁷, error < 2e-10·|x|), about 3× cheaper than glibc's tanhf, which goes through expm1f.
// Every activation uses it, so identity and per-frame lifts agree bit for bit.
float Tanh(float x) {
  const float ax = std::abs(x);
  if (ax < 0.125f) {
    const float x2 = x * x;
    return x * (1.0f + x2 * (-1.0f / 3.0f + x2 * (2.0f / 15.0f - x2 * (17.0f / 315.0f))));
  }
  const float t = 1.0f - 2.0f / (std::exp(2.0f * std::min(ax, 20.0f)) + 1.0f);
  return std::copysign(t, x);
}

float OvershootTanh(float a, float overshoot) { return Tanh(a) * (1.0f + 2.0f * overshoot) - overshoot; }

float InverseOvershootTanh(float y, float overshoot) {
  const float t = (y + overshoot) / (1.0f + 2.0f * overshoot);
  return std::atanh(Clamp(t, -0.999999f, 0.999999f));
}

}  // namespace

float Softplus(float x) { return x > 20.0f ? x : std::log1p(std::exp(x)); }

Vec3f ActivatePositionOffset(const float* a, const ActivationConstants& k) {
  return Vec3f(Tanh(a[0]), Tanh(a[1]), Tanh(a[2])) * k.position_range;
}

Vec3f ActivateScale(const float* a, const ActivationConstants& k) {
  Vec3f s;
  for (int i = 0; i < 3; ++i) s[i] = std::exp(-k.scale_max - Softplus(-(a[i] - k.scale_init) - k.scale_max));
  return s;
}

Eigen::Vector4f ActivateRotation(const float* a, const ActivationConstants& k) {
  const Vec3f r(k.rotation_range * Tanh(a[0]), k.rotation_range * Tanh(a[1]), k.rotation_range * Tanh(a[2]));
  const float theta = r.norm();
  const float sinc_half = theta < 1e-6f ? 0.5f - theta * theta / 48.0f : std::sin(0.5f * theta) / theta;
  Eigen::Vector4f q(std::cos(0.5f * theta), r.x() * sinc_half, r.y() * sinc_half, r.z() * sinc_half);
  if (k.gghead_quaternion_permutation) q = Eigen::Vector4f(q[3], q[0], q[1], q[2]);
  return q.normalized();
}

float ActivateOpacity(float a, const ActivationConstants& k) {
  const float o = 1.0f / (1.0f + std::exp(-a)) * (1.0f + 2.0f * k.opacity_overshoot) - k.opacity_overshoot;
  return Clamp(o, 0.0f, 1.0f);
}

void ActivateColor(const float* a, float* sh12, int first, int count, const ActivationConstants& k) {
  for (int i = first; i < first + count; ++i) sh12[i] = OvershootTanh(a[i], k.color_overshoot) * (0.5f / kShC0);
}

float InversePositionOffset(float offset, const ActivationConstants& k) {
  return std::atanh(Clamp(offset / k.position_range, -0.999999f, 0.999999f));
}

float InverseScale(float scale, const ActivationConstants& k) {
  // ln s = −s_max − softplus(y), y = −(a − s_init) − s_max  →  a = s_init − s_max − y.
  const float sp = Clamp(-k.scale_max - std::log(scale), 1e-6f, 80.0f);
  const float y = sp > 20.0f ? sp : std::log(std::expm1(sp));
  return k.scale_init - k.scale_max - y;
}

Vec3f InverseRotation(const Eigen::Quaternionf& q_in, const ActivationConstants& k) {
  Eigen::Quaternionf q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // angle in [0, π]
  const Eigen::AngleAxisf aa(q);
  const Vec3f r = aa.axis() * aa.angle();
  Vec3f a;
  for (int i = 0; i < 3; ++i) a[i] = std::atanh(Clamp(r[i] / k.rotation_range, -0.999999f, 0.999999f));
  return a;
}

float InverseOpacity(float opacity, const ActivationConstants& k) {
  const float s = Clamp((opacity + k.opacity_overshoot) / (1.0f + 2.0f * k.opacity_overshoot), 1e-6f, 1.0f - 1e-6f);
  return std::log(s / (1.0f - s));
}

float InverseColorDc(float rgb, const ActivationConstants& k) {
  return InverseColorCoefficient((rgb - 0.5f) / kShC0, k);
}

float InverseColorCoefficient(float sh, const ActivationConstants& k) {
  return InverseOvershootTanh(sh * (2.0f * kShC0), k.color_overshoot);
}

}  // namespace gaia
