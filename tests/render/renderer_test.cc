// The fast Renderer against RenderReference on randomized scenes: rgb, alpha and depth / 8 of
// every pixel within kTolerance, except at ties. Bound: the fast path differs from the reference
// only in exp (a degree-5 polynomial, relative error ~1e-7 vs libm), in α = e^(power + ln o)
// instead of o·e^power, and in FMA rounding (which also changes with the optimisation level);
// each moves a pixel by ~1e-6. Larger differences arise only at a tie: a pair within ~1e-6 of a
// threshold (α = 1/255, or T' = 1e-4), which one path blends and the other skips. A tie moves one
// pixel by at most α·T·|c − rest| ≤ 3/255 (α-tie) or T·|c − bg| ≤ 0.01·2 (T-tie: T < 0.01 there),
// so kTieBound. Ties are rare (a real bug moves many pixels, or one pixel by more): at most
// MaxTies(pixels) per image. Every comparison asserts which raster kernel ran: AVX2 when asked
// for, AVX-512 when asked for on a CPU that has it (checked here with CPUID, not through the
// renderer), so a machine with AVX-512 fails if the AVX-512 kernel never ran.
#include "core/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "core/render/render_reference.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"
#include "tests/render/test_scenes.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr float kTolerance = 2e-4f;
constexpr float kTieBound = 0.02f;

int MaxTies(size_t pixels) { return 1 + static_cast<int>(pixels / 4096); }

struct Comparison {
  float worst = 0;      // the largest difference outside ties
  int ties = 0;         // pixels beyond kTolerance
  float worst_tie = 0;  // the largest difference at a tie
};

Comparison Compare(const RenderOutput& a, const RenderOutput& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(a.alpha.size(), b.alpha.size());
  EXPECT_EQ(a.depth.size(), b.depth.size());
  Comparison c;
  if (a.rgb.size() != b.rgb.size() || a.alpha.size() != b.alpha.size() || a.depth.size() != b.depth.size()) return c;
  for (size_t p = 0; p < a.alpha.size(); ++p) {
    float d = std::abs(a.alpha[p] - b.alpha[p]);
    for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(a.rgb[3 * p + ch] - b.rgb[3 * p + ch]));
    // Depth is Σ z·α·T: the same weights times z ≤ ~6.
    if (!a.depth.empty()) d = std::max(d, std::abs(a.depth[p] - b.depth[p]) / 8);
    if (d <= kTolerance) {
      c.worst = std::max(c.worst, d);
    } else {
      ++c.ties;
      c.worst_tie = std::max(c.worst_tie, d);
    }
  }
  return c;
}

// Over every comparison in this binary (printed by the last test).
Comparison& Seen() {
  static Comparison seen;
  return seen;
}

void ExpectMatches(Renderer& renderer, const RenderOutput& ref, const GaussianCloud& cloud,
                   const Camera& camera, const RenderOptions& options, const std::string& what) {
  RenderOutput fast;
  renderer.Render(cloud, camera, options, fast);
  const Comparison c = Compare(fast, ref);
  Seen().worst = std::max(Seen().worst, c.worst);
  Seen().worst_tie = std::max(Seen().worst_tie, c.worst_tie);
  Seen().ties += c.ties;
  EXPECT_LE(c.ties, MaxTies(ref.alpha.size())) << what << ": pixels beyond " << kTolerance;
  EXPECT_LE(c.worst_tie, kTieBound) << what;
  // Rendering twice reuses buffers and gives the same image.
  RenderOutput again;
  renderer.Render(cloud, camera, options, again);
  EXPECT_EQ(fast.rgb, again.rgb) << what;
}

// AVX-512 as the AVX-512 kernel needs it (F, DQ, BW, VL), asked of the CPU directly.
bool CpuHasAvx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
}

// The raster kernels that ran in this process's comparisons.
std::set<std::string>& KernelsRun() {
  static std::set<std::string> kernels;
  return kernels;
}

// Both kernels (AVX2 always; AVX-512 where the CPU has it) against the reference.
void ExpectMatchesReference(const GaussianCloud& cloud, const Camera& camera,
                            const RenderOptions& options, int threads, const std::string& what) {
  const RenderOutput ref = RenderReference(cloud, camera, options);
  for (RasterKernel kernel : {RasterKernel::kAvx2, RasterKernel::kAvx512}) {
    Renderer renderer(threads, kernel);
    const std::string expected = kernel == RasterKernel::kAvx512 && CpuHasAvx512() ? "avx512" : "avx2";
    EXPECT_EQ(renderer.kernel_name(), expected) << what;
    if (KernelsRun().insert(renderer.kernel_name()).second) std::printf("raster kernel ran: %s\n", renderer.kernel_name());
    ExpectMatches(renderer, ref, cloud, camera, options, what + " kernel " + renderer.kernel_name());
  }
}

// A scene mixing every hard case: wide anisotropy, splats behind the camera and straddling the
// near plane, off-screen, huge, degenerate (zero) scales, opacity 0 / 1 / ≈1/255.
GaussianCloud EdgeCaseScene(int n, int degree, uint64_t seed) {
  SplitMix64 rng(seed);
  GaussianCloud cloud(n, degree);
  for (int i = 0; i < n; ++i) {
    const int kind = static_cast<int>(rng.NextU64() % 8);
    Vec3f p(rng.Uniform(-1.2, 1.2), rng.Uniform(-1.2, 1.2), rng.Uniform(1.0, 6.0));
    if (kind == 0) p.z() = static_cast<float>(rng.Uniform(-2.0, 0.2));    // behind / at the near cull
    if (kind == 1) p.z() = static_cast<float>(rng.Uniform(0.15, 0.35));   // straddling the near plane
    if (kind == 2) p.x() = static_cast<float>(rng.Uniform(3.0, 8.0) * (rng.Uniform() < 0.5 ? -1 : 1));
    cloud.SetPosition(i, p);
    Vec3f s;
    for (int k = 0; k < 3; ++k) s[k] = static_cast<float>(std::exp(rng.Uniform(std::log(0.002), std::log(0.08))));
    if (kind == 3) s = Vec3f(static_cast<float>(rng.Uniform(0.3, 1.5)), 0.01f, 0.2f);  // huge, anisotropic
    if (kind == 4) s = Vec3f(0.0f, 0.0f, 0.0f);                                          // degenerate
    if (kind == 5) s[rng.NextU64() % 3] = 0.0f;
    cloud.SetScale(i, s);
    cloud.SetRotation(i, Eigen::Vector4f(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()));
    float o = static_cast<float>(rng.Uniform());
    if (kind == 6) o = std::array<float, 4>{0.0f, 1.0f, 1.0f / 255.0f, 1.001f / 255.0f}[rng.NextU64() % 4];
    cloud.opacities[i] = o;
    float* sh = cloud.sh_of(i);
    for (int k = 0; k < cloud.sh_coefficients() * 3; ++k) {
      sh[k] = static_cast<float>(k < 3 ? rng.Uniform(-1.8, 1.8) : rng.Uniform(-0.4, 0.4));
    }
  }
  return cloud;
}

Camera TestCamera(int width, int height, uint64_t seed) {
  SplitMix64 rng(seed);
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = width * rng.Uniform(0.6, 1.4);
  c.fy = c.fx * rng.Uniform(0.8, 1.25);
  c.cx = width * rng.Uniform(0.4, 0.6);
  c.cy = height * rng.Uniform(0.4, 0.6);
  const Eigen::AngleAxisd turn(rng.Uniform(-0.2, 0.2), Vec3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized());
  c.camera_from_world.topLeftCorner<3, 3>() = turn.toRotationMatrix();
  c.camera_from_world.topRightCorner<3, 1>() = Vec3d(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), 0.0);
  return c;
}

TEST(Renderer, MatchesReferenceOnEdgeCaseScenes) {
  const int sizes[][2] = {{64, 64}, {37, 23}, {129, 70}, {16, 16}, {5, 200}};
  int case_index = 0;
  for (const auto& wh : sizes) {
    for (int degree = 0; degree <= 3; ++degree) {
      const uint64_t seed = 100 + case_index++;
      const GaussianCloud cloud = EdgeCaseScene(400 + 150 * degree, degree, seed);
      RenderOptions options;
      options.background = Vec3f(0.2f, 0.5f, 0.9f);
      options.depth = degree % 2 == 0;
      options.antialiased = degree == 3;
      ExpectMatchesReference(cloud, TestCamera(wh[0], wh[1], seed), options, 1 + degree % 3,
                             "size " + std::to_string(wh[0]) + "x" + std::to_string(wh[1]) +
                                 " degree " + std::to_string(degree));
    }
  }
}

TEST(Renderer, MatchesReferenceOnTheBenchmarkScenes) {
  RenderOptions options;
  options.depth = true;
  ExpectMatchesReference(RandomCloudScene(6000), RandomCloudCamera(128, 128), options, 2, "random cloud");
  ExpectMatchesReference(HeadShellScene(8000), HeadShellCamera(96, 128), options, 2, "head shell");
}

TEST(Renderer, ReducedShDegreeAndThreadCountsAgree) {
  const GaussianCloud cloud = EdgeCaseScene(700, 3, 77);
  const Camera camera = TestCamera(80, 48, 77);
  for (int degree = 0; degree <= 3; ++degree) {
    RenderOptions options;
    options.sh_degree = degree;
    ExpectMatchesReference(cloud, camera, options, 2, "sh_degree " + std::to_string(degree));
  }
  RenderOutput one, three;
  Renderer r1(1), r3(3);
  r1.Render(cloud, camera, RenderOptions{}, one);
  r3.Render(cloud, camera, RenderOptions{}, three);
  EXPECT_EQ(one.rgb, three.rgb) << "thread count must not change a pixel";
}

TEST(Renderer, ReportsTheWorstDifferenceSeen) {
  ExpectMatchesReference(EdgeCaseScene(900, 2, 4242), TestCamera(97, 61, 4242), RenderOptions{}, 2,
                         "report");
  std::printf("max |fast − reference| over this process's comparisons: %.3g outside ties; %d tie pixels, "
              "max %.3g\n", Seen().worst, Seen().ties, Seen().worst_tie);
  RecordProperty("max_abs_diff", std::to_string(Seen().worst));
  RecordProperty("tie_pixels", Seen().ties);
  std::string kernels;
  for (const std::string& k : KernelsRun()) kernels += (kernels.empty() ? "" : ",") + k;
  std::printf("raster kernels compared with the reference: %s (CPU %s AVX-512)\n", kernels.c_str(),
              CpuHasAvx512() ? "has" : "lacks");
  RecordProperty("raster_kernels", kernels);
  EXPECT_EQ(KernelsRun().count("avx512"), CpuHasAvx512() ? 1u : 0u) << "kernels run: " << kernels;
}

TEST(Renderer, AutomaticDispatchPicksAvx512WhereTheCpuHasIt) {
  EXPECT_EQ(Renderer(1).kernel_name(), std::string(CpuHasAvx512() ? "avx512" : "avx2"));
  EXPECT_EQ(Renderer(1, RasterKernel::kAvx2).kernel_name(), std::string("avx2"));
}

TEST(Renderer, EmptySceneIsBackground) {
  Renderer renderer(2);
  RenderOutput out;
  RenderOptions options;
  options.background = Vec3f(0.25f, 0.5f, 0.75f);
  renderer.Render(GaussianCloud(0, 0), TestCamera(33, 17, 1), options, out);
  for (size_t p = 0; p < out.alpha.size(); ++p) {
    ASSERT_EQ(out.alpha[p], 0.0f);
    ASSERT_EQ(out.rgb[3 * p], 0.25f);
    ASSERT_EQ(out.rgb[3 * p + 2], 0.75f);
  }
}

TEST(Renderer, SceneGrowingAndShrinkingBetweenFrames) {
  Renderer renderer(2);
  RenderOutput out;
  for (int n : {10, 3000, 0, 500}) {
    const GaussianCloud cloud = EdgeCaseScene(n, 1, n + 5);
    const Camera camera = TestCamera(48 + n % 7, 40, n);
    renderer.Render(cloud, camera, RenderOptions{}, out);
    const Comparison c = Compare(out, RenderReference(cloud, camera, RenderOptions{}));
    EXPECT_LE(c.ties, MaxTies(out.alpha.size())) << n;
    EXPECT_LE(c.worst_tie, kTieBound) << n;
  }
}

}  // namespace
}  // namespace gaia
