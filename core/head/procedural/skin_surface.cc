#include "core/head/procedural/skin_surface.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/head/procedural/procedural_mesh.h"

namespace gaia::procedural {
namespace {

// Horizontal ring at one height: superellipse |x/rx|^n + |(z − cz)/r|^n = 1, with r = rf and
// n = nf in front of the centre (a lower nf narrows the jaw toward the chin) and r = rb, n = nb
// behind it.
struct Ring {
  double rx, rf, rb, cz, nf, nb;
};

// Below the cranium: cheeks, jaw, chin, under-chin, neck, then the trapezius slope widening to
// the shoulders, chest and back (a knot table, Hermite-interpolated).
constexpr Ring kKnotRings[] = {
    {0.0765, 0.094, 0.104, -0.010, 2.3, 2.3},  // cranium base
    {0.0745, 0.092, 0.098, -0.010, 2.4, 2.4},  // zygomatic arches
    {0.0690, 0.091, 0.088, -0.012, 2.3, 2.4},  // cheeks
    {0.0610, 0.088, 0.076, -0.014, 2.1, 2.4},  // jaw angles
    {0.0520, 0.082, 0.068, -0.016, 1.85, 2.3},  // lower jaw
    {0.0460, 0.066, 0.064, -0.020, 1.8, 2.1},  // under the mandible
    {0.0510, 0.050, 0.062, -0.024, 2.0, 2.0},  // throat
    {0.0530, 0.051, 0.061, -0.026, 2.0, 2.0},  // neck
    {0.0570, 0.056, 0.063, -0.028, 2.1, 2.1},  // neck base
    {0.0800, 0.066, 0.072, -0.030, 2.5, 2.5},  // trapezius
    {0.1250, 0.080, 0.085, -0.032, 2.9, 2.9},
    {0.1600, 0.092, 0.094, -0.034, 3.2, 3.2},
    {0.1850, 0.100, 0.100, -0.035, 3.4, 3.4},  // shoulders
    {0.1920, 0.104, 0.102, -0.035, 3.4, 3.4},
    {0.1860, 0.104, 0.100, -0.035, 3.2, 3.2}};  // torso bottom
constexpr double kKnotY[] = {kCraniumBaseY, 0.005, -0.025, -0.050, -0.068, -0.082, -0.098, -0.125,
                             -0.150,        -0.170, -0.190, -0.210, kShoulderY, -0.280, kTorsoBottomY};
constexpr int kNumKnots = static_cast<int>(std::size(kKnotY));
static_assert(std::size(kKnotRings) == std::size(kKnotY));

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

// (1 − t^p)^(1/p), t the height over the cranium base in half-heights: a squarer forehead
// (larger p) than sides and back.
double CraniumProfile(double t, double p) {
  return std::pow(std::max(0.0, 1.0 - std::pow(std::min(1.0, t), p)), 1.0 / p);
}

Ring RingAt(double y) {
  if (y >= kCraniumBaseY) {
    const Ring& base = kKnotRings[0];
    const double t = (y - kCraniumBaseY) / kCraniumHalfHeight;
    // The vertex sits behind the forehead: the ring centre moves back as it rises.
    return {base.rx * CraniumProfile(t, 2.2), base.rf * CraniumProfile(t, 2.7),
            base.rb * CraniumProfile(t, 2.3), base.cz - 0.014 * t * t, base.nf - 0.2 * t, base.nb - 0.2 * t};
  }
  return {KnotValue(y, &Ring::rx), KnotValue(y, &Ring::rf), KnotValue(y, &Ring::rb),
          KnotValue(y, &Ring::cz), KnotValue(y, &Ring::nf), KnotValue(y, &Ring::nb)};
}

double SignedPow(double v, double e) { return std::copysign(std::pow(std::abs(v), e), v); }

double Gauss2(double x, double y, double cx, double cy, double sx, double sy) {
  return std::exp(-0.5 * (Square((x - cx) / sx) + Square((y - cy) / sy)));
}

// 1 inside [lo, hi] in y, fading over `fade` at both ends.
double Band(double y, double lo, double hi, double fade) {
  return SmoothStep(lo - fade, lo, y) * (1.0 - SmoothStep(hi, hi + fade, y));
}

// Nose: the dorsum from the nasion to the tip lobule (height over the face and half-width
// growing down the nose), the columella falling to the subnasale, and the nostril wings (alae)
// beside the tip with the alar groove around them.
double NoseRelief(double x, double y) {
  double h = 0.0, w = 0.005;
  constexpr double kTipRound = 0.0035;  // the lobule's rounding below the tip
  if (y <= kNasionY + 0.008 && y >= kNoseTipY) {
    const double t = Clamp((kNasionY - y) / (kNasionY - kNoseTipY), 0.0, 1.0);
    h = 0.0030 * SmoothStep(kNasionY + 0.008, kNasionY - 0.002, y) + 0.0150 * std::pow(t, 1.1) +
        0.0025 * SmoothStep(0.6, 1.0, t);
    w = 0.0052 + 0.0030 * t + 0.0050 * SmoothStep(0.55, 1.0, t);
  } else if (y < kNoseTipY && y > kSubnasaleY) {
    const double t = (kNoseTipY - y) / (kNoseTipY - kSubnasaleY);
    h = 0.0215 * std::pow(std::cos(t * kPi / 2), 0.55) * (1.0 - 0.15 * SmoothStep(0.0, kTipRound, kNoseTipY - y));
    w = 0.0132 - 0.004 * t;
  }
  const double across = std::pow(std::max(0.0, 1.0 - Square(x / w)), 1.6);
  const double ax = std::abs(x);
  const double alae = 0.0075 * Gauss2(ax, y, kAlaX, kAlaY, 0.0052, 0.0046);
  const double alar_groove = -0.0016 * std::exp(-0.5 * Square((std::hypot((ax - kAlaX) / 1.1, y - kAlaY) - 0.0068) / 0.0016)) *
                             (1.0 - SmoothStep(kAlaY - 0.002, kAlaY + 0.006, y) * SmoothStep(kAlaX, kAlaX - 0.006, ax));
  return h * across + alae + alar_groove;
}

// Lips: the upper vermilion (with the cupid's bow and its white roll) above the lip line, the
// fuller lower vermilion below it; both thin out toward the corners.
double LipRelief(double x, double y) {
  const double upper_w = std::pow(std::max(0.0, 1.0 - Square(x / kUpperLipHalfWidth)), 0.65);
  const double lower_w = std::pow(std::max(0.0, 1.0 - Square(x / kLowerLipHalfWidth)), 0.6);
  const double bow = 0.0009 * Gauss2(std::abs(x), y, 0.0055, kMouthY + kUpperLipHeight, 0.004, 0.0012);
  return 0.0040 * upper_w * std::exp(-0.5 * Square((y - (kMouthY + 0.0038)) / 0.0034)) +
         0.0048 * lower_w * std::exp(-0.5 * Square((y - (kMouthY - 0.0048)) / 0.0040)) + bow * upper_w;
}

// Facial relief along the ring normal, metres.
double FaceRelief(double x, double y) {
  const double ax = std::abs(x);
  double d = 0.0;
  // Brow ridge along the upper orbit rim (lower toward the temples), and the glabella.
  const double ridge_y = 0.047 - 0.005 * Square((ax - 0.026) / 0.03);
  d += 0.0040 * std::exp(-0.5 * Square((y - ridge_y) / 0.0060)) * (1 - SmoothStep(0.045, 0.063, ax));
  d += 0.0015 * Gauss2(x, y, 0.0, 0.048, 0.012, 0.006);              // glabella
  d -= 0.0016 * Gauss2(x, y, 0.0, 0.0375, 0.010, 0.0045);            // nasion
  d += 0.0018 * Gauss2(ax, y, 0.024, 0.078, 0.02, 0.018);            // frontal eminences
  d -= 0.0046 * Gauss2(ax, y, kEyeX, 0.030, 0.018, 0.013);            // orbits
  d -= 0.0012 * Gauss2(ax, y, 0.024, 0.0155, 0.010, 0.0040);          // tear troughs
  d += NoseRelief(x, y);
  d += 0.0050 * Gauss2(ax, y, 0.047, 0.009, 0.015, 0.011);            // cheekbones
  d += 0.0032 * Gauss2(ax, y, 0.035, -0.010, 0.012, 0.012);           // malar fat pads
  d += 0.0085 * Gauss2(x, y, 0.0, -0.034, 0.027, 0.019);              // maxilla / dental arch
  d -= 0.0009 * std::exp(-0.5 * Square(x / 0.0032)) * Band(y, kMouthY + kUpperLipHeight, kSubnasaleY - 0.002, 0.003);
  d += LipRelief(x, y);
  d -= 0.0010 * Gauss2(ax, y, kMouthHalfWidth + 0.001, kMouthY, 0.003, 0.004);  // corner dimples
  d -= 0.0026 * Gauss2(x, y, 0.0, -0.0515, 0.019, 0.0040);           // mentolabial sulcus
  d += 0.0095 * Gauss2(x, y, 0.0, kChinY, 0.016, 0.0095);            // chin
  d -= 0.0036 * Gauss2(ax, y, 0.066, 0.046, 0.012, 0.016);            // temples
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

// Shape of an open lid margin across the almond: 1 at its apex s = a, 0 at the canthi s = ±1,
// where s runs from the nasal (−1) to the temporal (+1) canthus.
double MarginShape(double s, double apex) {
  const double r = s >= apex ? (s - apex) / (1.0 - apex) : (s - apex) / (1.0 + apex);
  return std::pow(std::max(0.0, 1.0 - r * r), 0.7);
}

// Nasal-to-temporal almond coordinate: the left eye's nose side is −x, the right eye's +x.
double NasalTemporal(double u, int eye) { return eye == 0 ? u : -u; }

// Weight of the lid ellipsoid around an eye: 1 over the almond, 0 beyond the socket rim.
double SocketWeight(double x, double y, const Vec3d& c) {
  const double rho = std::hypot((x - c.x()) / kAlmondHalfWidth, (y - (kEyeCutY + 0.0015)) / 0.0095);
  return 1.0 - SmoothStep(0.9, 1.5, rho);
}

}  // namespace

double NoseHeight(double x, double y) { return NoseRelief(x, y); }

Vec3d RingPoint(double lambda, double y, Vec3d* normal) {
  const Ring r = RingAt(y);
  const double s = std::sin(lambda), c = std::cos(lambda), e = 2.0 / (c >= 0 ? r.nf : r.nb);
  const double rz = c >= 0 ? r.rf : r.rb;
  const Vec3d p(r.rx * SignedPow(s, e), y, r.cz + rz * SignedPow(c, e));
  const Vec3d n(SignedPow(s, 2.0 - e) / std::max(r.rx, 1e-6), 0.0,
                SignedPow(c, 2.0 - e) / std::max(rz, 1e-6));
  *normal = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d(0, 1, 0);
  return p;
}

double EyeX(int eye) { return eye == 0 ? kEyeX : -kEyeX; }

double FrontWeight(double lambda) { return SmoothStep(0.17, 0.5, std::cos(lambda)); }

// The cornea's apex sits this far behind the face surface at the eye centre: the eyes are set
// into the orbits, the nose bridge and the lateral rims in front of them in turned views.
constexpr double kEyeSetBack = 0.0022;

Vec3d EyeCentre(int eye) {
  const double y = kEyeCutY + 0.0015;
  const Vec3d surface = FacePoint(LambdaForX(EyeX(eye), y), y);
  return {EyeX(eye), y, surface.z() - kEyeballRadius - kCorneaBulge - kEyeSetBack};
}

Vec3d EarAnchor(int ear) {
  Vec3d n;
  const double lambda = (ear == 0 ? 1.0 : -1.0) * 98.0 * kPi / 180.0;
  return RingPoint(lambda, 0.012, &n);
}

double AlmondU(double x, int eye) { return (x - EyeX(eye)) / kAlmondHalfWidth; }

double UpperMarginY(double u, int eye) {
  return kEyeCutY + kUpperLidHeight * MarginShape(NasalTemporal(u, eye), -0.12);
}
double LowerMarginY(double u, int eye) {
  return kEyeCutY - kLowerLidHeight * MarginShape(NasalTemporal(u, eye), 0.15);
}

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
    // The skin never dips behind the eyeball: lids and canthi cover it from every side.
    constexpr double kCover = kEyeballRadius + kCorneaBulge + 0.0010;
    const double r2 = Square(p.x() - c.x()) + Square(y - c.y());
    if (r2 < kCover * kCover) p.z() = std::max(p.z(), c.z() + std::sqrt(kCover * kCover - r2));
  }
  return p;
}

}  // namespace gaia::procedural
