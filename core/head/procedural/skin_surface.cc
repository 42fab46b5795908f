#include "core/head/procedural/skin_surface.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/head/procedural/procedural_mesh.h"

namespace gaia::procedural {
namespace {

// Horizontal ring at one height: superellipse |x/rx|^n + |(z − cz)/r|^n = 1, with r = rf in
// front of the centre and rb behind it.
struct Ring {
  double rx, rf, rb, cz, n;
};

// Below the cranium centre: jaw, chin, under-chin and neck, from a knot table.
constexpr Ring kKnotRings[] = {
    {0.077, 0.098, 0.104, -0.012, 2.4}, {0.074, 0.097, 0.100, -0.012, 2.4},
    {0.068, 0.097, 0.090, -0.012, 2.4}, {0.059, 0.093, 0.078, -0.012, 2.4},
    {0.051, 0.082, 0.071, -0.013, 2.3}, {0.053, 0.062, 0.068, -0.018, 2.1},
    {0.056, 0.056, 0.066, -0.022, 2.0}, {0.058, 0.058, 0.066, -0.022, 2.0}};
constexpr double kKnotY[] = {0.02, -0.01, -0.04, -0.07, -0.09, -0.105, -0.125, -0.22};
constexpr int kNumKnots = static_cast<int>(std::size(kKnotY));

// Cubic Hermite through the knots (finite-difference tangents, flat at both ends).
double KnotValue(double y, double Ring::*field) {
  if (y >= kKnotY[0]) return kKnotRings[0].*field;
  if (y <= kKnotY[kNumKnots - 1]) return kKnotRings[kNumKnots - 1].*field;
  int i = 0;
  while (y < kKnotY[i + 1]) ++i;
  auto slope = [&](int k) {  // d value / d(−y)
    if (k == 0 || k == kNumKnots - 1) return 0.0;
    return (kKnotRings[k + 1].*field - kKnotRings[k - 1].*field) / (kKnotY[k - 1] - kKnotY[k + 1]);
  };
  const double h = kKnotY[i] - kKnotY[i + 1];
  const double t = (kKnotY[i] - y) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * (kKnotRings[i].*field) + (t3 - 2 * t2 + t) * h * slope(i) +
         (-2 * t3 + 3 * t2) * (kKnotRings[i + 1].*field) + (t3 - t2) * h * slope(i + 1);
}

// (1 − |(y − y_c)/h|^p)^(1/p): a squarer crown in front (larger p) than at the sides.
double CraniumProfile(double y, double p) {
  const double t = std::min(1.0, std::abs((y - kCraniumCentreY) / kCraniumHalfHeight));
  return std::pow(std::max(0.0, 1.0 - std::pow(t, p)), 1.0 / p);
}

Ring RingAt(double y) {
  if (y >= kCraniumCentreY) {
    const Ring& top = kKnotRings[0];
    return {top.rx * CraniumProfile(y, 2.3), top.rf * CraniumProfile(y, 3.0),
            top.rb * CraniumProfile(y, 2.3), top.cz, top.n};
  }
  return {KnotValue(y, &Ring::rx), KnotValue(y, &Ring::rf), KnotValue(y, &Ring::rb),
          KnotValue(y, &Ring::cz), KnotValue(y, &Ring::n)};
}

double SignedPow(double v, double e) { return std::copysign(std::pow(std::abs(v), e), v); }

// Ring point and its horizontal outward normal.
Vec3d RingPoint(double lambda, double y, Vec3d* normal) {
  const Ring r = RingAt(y);
  const double s = std::sin(lambda), c = std::cos(lambda), e = 2.0 / r.n;
  const double rz = c >= 0 ? r.rf : r.rb;
  const Vec3d p(r.rx * SignedPow(s, e), y, r.cz + rz * SignedPow(c, e));
  const Vec3d n(SignedPow(s, 2.0 - e) / std::max(r.rx, 1e-6), 0.0,
                SignedPow(c, 2.0 - e) / std::max(rz, 1e-6));
  *normal = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d(0, 1, 0);
  return p;
}

double Gauss2(double x, double y, double cx, double cy, double sx, double sy) {
  return std::exp(-0.5 * (Square((x - cx) / sx) + Square((y - cy) / sy)));
}

// Nose: dorsum from the nasion (y 0.040) to the tip (y −0.012), columella underside to the
// subnasale (y −0.026), plus the alae beside the tip.
double NoseRelief(double x, double y) {
  double h = 0.0, w = 0.006;
  if (y <= 0.045 && y >= -0.012) {
    const double t = Clamp((0.040 - y) / 0.052, 0.0, 1.0);
    h = 0.003 + 0.021 * std::pow(t, 1.3);
    w = 0.0062 + 0.0048 * t;
  } else if (y < -0.012 && y > -0.026) {
    const double t = (-0.012 - y) / 0.014;
    h = 0.024 * std::pow(std::cos(t * kPi / 2), 0.7);
    w = 0.011;
  }
  const double across = std::pow(std::max(0.0, 1.0 - Square(x / w)), 1.5);
  const double alae = 0.0085 * Gauss2(std::abs(x), y, 0.0135, -0.017, 0.0048, 0.0048);
  return h * across + alae;
}

double LipRelief(double x, double y) {
  const double upper_w = std::pow(std::max(0.0, 1.0 - Square(x / 0.026)), 0.7);
  const double lower_w = std::pow(std::max(0.0, 1.0 - Square(x / 0.023)), 0.7);
  return 0.0042 * upper_w * std::exp(-0.5 * Square((y - (kMouthY + 0.0045)) / 0.0032)) +
         0.0050 * lower_w * std::exp(-0.5 * Square((y - (kMouthY - 0.0058)) / 0.0040));
}

// Facial relief along the ring normal, metres.
double FaceRelief(double x, double y) {
  const double ax = std::abs(x);
  double d = 0.0;
  d += 0.0045 * std::exp(-0.5 * Square((y - 0.047) / 0.0055)) * (1 - SmoothStep(0.045, 0.062, ax));
  d -= 0.006 * Gauss2(ax, y, kEyeX, 0.030, 0.019, 0.014);         // sockets
  d += NoseRelief(x, y);
  d += 0.0055 * Gauss2(ax, y, 0.047, 0.006, 0.014, 0.010);        // cheekbones
  d += 0.0090 * Gauss2(x, y, 0.0, -0.042, 0.030, 0.020);          // maxilla / muzzle
  d += LipRelief(x, y);
  d -= 0.0025 * Gauss2(x, y, 0.0, -0.056, 0.020, 0.004);          // mentolabial sulcus
  d += 0.0075 * Gauss2(x, y, 0.0, -0.073, 0.016, 0.011);          // chin
  d -= 0.0040 * Gauss2(ax, y, 0.065, 0.045, 0.012, 0.015);        // temples
  return d;
}

Vec3d FacePoint(double lambda, double y) {
  Vec3d n;
  const Vec3d p = RingPoint(lambda, y, &n);
  return p + FrontWeight(lambda) * FaceRelief(p.x(), y) * n;
}

// Longitude of the face point with the given x on row y (bisection on the front half).
double LambdaForX(double x, double y) {
  double lo = -kPi / 2, hi = kPi / 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (FacePoint(mid, y).x() < x ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Shape of the open lid margins across the almond: 1 at its centre, 0 at the canthi.
double MarginShape(double u) { return std::pow(std::max(0.0, 1.0 - u * u), 0.7); }

// Weight of the lid ellipsoid around an eye: 1 over the almond, 0 beyond the socket rim.
double SocketWeight(double x, double y, const Vec3d& c) {
  const double rho = std::hypot((x - c.x()) / kAlmondHalfWidth, (y - (kEyeCutY + 0.002)) / 0.0105);
  return 1.0 - SmoothStep(0.9, 1.5, rho);
}

}  // namespace

double EyeX(int eye) { return eye == 0 ? kEyeX : -kEyeX; }

double FrontWeight(double lambda) { return SmoothStep(0.17, 0.5, std::cos(lambda)); }

Vec3d EyeCentre(int eye) {
  const double y = kEyeCutY + 0.0015;
  const Vec3d surface = FacePoint(LambdaForX(EyeX(eye), y), y);
  return {EyeX(eye), y, surface.z() - kEyeballRadius - kCorneaBulge - 0.0002};
}

Vec3d EarAnchor(int ear) {
  Vec3d n;
  const double lambda = (ear == 0 ? 1.0 : -1.0) * 98.0 * kPi / 180.0;
  return RingPoint(lambda, 0.012, &n);
}

double AlmondU(double x, int eye) { return (x - EyeX(eye)) / kAlmondHalfWidth; }

double UpperMarginY(double u) { return kEyeCutY + kUpperLidHeight * MarginShape(u); }
double LowerMarginY(double u) { return kEyeCutY - kLowerLidHeight * MarginShape(u); }

double LidZ(double x, double y, const Vec3d& c) {
  constexpr double kRx = 0.0175, kRy = 0.0150, kRz = 0.0150;
  const double q = 1.0 - Square((x - c.x()) / kRx) - Square((y - c.y()) / kRy);
  return c.z() + kRz * std::sqrt(std::max(0.04, q));
}

Vec3d SkinPoint(double lambda, double y, const std::array<Vec3d, 2>& eye_centres) {
  Vec3d p = FacePoint(lambda, y);
  const double front = FrontWeight(lambda);
  if (front <= 0.0) return p;
  for (const Vec3d& c : eye_centres) {
    const double w = front * SocketWeight(p.x(), y, c);
    if (w > 0.0) p.z() += w * (LidZ(p.x(), y, c) - p.z());
  }
  return p;
}

}  // namespace gaia::procedural
