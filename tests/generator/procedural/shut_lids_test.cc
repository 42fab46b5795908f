// Shut lids (core/generator/procedural/shut_lids.h) on the avatar's own Gaussians. Along rays from
// the front (orthographic) through each eye's iris region, the light the skin Gaussians in front
// of the eye let through is the transmittance T = Π (1 − α_i), α_i = o_i·exp(−½ dᵀ Σ⁻¹ d) with Σ
// the xy block of the Gaussian's covariance (its footprint along the ray) and d the ray's offset
// from its centre. Shut (eyelids 1), the lid hides the eye: T ≤ 10 % on every ray and ≤ 1 % on
// average for each identity. Measured (2026-12-25, generator v6, seeds 100, 107, 111, 112): worst
// 0.65, 0.16, 0.31, 4.6 %, mean ≤ 0.44 %; generator v5's shut lids (the folded skin edge-on, gaps
// between its rows) let through 97–99.5 % at worst and 49–63 % on average. Open, the eye is seen
// (mean T 0.74–0.86 > 0.5): the control that the rays go through the eye.
//
// Shut, the lid is also lit as one surface facing out: the colour seen from the front (the
// Gaussians alpha-composited along the same rays, each one's SH at the view direction), over the
// lid skin 1–3.5 mm above the shaped eye's centre (above the lash line, 1.5 mm below it at the
// middle and rising with the eye's tilt), is nowhere darker than 0.8 × that eye's median.
// Measured (2026-12-25, seeds 100, 107, 111, 112): darkest 0.94–0.98 of the median. Before the
// shut lid took its triangle's outer normal for its light, the triangles that lie folded over in
// the open lid were lit from inside the eye and drew a dark arc over the iris: 0.64–0.87 of the
// median, 7 of the 8 eyes below 0.8.
#include <algorithm>
#include <cmath>

#include "core/head/procedural_head.h"
#include "core/render/sh.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

Vec3f PositionOf(const GaussianCloud& cloud, int g) {
  return Vec3f(cloud.positions[3 * g], cloud.positions[3 * g + 1], cloud.positions[3 * g + 2]);
}

// The skin Gaussians (not the eyeballs') in front of `eye` and within 1.5 cm of it across.
std::vector<int> InFrontOf(const GaussianCloud& cloud, const std::vector<bool>& skin, const Vec3f& eye) {
  std::vector<int> out;
  for (int g = 0; g < cloud.size(); ++g) {
    const Vec3f p = PositionOf(cloud, g);
    if (skin[g] && p.z() > eye.z() && (p - eye).head<2>().norm() < 0.015f) out.push_back(g);
  }
  return out;
}

// Transmittance of the Gaussians `near` at (x, y).
double Transmittance(const GaussianCloud& cloud, const std::vector<int>& near, float x, float y) {
  double t = 1.0;
  for (int g : near) {
    const Vec3f p = PositionOf(cloud, g);
    if (std::abs(p.x() - x) > 0.01f || std::abs(p.y() - y) > 0.01f) continue;
    const float* q = cloud.rotations.data() + 4 * g;
    const Mat3f r = Eigen::Quaternionf(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    const Vec3f s(cloud.scales[3 * g], cloud.scales[3 * g + 1], cloud.scales[3 * g + 2]);
    const Mat3f cov = r * s.cwiseAbs2().asDiagonal() * r.transpose();
    const Eigen::Matrix2d footprint = cov.topLeftCorner<2, 2>().cast<double>();
    const Eigen::Vector2d d(x - p.x(), y - p.y());
    const double alpha = cloud.opacities[g] * std::exp(-0.5 * d.dot(footprint.inverse() * d));
    t *= 1.0 - std::min(alpha, 0.99);
  }
  return t;
}

// Colour seen from the front (+z) at (x, y): the Gaussians `near`, front to back.
Vec3f FrontColour(const GaussianCloud& cloud, std::vector<int> near, float x, float y) {
  std::sort(near.begin(), near.end(), [&](int a, int b) { return PositionOf(cloud, a).z() > PositionOf(cloud, b).z(); });
  Vec3f colour = Vec3f::Zero();
  double t = 1.0;
  for (int g : near) {
    const Vec3f p = PositionOf(cloud, g);
    if (std::abs(p.x() - x) > 0.01f || std::abs(p.y() - y) > 0.01f) continue;
    const double alpha = std::min(1.0 - Transmittance(cloud, {g}, x, y), 0.99);
    colour += static_cast<float>(alpha * t) * ShColor(cloud.sh_of(g), cloud.sh_degree, Vec3f(0, 0, -1)).cwiseMax(0.0f);
    t *= 1.0 - alpha;
  }
  return colour;
}

// Every Gaussian but the eyeballs'.
std::vector<bool> SkinMask(const TestPipeline& p) {
  const std::vector<TexelPart>& part = p.generator->regions().part;
  std::vector<bool> skin(part.size());
  for (size_t g = 0; g < part.size(); ++g) {
    skin[g] = part[g] != TexelPart::kLeftEyeball && part[g] != TexelPart::kRightEyeball;
  }
  return skin;
}

struct EyeLight {
  double worst = 0, mean = 0;
};

// Over a grid 8 mm wide and 5 mm high about each eye centre (the iris and the sclera beside it).
EyeLight LightThroughTheLids(const TestPipeline& p, float closure) {
  const std::vector<bool> skin = SkinMask(p);
  FlameParams frame;
  frame.eyelids = {closure, closure};
  auto avatar = p.NewAvatar();
  const GaussianCloud& cloud = avatar->Animate(frame);
  EXPECT_EQ(cloud.size(), static_cast<int>(skin.size()));
  EyeLight light;
  int n = 0;
  for (const Vec3f& eye : p.generator->anchors().eye) {
    const std::vector<int> near = InFrontOf(cloud, skin, eye);
    for (float dx = -0.004f; dx <= 0.004f; dx += 0.0005f) {
      for (float dy = -0.0025f; dy <= 0.0025f; dy += 0.0005f) {
        const double t = Transmittance(cloud, near, eye.x() + dx, eye.y() + dy);
        light.worst = std::max(light.worst, t);
        light.mean += t;
        ++n;
      }
    }
  }
  light.mean /= n;
  return light;
}

TEST(ShutLids, HideTheEyeWhenShut) {
  for (uint64_t seed : {100, 107, 111, 112}) {
    const TestPipeline p = MakePipeline(ProceduralHeadShared(), 256, seed, 2, {});
    ASSERT_EQ(p.rig->size(), p.rig->map_bindings->size());
    const EyeLight shut = LightThroughTheLids(p, 1.0f), open = LightThroughTheLids(p, 0.0f);
    std::printf("seed %d: shut worst %.5f mean %.5f; open mean %.3f\n", static_cast<int>(seed), shut.worst, shut.mean,
                open.mean);
    EXPECT_LE(shut.worst, 0.1) << seed;
    EXPECT_LE(shut.mean, 0.01) << seed;
    EXPECT_GT(open.mean, 0.5) << seed;
  }
}

TEST(ShutLids, LitAsOneSurfaceWhenShut) {
  for (uint64_t seed : {100, 107, 111, 112}) {
    const TestPipeline p = MakePipeline(ProceduralHeadShared(), 256, seed, 2, {});
    const std::vector<TexelPart>& part = p.generator->regions().part;
    const std::vector<bool> skin = SkinMask(p);
    FlameParams frame;
    frame.eyelids = {1.0f, 1.0f};
    auto avatar = p.NewAvatar();
    const GaussianCloud& cloud = avatar->Animate(frame);
    for (TexelPart eyeball : {TexelPart::kLeftEyeball, TexelPart::kRightEyeball}) {
      // The shaped eye's centre: its eyeball Gaussians' mean (the drawn β moves the eyes).
      Vec3f eye = Vec3f::Zero();
      int n = 0;
      for (size_t g = 0; g < part.size(); ++g) {
        if (part[g] == eyeball) eye += PositionOf(cloud, static_cast<int>(g)), ++n;
      }
      ASSERT_GT(n, 0);
      eye /= static_cast<float>(n);
      const std::vector<int> near = InFrontOf(cloud, skin, eye);
      std::vector<float> luminance;
      for (float dx = -0.004f; dx <= 0.004f; dx += 0.0005f) {
        for (float dy = 0.001f; dy <= 0.0035f; dy += 0.0005f) {
          luminance.push_back(FrontColour(cloud, near, eye.x() + dx, eye.y() + dy).mean());
        }
      }
      std::vector<float> sorted = luminance;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const float median = sorted[sorted.size() / 2];
      const float darkest = *std::min_element(luminance.begin(), luminance.end());
      std::printf("seed %d eye x %+.3f: lid luminance median %.3f, darkest %.3f (%.2f)\n", static_cast<int>(seed),
                  eye.x(), median, darkest, darkest / median);
      EXPECT_GT(median, 0.05f) << seed;
      EXPECT_GE(darkest, 0.8f * median) << seed;
    }
  }
}

}  // namespace
}  // namespace gaia
