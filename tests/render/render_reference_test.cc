// RenderReference (render_reference.h) against closed forms of the splatting forward pass
// (splatting.md §1): single Gaussians whose 2D covariance is known exactly, the culls, the
// depth order, the 1e-4 early stop, SH colour from hand-worked basis values, gsplat's
// antialiasing compensation, depth output and odd image sizes.
//
// Closed forms. For a Gaussian on the optical axis (p_view = (0, 0, z)), J = [diag(fx/z, fy/z) | 0]
// exactly (tx = ty = 0), so Σ2D = diag(fx/z, fy/z)·(W Σ Wᵀ)[0:2, 0:2]·diag(fx/z, fy/z): for an
// isotropic Gaussian of scale s seen by an unrotated camera, Σ2D = diag((fx·s/z)², (fy·s/z)²).
// The principal point (cx, cy) moves the splat anywhere in (or off) the image without leaving
// the axis. ClosedForm() then evaluates, in double, α = min(0.99, o·exp(power)) per pixel, the
// 1/255 skip and the radius / tile-rectangle cover, and checks that no pixel or rectangle edge
// sits so close to a threshold that float rounding could flip the decision.
//
// Tolerances. The renderer works in float (2^-24 ≈ 6e-8 relative per operation); a single-
// Gaussian pixel goes through ~20 roundings (Σ, J, conic, power, exp, blend) on values of order
// 1, and the α error is at most o·e^power·|power|·(relative power error ≈ 5e-7) ≤ 2e-7, so 1e-6
// (≈ 8 ulps of 1.0) bounds every colour / alpha difference with a factor ≥ 2 to spare (measured
// maxima are 0.7e-7 to 1.3e-7 per test).
#include "core/render/render_reference.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>
#include <vector>

#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

// splatting.md §1.2 item 9.
constexpr double kC0 = 0.28209479177387814;
constexpr double kC1 = 0.4886025119029199;
constexpr double kC2[5] = {1.0925484305920792, -1.0925484305920792, 0.31539156525252005,
                           -1.0925484305920792, 0.5462742152960396};
constexpr double kC3[7] = {-0.5900435899266435, 2.890611442640554, -0.4570457994644658,
                           0.3731763325901154,  -0.4570457994644658, 1.445305721320277,
                           -0.5900435899266435};
constexpr double kMinAlpha = 1.0 / 255.0;
constexpr double kTol = 1e-6;  // see the header comment

// A camera at the origin looking down +z (identity camera_from_world, OpenCV axes).
Camera MakeCamera(int width, int height, double fx, double fy, double cx, double cy) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = fx;
  camera.fy = fy;
  camera.cx = cx;
  camera.cy = cy;
  return camera;
}

// Gaussian i with a DC-only colour: sh0 = (rgb − 0.5)/C0, so C0·sh0 + 0.5 = rgb.
void SetGaussian(GaussianCloud& cloud, int i, const Vec3f& position, const Vec3f& scale,
                 float opacity, const Vec3d& rgb,
                 const Eigen::Vector4f& wxyz = Eigen::Vector4f(1, 0, 0, 0)) {
  cloud.SetPosition(i, position);
  cloud.SetScale(i, scale);
  cloud.SetRotation(i, wxyz);
  cloud.opacities[i] = opacity;
  float* sh = cloud.sh_of(i);
  std::fill(sh, sh + 3 * cloud.sh_coefficients(), 0.0f);
  for (int c = 0; c < 3; ++c) sh[c] = static_cast<float>((rgb[c] - 0.5) / kC0);
}

// One splat in screen space, in double.
struct Splat2D {
  double sxx = 0, sxy = 0, syy = 0;  // Σ2D before the +0.3 dilation, pixels²
  double u = 0, v = 0;               // centre, pixel (i, j) centred at (i + 0.5, j + 0.5)
  double opacity = 1;                // o (or o·ρ in antialiased mode)
  Vec3d rgb = Vec3d::Zero();
};

struct Expected {
  int width = 0, height = 0;
  std::vector<double> rgb, alpha;
  std::vector<double> blended_alpha;  // α where the Gaussian is blended, else 0
  int blended = 0;                    // pixels the Gaussian is blended into
  int below_threshold = 0;            // covered pixels skipped because α < 1/255
  int clipped_by_cover = 0;           // pixels with α ≥ 1/255 outside the tile rectangle
};

// Distance of q to the nearest integer, 1 when q is an exact integer (exact in float too, since
// every case below has dyadic or exactly-converted inputs there).
double IntegerMargin(double q) {
  const double d = std::abs(q - std::round(q));
  return d == 0 ? 1.0 : d;
}

// The image one splat renders to, by the formulas of splatting.md §1.2–1.4 evaluated in double.
Expected ClosedForm(const Splat2D& g, int width, int height, const Vec3f& bg) {
  Expected e;
  e.width = width;
  e.height = height;
  const double a = g.sxx + 0.3, b = g.sxy, c = g.syy + 0.3, det = a * c - b * b;
  const double mid = 0.5 * (a + c);
  const double three_sigma = 3.0 * std::sqrt(mid + std::sqrt(std::max(0.1, mid * mid - det)));
  EXPECT_GT(IntegerMargin(three_sigma), 1e-3) << "radius on the edge of an integer: fragile case";
  const double radius = std::ceil(three_sigma);
  const int gx = (width + 15) / 16, gy = (height + 15) / 16;
  auto rect = [](double q, int n) {
    EXPECT_GT(IntegerMargin(q), 1e-4) << "tile rectangle edge on a tile boundary: fragile case";
    return std::clamp(static_cast<int>(std::trunc(q)), 0, n);
  };
  const double uc = g.u - 0.5, vc = g.v - 0.5;
  const int min_x = rect((uc - radius) / 16, gx), max_x = rect((uc + radius + 15) / 16, gx);
  const int min_y = rect((vc - radius) / 16, gy), max_y = rect((vc + radius + 15) / 16, gy);
  const double ca = c / det, cb = -b / det, cc = a / det;
  const size_t n = static_cast<size_t>(width) * height;
  e.rgb.resize(3 * n);
  e.alpha.resize(n);
  e.blended_alpha.resize(n);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool covered = x / 16 >= min_x && x / 16 < max_x && y / 16 >= min_y && y / 16 < max_y;
      const double dx = g.u - (x + 0.5), dy = g.v - (y + 0.5);
      const double power = -0.5 * (ca * dx * dx + cc * dy * dy) - cb * dx * dy;
      const double raw = g.opacity * std::exp(power);
      double alpha = std::min(0.99, raw);
      if (raw >= kMinAlpha && !covered) ++e.clipped_by_cover;
      if (covered) {
        // Float error of α near 1/255 is ≤ α·|power|·1e-6 ≈ 2e-8 (|power| ≤ 5.4 there).
        EXPECT_GT(std::abs(raw - kMinAlpha), 1e-7) << "pixel " << x << "," << y << " at the 1/255 edge";
        if (raw < kMinAlpha) ++e.below_threshold;
      }
      if (!covered || raw < kMinAlpha) alpha = 0;
      if (alpha > 0) ++e.blended;
      const size_t pix = static_cast<size_t>(y) * width + x;
      for (int ch = 0; ch < 3; ++ch) e.rgb[3 * pix + ch] = g.rgb[ch] * alpha + bg[ch] * (1 - alpha);
      e.alpha[pix] = alpha;
      e.blended_alpha[pix] = alpha;
    }
  }
  return e;
}

// Largest |rendered − expected| over rgb and alpha.
double MaxError(const RenderOutput& out, const Expected& e) {
  EXPECT_EQ(out.width, e.width);
  EXPECT_EQ(out.height, e.height);
  if (out.rgb.size() != e.rgb.size() || out.alpha.size() != e.alpha.size()) {
    ADD_FAILURE() << "output sizes differ";
    return INFINITY;
  }
  double err = 0;
  for (size_t k = 0; k < e.rgb.size(); ++k) err = std::max(err, std::abs(out.rgb[k] - e.rgb[k]));
  for (size_t k = 0; k < e.alpha.size(); ++k) err = std::max(err, std::abs(out.alpha[k] - e.alpha[k]));
  return err;
}

// Bound for a splat seen through a rotated camera. The renderer's float p_view = R·p + t is off
// by up to 4·2^-24·(|p| + |t|) per component (three products and three sums, each ≤ ½ ulp of
// the largest term), which moves the centre by du = (f/z)·that many pixels; α moves by at most
// its steepest slope o/(σmin·√e) per pixel (σmin² = the small eigenvalue of the dilated Σ2D).
// Plus kTol for everything else. Typically 1e-6 + a few e-6.
double RotatedTolerance(const Splat2D& g, const Camera& camera, double z, double magnitude) {
  const double a = g.sxx + 0.3, c = g.syy + 0.3, mid = 0.5 * (a + c);
  const double sigma_min = std::sqrt(mid - std::sqrt(mid * mid - (a * c - g.sxy * g.sxy)));
  const double du = std::max(camera.fx, camera.fy) / z * 4 * 0x1p-24 * magnitude;
  return kTol + std::sqrt(2.0) * du * g.opacity / (sigma_min * std::sqrt(std::exp(1.0)));
}

float Pixel(const RenderOutput& out, int x, int y, int ch) {
  return out.rgb[3 * (static_cast<size_t>(y) * out.width + x) + ch];
}

// (a) On-axis isotropic Gaussian, σ² = (f·s/z)² + 0.3 = 64.3, radius ceil(3·sqrt(64.3 + √0.1))
// = 25. The α ≥ 1/255 disc reaches 3.30σ = 26.4 px, beyond the 25 px radius, so the tile cover
// clips it where the rectangle is tight, and the principal point is placed so that it is on both
// kinds of edge: x: uc + r + 15 = 63.7 → max tile 3, pixels from x = 48 (24.3 px from the
// centre, still visible) are not covered; y: vc − r = 16.2 → min tile 1, row 15 (26.2 px above,
// α = 0.0043) is not covered.
TEST(RenderReference, SingleIsotropicGaussianMatchesClosedForm) {
  const double f = 100, s = 0.16, z = 2, o = 0.9;
  const Camera camera = MakeCamera(96, 96, f, f, 24.2, 41.7);
  GaussianCloud cloud(1, 0);
  const Vec3d rgb(0.8, 0.3, 0.1);
  SetGaussian(cloud, 0, {0, 0, static_cast<float>(z)}, Vec3f::Constant(static_cast<float>(s)),
              static_cast<float>(o), rgb);
  RenderOptions options;
  options.background = Vec3f(0.2f, 0.5f, 1.0f);
  const RenderOutput out = RenderReference(cloud, camera, options);

  Splat2D g;
  g.sxx = g.syy = Square(f * s / z);
  g.u = static_cast<float>(camera.cx);  // u = fx·0/z + cx, exactly cx in float
  g.v = static_cast<float>(camera.cy);
  g.opacity = o;
  g.rgb = rgb;
  const Expected e = ClosedForm(g, camera.width, camera.height, options.background);
  EXPECT_GT(e.blended, 1000);
  EXPECT_GT(e.below_threshold, 100);   // the 1/255 skip is exercised
  EXPECT_GT(e.clipped_by_cover, 0);    // and so is the tile cover
  EXPECT_LE(MaxError(out, e), kTol);
  EXPECT_TRUE(out.depth.empty());
}

// The quaternion convention (w, x, y, z; R as splatting.md §1.2 item 3) and the camera rotation
// W: an anisotropic Gaussian on the axis of a rotated, translated camera. Expected Σ2D uses
// Eigen's quaternion → matrix (an independent implementation of the same Hamilton convention).
TEST(RenderReference, RotatedAnisotropicGaussianMatchesClosedForm) {
  SplitMix64 rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::Quaterniond cam_q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
    cam_q.normalize();
    Camera camera = MakeCamera(64, 48, 70, 80, 31.3, 23.6);
    const Mat3d r_cw = cam_q.toRotationMatrix();
    const Vec3d centre(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    camera.camera_from_world.topLeftCorner<3, 3>() = r_cw;
    camera.camera_from_world.topRightCorner<3, 1>() = -r_cw * centre;
    // Round the camera to what the renderer uses (float R, t) before deriving expectations.
    const Mat3d rf = r_cw.cast<float>().cast<double>();
    const Vec3d tf = (-r_cw * centre).cast<float>().cast<double>();

    const double z = rng.Uniform(2, 4);
    const Vec3f p = (centre + z * r_cw.transpose().col(2)).cast<float>();  // on the optical axis
    const Eigen::Vector4f q(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                            static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()));
    const Vec3f scale(static_cast<float>(rng.Uniform(0.02, 0.12)),
                      static_cast<float>(rng.Uniform(0.02, 0.12)),
                      static_cast<float>(rng.Uniform(0.02, 0.12)));
    GaussianCloud cloud(1, 0);
    const Vec3d rgb(0.2, 0.9, 0.6);
    SetGaussian(cloud, 0, p, scale, 0.7f, rgb, q);
    const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});

    const float* qs = cloud.rotations.data();  // as normalized by SetRotation
    const Mat3d rq = Eigen::Quaterniond(qs[0], qs[1], qs[2], qs[3]).toRotationMatrix();
    const Mat3d sigma = rq * scale.cast<double>().cwiseAbs2().asDiagonal() * rq.transpose();
    const Mat3d view_sigma = rf * sigma * rf.transpose();
    const Vec3d pv = rf * p.cast<double>() + tf;
    Splat2D g;
    g.sxx = Square(camera.fx / pv.z()) * view_sigma(0, 0);
    g.sxy = camera.fx / pv.z() * camera.fy / pv.z() * view_sigma(0, 1);
    g.syy = Square(camera.fy / pv.z()) * view_sigma(1, 1);
    g.u = camera.fx * pv.x() / pv.z() + camera.cx;  // cx ± 1e-5 (pv.x is rounding only)
    g.v = camera.fy * pv.y() / pv.z() + camera.cy;
    g.opacity = 0.7;
    g.rgb = rgb;
    const Expected e = ClosedForm(g, camera.width, camera.height, Vec3f(1, 1, 1));
    EXPECT_GT(e.blended, 20);
    // p_view.x, y are float rounding residues here, not exactly 0 (measured ≤ 5.3e-7).
    EXPECT_LE(MaxError(out, e), RotatedTolerance(g, camera, pv.z(), p.norm() + tf.norm()))
        << "trial " << trial;
  }
}

// The general case: rotated anisotropic Gaussians anywhere in the view of a rotated camera,
// against Σ2D = J W Σ Wᵀ Jᵀ written with Eigen matrices in double (J with the 1.3·tan clamp).
// This pins the index order of every product and the sign of J's third column, which the
// on-axis cases cannot see. Tolerance: RotatedTolerance (measured ≤ 1.7e-6, dominated by the
// rounding of the view transform on the smallest splats).
TEST(RenderReference, OffAxisRotatedGaussianMatchesEwaInDouble) {
  SplitMix64 rng(19);
  int drawn = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Camera camera = MakeCamera(57, 41, 45, 50, 27.1, 21.4);
    const Mat3d r = Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal())
                        .normalized().toRotationMatrix();
    const Vec3d centre(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    camera.camera_from_world.topLeftCorner<3, 3>() = r;
    camera.camera_from_world.topRightCorner<3, 1>() = -r * centre;
    const Mat3d rf = r.cast<float>().cast<double>();
    const Vec3d tf = (-r * centre).cast<float>().cast<double>();
    // A view-space point up to 1.6× the half field of view off-axis (so the clamp is hit too).
    const double z = rng.Uniform(1.5, 4);
    const Vec3d view(rng.Uniform(-1.6, 1.6) * camera.tan_half_fov_x() * z,
                     rng.Uniform(-1.6, 1.6) * camera.tan_half_fov_y() * z, z);
    const Vec3f p = (r.transpose() * (view - (-r * centre))).cast<float>();
    const Eigen::Vector4f q(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                            static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()));
    const Vec3f scale(static_cast<float>(rng.Uniform(0.03, 0.15)),
                      static_cast<float>(rng.Uniform(0.03, 0.15)),
                      static_cast<float>(rng.Uniform(0.03, 0.15)));
    GaussianCloud cloud(1, 0);
    const Vec3d rgb(0.7, 0.1, 0.5);
    SetGaussian(cloud, 0, p, scale, 0.8f, rgb, q);
    const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});

    const float* qs = cloud.rotations.data();
    const Mat3d rq = Eigen::Quaterniond(qs[0], qs[1], qs[2], qs[3]).toRotationMatrix();
    const Mat3d sigma = rq * scale.cast<double>().cwiseAbs2().asDiagonal() * rq.transpose();
    const Vec3d pv = rf * p.cast<double>() + tf;
    const double limx = 1.3 * camera.tan_half_fov_x(), limy = 1.3 * camera.tan_half_fov_y();
    const double txc = std::clamp(pv.x() / pv.z(), -limx, limx) * pv.z();
    const double tyc = std::clamp(pv.y() / pv.z(), -limy, limy) * pv.z();
    Eigen::Matrix<double, 2, 3> jac;
    jac << camera.fx / pv.z(), 0, -camera.fx * txc / Square(pv.z()),
           0, camera.fy / pv.z(), -camera.fy * tyc / Square(pv.z());
    const Eigen::Matrix2d cov = jac * rf * sigma * rf.transpose() * jac.transpose();
    Splat2D g;
    g.sxx = cov(0, 0);
    g.sxy = cov(0, 1);
    g.syy = cov(1, 1);
    g.u = camera.fx * pv.x() / pv.z() + camera.cx;
    g.v = camera.fy * pv.y() / pv.z() + camera.cy;
    g.opacity = 0.8;
    g.rgb = rgb;
    const Expected e = ClosedForm(g, camera.width, camera.height, Vec3f(1, 1, 1));
    drawn += e.blended > 0;
    EXPECT_LE(MaxError(out, e), RotatedTolerance(g, camera, pv.z(), p.norm() + tf.norm()))
        << "trial " << trial;
  }
  EXPECT_GT(drawn, 12);
}

// (b) No Gaussians: background everywhere, alpha 0, depth 0, exactly.
TEST(RenderReference, EmptySceneIsBackground) {
  const GaussianCloud cloud(0, 3);
  RenderOptions options;
  options.background = Vec3f(0.25f, 0.5f, 0.75f);
  options.depth = true;
  const RenderOutput out = RenderReference(cloud, MakeCamera(33, 17, 40, 40, 16.5, 8.5), options);
  ASSERT_EQ(out.rgb.size(), 33u * 17 * 3);
  ASSERT_EQ(out.alpha.size(), 33u * 17);
  ASSERT_EQ(out.depth.size(), 33u * 17);
  for (size_t k = 0; k < out.alpha.size(); ++k) {
    for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(out.rgb[3 * k + ch], options.background[ch]);
    ASSERT_EQ(out.alpha[k], 0.0f);
    ASSERT_EQ(out.depth[k], 0.0f);
  }
  // A zero-sized image is not an error for the reference: empty buffers.
  const RenderOutput none = RenderReference(cloud, MakeCamera(0, 0, 40, 40, 0, 0), options);
  EXPECT_TRUE(none.rgb.empty() && none.alpha.empty() && none.depth.empty());
}

// (b) Big opaque Gaussians that would cover the whole image, all culled: behind the camera, at
// the camera, exactly at the near limit z = 0.2 (culled by z ≤ 0.2), far off-screen (empty tile
// rectangle), and far off-axis just past the near plane (u ≈ 4e32 px: the rectangle arithmetic
// must not overflow). A control at z = 0.21 shows the same Gaussian does paint when not culled.
TEST(RenderReference, CulledGaussiansLeaveBackground) {
  const Camera camera = MakeCamera(40, 30, 50, 50, 20, 15);
  const std::vector<Vec3f> culled = {{0, 0, -1}, {0, 0, 0}, {0, 0, 0.2f}, {50, 0, 2}, {1e30f, 0, 0.25f}};
  GaussianCloud cloud(static_cast<int>(culled.size()), 0);
  for (int i = 0; i < cloud.size(); ++i) SetGaussian(cloud, i, culled[i], Vec3f::Constant(0.1f), 1.0f, {0, 0, 0});
  RenderOptions options;
  options.background = Vec3f(0.1f, 0.2f, 0.3f);
  options.depth = true;
  const RenderOutput out = RenderReference(cloud, camera, options);
  for (size_t k = 0; k < out.alpha.size(); ++k) {
    for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(out.rgb[3 * k + ch], options.background[ch]);
    ASSERT_EQ(out.alpha[k], 0.0f);
    ASSERT_EQ(out.depth[k], 0.0f);
  }

  GaussianCloud control(1, 0);
  SetGaussian(control, 0, {0, 0, 0.21f}, Vec3f::Constant(0.1f), 1.0f, {0, 0, 0});
  const RenderOutput painted = RenderReference(control, camera, options);
  EXPECT_GT(painted.alpha[15 * 40 + 20], 0.9f);
}

// A random scene: anisotropic rotated Gaussians, SH degree 3, a rotated camera.
GaussianCloud RandomScene(int n, SplitMix64& rng) {
  GaussianCloud cloud(n, 3);
  for (int i = 0; i < n; ++i) {
    cloud.SetPosition(i, Vec3f(static_cast<float>(rng.Uniform(-0.6, 0.6)),
                               static_cast<float>(rng.Uniform(-0.6, 0.6)),
                               static_cast<float>(rng.Uniform(-0.6, 0.6))));
    cloud.SetScale(i, Vec3f(static_cast<float>(rng.Uniform(0.005, 0.1)),
                            static_cast<float>(rng.Uniform(0.005, 0.1)),
                            static_cast<float>(rng.Uniform(0.005, 0.1))));
    cloud.SetRotation(i, Eigen::Vector4f(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                                         static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal())));
    cloud.opacities[i] = static_cast<float>(rng.Uniform(0.05, 1.0));
    for (int k = 0; k < 3 * cloud.sh_coefficients(); ++k) {
      cloud.sh_of(i)[k] = static_cast<float>((k < 3 ? 1.0 : 0.3) * rng.Normal());
    }
  }
  return cloud;
}

Camera RotatedCamera(int width, int height) {
  Camera camera = MakeCamera(width, height, 1.1 * width, 1.1 * width, 0.5 * width, 0.5 * height);
  const Mat3d r = Eigen::AngleAxisd(0.4, Vec3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Vec3d centre = r.transpose() * Vec3d(0, 0, -2.5);  // looks at the origin from 2.5 away
  camera.camera_from_world.topLeftCorner<3, 3>() = r;
  camera.camera_from_world.topRightCorner<3, 1>() = -r * centre;
  return camera;
}

// (c) The output depends on the set of Gaussians, not their order, when depths are distinct:
// each tile's list is sorted by depth, and per-Gaussian work is independent of position.
TEST(RenderReference, PermutingInputIsBitIdentical) {
  SplitMix64 rng(11);
  const int n = 300;
  const GaussianCloud cloud = RandomScene(n, rng);
  const Camera camera = RotatedCamera(61, 47);
  std::vector<float> depths;
  for (int i = 0; i < n; ++i) {
    const Vec3d p(cloud.positions[3 * i], cloud.positions[3 * i + 1], cloud.positions[3 * i + 2]);
    depths.push_back(static_cast<float>((camera.rotation() * p + camera.translation()).z()));
  }
  std::sort(depths.begin(), depths.end());
  ASSERT_EQ(std::adjacent_find(depths.begin(), depths.end()), depths.end()) << "depth tie";

  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.NextU64() % (i + 1)]);
  GaussianCloud shuffled(n, 3);
  const int k3 = 3 * cloud.sh_coefficients();
  for (int i = 0; i < n; ++i) {
    const int j = perm[i];
    std::copy_n(&cloud.positions[3 * j], 3, &shuffled.positions[3 * i]);
    std::copy_n(&cloud.scales[3 * j], 3, &shuffled.scales[3 * i]);
    std::copy_n(&cloud.rotations[4 * j], 4, &shuffled.rotations[4 * i]);
    shuffled.opacities[i] = cloud.opacities[j];
    std::copy_n(cloud.sh_of(j), k3, shuffled.sh_of(i));
  }
  for (const bool antialiased : {false, true}) {
    RenderOptions options;
    options.antialiased = antialiased;
    options.depth = true;
    const RenderOutput a = RenderReference(cloud, camera, options);
    const RenderOutput b = RenderReference(shuffled, camera, options);
    // Not a vacuous comparison: most of the image is covered.
    EXPECT_GT(std::count_if(a.alpha.begin(), a.alpha.end(), [](float x) { return x > 0.5f; }),
              static_cast<long>(a.alpha.size() / 3));
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.alpha.data(), b.alpha.data(), a.alpha.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
  }
}

// Equal depths: the stable sort keeps input order, so lower indices are in front. 40 coincident
// Gaussians with α = 0.05 at the centre pixel (T stays ≥ 0.95^40 = 0.13, all blended), each a
// different colour: C = Σ_k c_k·α·(1 − α)^k in index order (long enough that an unstable sort
// would reorder the ties).
TEST(RenderReference, EqualDepthsBlendInIndexOrder) {
  const Camera camera = MakeCamera(32, 32, 100, 100, 16.5, 16.5);  // pixel (16, 16) at the centre
  const int n = 40;
  GaussianCloud cloud(n, 0);
  std::vector<Vec3d> colour(n);
  for (int k = 0; k < n; ++k) {
    colour[k] = Vec3d(k / 39.0, 1.0 - k / 39.0, (k % 7) / 6.0);
    SetGaussian(cloud, k, {0, 0, 2}, Vec3f::Constant(0.05f), 0.05f, colour[k]);
  }
  RenderOptions options;
  options.background = Vec3f(0, 0, 0);
  const RenderOutput out = RenderReference(cloud, camera, options);
  Vec3d expected = Vec3d::Zero();
  for (int k = 0; k < n; ++k) expected += colour[k] * 0.05 * std::pow(0.95, k);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(Pixel(out, 16, 16, ch), expected[ch], kTol) << ch;
  EXPECT_NEAR(out.alpha[16 * 32 + 16], 1 - std::pow(0.95, n), kTol);
}

// The 0.1 floor inside the eigenvalue square root: for an isotropic splat λ1 = σ² + √0.1, not σ².
// With σ² = 15.867 (f·s/z = 3.9455), 3·sqrt(λ1) = 12.07 → radius 13, while 3σ = 11.95 would give
// 12. With uc = 28.1, uc − 13 = 15.1 puts the rectangle's left edge in tile 0, so column 15
// (13.1 px from the centre, α = 0.0045 ≥ 1/255) is drawn; with radius 12 it would be cut.
TEST(RenderReference, RadiusUsesTheEigenvalueFloor) {
  const double f = 100, s = 0.078910, z = 2;
  const Camera camera = MakeCamera(48, 32, f, f, 28.6, 16.5);
  GaussianCloud cloud(1, 0);
  const Vec3d rgb(0.1, 0.2, 0.3);
  SetGaussian(cloud, 0, {0, 0, static_cast<float>(z)}, Vec3f::Constant(static_cast<float>(s)), 1.0f, rgb);
  const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});
  Splat2D g;
  g.sxx = g.syy = Square(f * static_cast<float>(s) / z);
  g.u = static_cast<float>(28.6);
  g.v = 16.5;
  g.opacity = 1.0;
  g.rgb = rgb;
  const Expected e = ClosedForm(g, 48, 32, Vec3f(1, 1, 1));
  EXPECT_LE(MaxError(out, e), kTol);
  EXPECT_GT(out.alpha[16 * 48 + 15], 0.004f);
  EXPECT_LT(3 * std::sqrt(g.sxx + 0.3), 12.0);  // the case needs the floor to reach 13
}

// (d) Two opaque Gaussians on the axis, the far one listed first. At the centre pixel the near
// one has α = min(0.99, 1·e^0) = 0.99 and T1 = 1 − 0.99f = 0.00999999046 (float). The far one
// would take T to T1·(1 − 0.99f) = 9.99998e-5 < 1e-4f: in float arithmetic the second
// α = 0.99 Gaussian is therefore already *not* blended. Off-centre (α ≈ 0.5) both blend, near
// over far.
TEST(RenderReference, NearerOpaqueGaussianDominates) {
  EXPECT_LT((1.0f - 0.99f) * (1.0f - 0.99f), 1e-4f);  // the float fact the centre relies on
  const Camera camera = MakeCamera(32, 32, 100, 100, 16.5, 16.5);
  GaussianCloud cloud(2, 0);
  const Vec3d red(0.9, 0.1, 0.1), blue(0.1, 0.1, 0.9);
  SetGaussian(cloud, 0, {0, 0, 4}, Vec3f::Constant(0.1f), 1.0f, blue);   // far, f·s/z = 2.5
  SetGaussian(cloud, 1, {0, 0, 2}, Vec3f::Constant(0.05f), 1.0f, red);   // near, f·s/z = 2.5
  const RenderOptions options;  // white background
  const RenderOutput out = RenderReference(cloud, camera, options);

  const double t1 = 1.0f - 0.99f;
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(Pixel(out, 16, 16, ch), red[ch] * 0.99 + t1, kTol);
  EXPECT_NEAR(out.alpha[16 * 32 + 16], 1 - t1, kTol);

  // Three pixels right of the centre: both have α = exp(−0.5·9/6.55) ≈ 0.503.
  const double alpha = std::exp(-0.5 * 9 / (6.25 + 0.3));
  for (int ch = 0; ch < 3; ++ch) {
    const double expected = red[ch] * alpha + blue[ch] * alpha * (1 - alpha) + Square(1 - alpha);
    EXPECT_NEAR(Pixel(out, 19, 16, ch), expected, kTol);
  }
  // Nearer dominates everywhere anything is drawn.
  for (int k = 0; k < 32 * 32; ++k) {
    if (out.alpha[k] > 0) {
      EXPECT_GT(out.rgb[3 * k], out.rgb[3 * k + 2]) << k;
    }
  }
}

// (d) The exact T sequence of the 1e-4 stop, at the centre pixel (power = 0, α = min(0.99, o)):
//   G0 α 0.99 → T 0.01;  G1..G6 α 0.5 → T 0.01·2^−6 = 1.5625e-4;
//   G7 α 0.5 would give 7.8e-5 < 1e-4 → not blended, and the pixel stops: G8, G9 (α 0.5) and
//   G10 (α 0.02, which alone would keep T at 1.53e-4 ≥ 1e-4) are not blended either.
// The Gaussians are given far-to-near in index order, so the sort is also exercised.
TEST(RenderReference, EarlyTerminationStopsBeforeTheGaussianThatWouldEndBelow1e4) {
  const Camera camera = MakeCamera(32, 32, 100, 100, 16.5, 16.5);
  const int n = 11;
  GaussianCloud cloud(n, 0);
  std::vector<double> depth(n), opacity(n);
  std::vector<Vec3d> colour(n);
  for (int k = 0; k < n; ++k) {
    depth[k] = 2.0 + 0.25 * k;
    opacity[k] = k == 0 ? 1.0 : (k == 10 ? 0.02 : 0.5);
    colour[k] = Vec3d(0.1 * (k % 5), 0.05 * k, 1.0 - 0.08 * k);
    const int index = n - 1 - k;  // far first
    SetGaussian(cloud, index, {0, 0, static_cast<float>(depth[k])},
                Vec3f::Constant(static_cast<float>(0.025 * depth[k])), static_cast<float>(opacity[k]),
                colour[k]);
  }
  RenderOptions options;
  options.background = Vec3f(0.3f, 0.6f, 0.9f);
  options.depth = true;
  const RenderOutput out = RenderReference(cloud, camera, options);

  double t = 1;
  Vec3d c = Vec3d::Zero();
  double d = 0;
  for (int k = 0; k <= 6; ++k) {  // G0..G6 blended, by hand
    const double alpha = std::min(0.99, opacity[k]);
    c += colour[k] * alpha * t;
    d += depth[k] * alpha * t;
    t *= 1 - alpha;
  }
  EXPECT_NEAR(t, 0.01 / 64, 1e-12);
  EXPECT_LT(t * 0.5, 1e-4 * 0.8);     // G7 is far below the limit: no rounding question
  EXPECT_GT(t * 0.98, 1e-4 * 1.2);    // G10 alone would have been far above it
  const int pix = 16 * 32 + 16;
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(out.rgb[3 * pix + ch], c[ch] + t * options.background[ch], kTol);
  EXPECT_NEAR(out.alpha[pix], 1 - t, kTol);
  // depth ≤ 3.5: 1e-6 relative.
  EXPECT_NEAR(out.depth[pix], d, 4e-6);
}

// Direction d = (0.5, 1, 1)/1.5 = (1/3, 2/3, 2/3) from the camera centre (0, 0, −1) (camera
// translated by t = (0, 0, 1), so this also checks position() = −Rᵀt is the one used). The
// real SH basis with the 3DGS signs, every product worked out by hand for this d.
const double kBasis[16] = {
    kC0,
    -kC1 * (2.0 / 3),       // −C1·y
    kC1 * (2.0 / 3),        // +C1·z
    -kC1 * (1.0 / 3),       // −C1·x
    kC2[0] * (2.0 / 9),     // xy
    kC2[1] * (4.0 / 9),     // yz
    kC2[2] * (1.0 / 3),     // 2zz − xx − yy = (8 − 1 − 4)/9
    kC2[3] * (2.0 / 9),     // xz
    kC2[4] * (-1.0 / 3),    // xx − yy = (1 − 4)/9
    kC3[0] * (-2.0 / 27),   // y(3xx − yy) = (2/3)(3 − 4)/9
    kC3[1] * (4.0 / 27),    // xyz
    kC3[2] * (22.0 / 27),   // y(4zz − xx − yy) = (2/3)(16 − 1 − 4)/9
    kC3[3] * (-14.0 / 27),  // z(2zz − 3xx − 3yy) = (2/3)(8 − 3 − 12)/9
    kC3[4] * (11.0 / 27),   // x(4zz − xx − yy) = (1/3)(11/9)
    kC3[5] * (-6.0 / 27),   // z(xx − yy) = (2/3)(−3/9)
    kC3[6] * (-11.0 / 27),  // x(xx − 3yy) = (1/3)(1 − 12)/9
};
// Per-channel coefficients: red has a large DC (colour > 1, not clamped above), blue a very
// negative DC (c + 0.5 < 0 at every degree, clamped to 0).
const double kShCoef[3][16] = {
    {5.0, 0.5, -0.4, 0.3, 0.2, -0.1, 0.3, -0.2, 0.1, 0.15, -0.25, 0.05, 0.2, -0.1, 0.3, -0.05},
    {0.2, -0.3, 0.6, 0.1, -0.2, 0.4, -0.1, 0.25, -0.3, 0.1, 0.2, -0.15, 0.05, 0.3, -0.2, 0.1},
    {-4.0, 0.1, 0.2, -0.1, 0.05, 0.1, -0.05, 0.1, 0.2, -0.1, 0.05, 0.1, -0.2, 0.05, 0.1, 0.05}};

double HandShColour(int degree, int ch, bool clamp = true) {
  double c = 0;
  for (int k = 0; k < ShCoefficients(degree); ++k) c += kBasis[k] * kShCoef[ch][k];
  return clamp ? std::max(c + 0.5, 0.0) : c + 0.5;
}

// A cloud of the given degree: Gaussian 0 behind the camera (culled; its coefficients must not
// be read for Gaussian 1), Gaussian 1 at world (0.5, 1, 0) = view (0.5, 1, 1), which projects to
// u = 20·0.5 + 8.5 = 18.5, v = 20·1 + 8.5 = 28.5: the centre of pixel (18, 28), where power = 0
// and α = min(0.99, 1) = 0.99.
GaussianCloud ShCloud(int degree) {
  GaussianCloud cloud(2, degree);
  for (int i = 0; i < 2; ++i) {
    cloud.SetScale(i, Vec3f::Constant(0.02f));
    cloud.SetRotation(i, Eigen::Vector4f(1, 0, 0, 0));
    cloud.opacities[i] = 1.0f;
  }
  cloud.SetPosition(0, {0, 0, -3});
  cloud.SetPosition(1, {0.5f, 1.0f, 0.0f});
  for (int k = 0; k < cloud.sh_coefficients(); ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      cloud.sh_of(0)[3 * k + ch] = 100.0f;
      cloud.sh_of(1)[3 * k + ch] = static_cast<float>(kShCoef[ch][k]);
    }
  }
  return cloud;
}

Camera ShCamera() {
  Camera camera = MakeCamera(40, 40, 20, 20, 8.5, 8.5);
  camera.camera_from_world(2, 3) = 1.0;  // camera centre at world (0, 0, −1)
  return camera;
}

// (e) Colour = max(Σ basis·coef + 0.5, 0) for degrees 0–3; background black, so the centre
// pixel is 0.99·rgb. Tolerance: 16 float products and sums of magnitude ≤ 1.5 plus the rounded
// direction: ≤ 2e-6 on values up to 2 (measured ≤ 3.6e-7).
TEST(RenderReference, ShColourMatchesHandComputedBasis) {
  const GaussianCloud cloud = ShCloud(3);
  const Camera camera = ShCamera();
  for (int degree = 0; degree <= 3; ++degree) {
    RenderOptions options;
    options.background = Vec3f(0, 0, 0);
    options.sh_degree = degree;
    const RenderOutput out = RenderReference(cloud, camera, options);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(Pixel(out, 18, 28, ch), 0.99 * HandShColour(degree, ch), 2e-6)
          << "degree " << degree << " channel " << ch;
    }
    EXPECT_GT(HandShColour(degree, 0), 1.2);             // no upper clamp
    EXPECT_LT(HandShColour(degree, 2, false), -0.3);     // lower clamp exercised
    EXPECT_EQ(Pixel(out, 18, 28, 2), 0.0f);
  }
  // The degree-3 terms matter: degrees 2 and 3 differ by more than the tolerance.
  EXPECT_GT(std::abs(HandShColour(3, 0) - HandShColour(2, 0)), 0.05);
  EXPECT_GT(std::abs(HandShColour(2, 1) - HandShColour(1, 1)), 0.05);
}

// options.sh_degree: −1 = the cloud's degree; larger than the cloud's is capped; and a
// lower-degree cloud is read with its own stride.
TEST(RenderReference, ShDegreeOptionIsCappedByTheCloudDegree) {
  const Camera camera = ShCamera();
  RenderOptions options;
  options.background = Vec3f(0, 0, 0);
  for (const int cloud_degree : {1, 2, 3}) {
    const GaussianCloud cloud = ShCloud(cloud_degree);
    for (const int requested : {-1, 3, 7}) {
      options.sh_degree = requested;
      const RenderOutput out = RenderReference(cloud, camera, options);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(Pixel(out, 18, 28, ch), 0.99 * HandShColour(cloud_degree, ch), 2e-6)
            << "cloud degree " << cloud_degree << " requested " << requested;
      }
    }
  }
}

// (f) gsplat antialiasing: opacity × ρ, ρ = sqrt(max(0.005², det Σ2D / det(Σ2D + 0.3 I))).
// On the axis, Σ2D = diag(vx, vy) with vx = (f·sx/z)² = 6.25, vy = (f·sy/z)² = 1, so
// ρ = sqrt(6.25·1 / (6.55·1.3)) = 0.8567373…; the peak α is 0.8·ρ = 0.6853899… and every pixel
// follows the closed form with opacity o·ρ (conic and radius unchanged).
TEST(RenderReference, AntialiasedScalesOpacityByCompensation) {
  const Camera camera = MakeCamera(64, 64, 100, 100, 32.5, 32.5);
  GaussianCloud cloud(1, 0);
  const Vec3d rgb(0.1, 0.7, 0.4);
  SetGaussian(cloud, 0, {0, 0, 2}, Vec3f(0.05f, 0.02f, 0.3f), 0.8f, rgb);
  RenderOptions options;
  options.antialiased = true;
  const RenderOutput out = RenderReference(cloud, camera, options);
  const double rho = std::sqrt(6.25 * 1.0 / (6.55 * 1.3));
  EXPECT_NEAR(rho, 0.8567373, 1e-7);
  EXPECT_NEAR(out.alpha[32 * 64 + 32], 0.8 * rho, kTol);

  Splat2D g;
  g.sxx = 6.25;
  g.syy = 1.0;
  g.u = g.v = 32.5;
  g.opacity = 0.8 * rho;
  g.rgb = rgb;
  EXPECT_LE(MaxError(out, ClosedForm(g, 64, 64, options.background)), kTol);

  options.antialiased = false;  // classic: the peak is o itself
  EXPECT_NEAR(RenderReference(cloud, camera, options).alpha[32 * 64 + 32], 0.8, kTol);
}

// (f) The compensation floor: a tiny Gaussian (vx = vy = (100·1e-4/2)² = 2.5e-5) has
// det Σ / det(Σ + 0.3 I) = 6.9e-9 < 0.005², so ρ = 0.005 and the peak α = 0.005 ≥ 1/255: only
// the centre pixel is drawn (its neighbours, 1 px away, get 0.005·e^−1.67 = 0.00094 < 1/255).
TEST(RenderReference, AntialiasedCompensationIsFloored) {
  const Camera camera = MakeCamera(16, 16, 100, 100, 8.5, 8.5);
  GaussianCloud cloud(1, 0);
  SetGaussian(cloud, 0, {0, 0, 2}, Vec3f::Constant(1e-4f), 1.0f, {0, 0, 0});
  RenderOptions options;
  options.antialiased = true;
  const RenderOutput out = RenderReference(cloud, camera, options);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const double expected = (x == 8 && y == 8) ? 0.005 : 0.0;
      EXPECT_NEAR(out.alpha[y * 16 + x], expected, kTol) << x << "," << y;
      EXPECT_NEAR(Pixel(out, x, y, 1), 1 - expected, kTol);
    }
  }
}

// (g) Depth = Σ z·α·T; for one Gaussian, z·α. Bound: 1e-6 relative to z = 2.5.
TEST(RenderReference, DepthIsAccumulatedZAlphaT) {
  const double z = 2.5, s = 0.1;
  const Camera camera = MakeCamera(48, 40, 90, 90, 23.3, 19.1);
  GaussianCloud cloud(1, 0);
  SetGaussian(cloud, 0, {0, 0, static_cast<float>(z)}, Vec3f::Constant(static_cast<float>(s)), 0.95f,
              {0.5, 0.5, 0.5});
  RenderOptions options;
  options.depth = true;
  const RenderOutput out = RenderReference(cloud, camera, options);
  Splat2D g;
  g.sxx = g.syy = Square(90 * s / z);
  g.u = static_cast<float>(23.3);
  g.v = static_cast<float>(19.1);
  g.opacity = 0.95;
  g.rgb = Vec3d::Constant(0.5);
  const Expected e = ClosedForm(g, 48, 40, options.background);
  ASSERT_EQ(out.depth.size(), 48u * 40);
  double err = 0;
  for (size_t k = 0; k < out.depth.size(); ++k) err = std::max(err, std::abs(out.depth[k] - z * e.blended_alpha[k]));
  EXPECT_LE(err, 2.5e-6);
  EXPECT_GT(e.blended, 300);
}

// (h) A 37×23 image (odd, non-square, partial tiles on both axes, gx = 3, gy = 2), fx ≠ fy,
// principal point near the bottom-right corner so the splat is cut by both image edges.
TEST(RenderReference, OddImageWithPartlyOffscreenGaussianMatchesClosedForm) {
  const Camera camera = MakeCamera(37, 23, 30, 24, 34.3, 20.6);
  GaussianCloud cloud(1, 1);
  const Vec3d rgb(0.9, 0.2, 0.5);
  SetGaussian(cloud, 0, {0, 0, 1}, Vec3f::Constant(0.2f), 0.85f, rgb,
              Eigen::Vector4f(0.3f, -0.5f, 0.2f, 0.7f));  // isotropic: any rotation
  const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});
  Splat2D g;
  g.sxx = Square(30 * 0.2f / 1.0);
  g.syy = Square(24 * 0.2f / 1.0);
  g.u = static_cast<float>(34.3);
  g.v = static_cast<float>(20.6);
  g.opacity = 0.85;
  g.rgb = rgb;  // degree 1 with zero higher coefficients: DC only
  const Expected e = ClosedForm(g, 37, 23, Vec3f(1, 1, 1));
  EXPECT_GT(e.blended, 200);
  EXPECT_LE(MaxError(out, e), kTol);
}

// (h) Off-axis, W = I, isotropic Σ = s²I: Σ2D = s²·J Jᵀ with J = [[fx/z, 0, −fx·qx/z],
// [0, fy/z, −fy·qy/z]], i.e. Σ2D = (s/z)²·[[fx²(1 + qx²), fx·fy·qx·qy], [fx·fy·qx·qy,
// fy²(1 + qy²)]], where q = clamp(t/z, ±1.3·tan_half_fov) is used in J only (the centre
// u = fx·x/z + cx is not clamped). On this 37×23 camera limx = 1.3·37/60 = 0.80167 and limy = 1.3·23/60 = 0.49833:
//   (1.5, 0):   x clamped, centre u = 63.5, 26 px right of the image, only its tail shows;
//   (−0.6875, 0): not clamped, centre u = −2.125 left of the image (uc − r < 0: truncated to 0);
//   (0, 0.875): y clamped, centre v = 37.75 below the image;
//   (1, −0.75): both clamped (b ≠ 0), centre (48.5, −11) off the top-right corner.
// (Dyadic positions, so that u and v are exact in float as in double.)
// With the clamp removed, the first would get 1 + 2.25 instead of 1 + 0.643 (and so on).
TEST(RenderReference, OffAxisGaussianUsesClampedJacobian) {
  const Camera camera = MakeCamera(37, 23, 30, 30, 18.5, 11.5);
  const double limx = 1.3f * static_cast<float>(camera.tan_half_fov_x());
  const double limy = 1.3f * static_cast<float>(camera.tan_half_fov_y());
  struct Case { float x, y; double s; bool clamped; };
  for (const Case& k : {Case{1.5f, 0, 0.5, true}, Case{-0.6875f, 0, 0.1, false},
                        Case{0, 0.875f, 0.3, true}, Case{1.0f, -0.75f, 0.5, true}}) {
    GaussianCloud cloud(1, 0);
    const Vec3d rgb(0.3, 0.3, 0.9);
    SetGaussian(cloud, 0, {k.x, k.y, 1}, Vec3f::Constant(static_cast<float>(k.s)), 0.9f, rgb);
    const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});
    const double qx = std::clamp(static_cast<double>(k.x), -limx, limx);
    const double qy = std::clamp(static_cast<double>(k.y), -limy, limy);
    EXPECT_EQ(qx != k.x || qy != k.y, k.clamped);
    Splat2D g;
    const double s2 = Square(static_cast<float>(k.s));
    g.sxx = s2 * 900 * (1 + qx * qx);
    g.sxy = s2 * 900 * qx * qy;
    g.syy = s2 * 900 * (1 + qy * qy);
    g.u = 30.0 * k.x + 18.5;
    g.v = 30.0 * k.y + 11.5;
    g.opacity = 0.9;
    g.rgb = rgb;
    const Expected e = ClosedForm(g, 37, 23, Vec3f(1, 1, 1));
    EXPECT_GT(e.blended, 20) << k.x << "," << k.y;
    EXPECT_LE(MaxError(out, e), kTol) << k.x << "," << k.y;
  }
}

// (h) Images smaller than one tile, including a single pixel.
TEST(RenderReference, ImagesSmallerThanATile) {
  for (const auto& [w, h] : {std::pair{5, 3}, std::pair{1, 1}, std::pair{16, 1}, std::pair{1, 17}}) {
    const Camera camera = MakeCamera(w, h, 20, 20, 0.5 * w + 0.13, 0.5 * h - 0.21);
    GaussianCloud cloud(1, 0);
    const Vec3d rgb(0.6, 0.4, 0.2);
    SetGaussian(cloud, 0, {0, 0, 2}, Vec3f::Constant(0.15f), 0.75f, rgb);
    const RenderOutput out = RenderReference(cloud, camera, RenderOptions{});
    Splat2D g;
    g.sxx = g.syy = Square(20 * 0.15f / 2.0);
    g.u = static_cast<float>(camera.cx);
    g.v = static_cast<float>(camera.cy);
    g.opacity = 0.75;
    g.rgb = rgb;
    const Expected e = ClosedForm(g, w, h, Vec3f(1, 1, 1));
    EXPECT_GT(e.blended, 0);
    EXPECT_LE(MaxError(out, e), kTol) << w << "x" << h;
  }
}

}  // namespace
}  // namespace gaia
