// File: low_rank_expression_test.cc
//
// The low-rank expression option (core/generator/neural/low_rank_expression*.h):
//
//   FastMatchesReference          Evaluate (chunks, 4 rows per pass, 2 threads) vs plain loops in
//                                 double, K = 7 (a tail row) and K = 0
//   FitIsExactForLowRankAffine    δA = a + Jψ with rank J = 6: K = 6 recovers it to 1e-6 on
//                                 held-out ψ; K = 3 does not (negative control)
//   GeneratorWrapsAffineBranch    the Generator wrapper around an affine test branch: model built
//                                 with the identity, ψ55 assembled as NeuralGenerator does, exact
//   NeuralForkRunsThroughWrapper  a small neural fork generator with a random Z: Ā unchanged,
//                                 δA(0) bit-exact, the model counted in Identity::bytes()
//   DeterministicOverThreadCounts fit and Evaluate bit-identical for no pool and 2 or 3 threads
//   ParseNamesFlagAndLimits       --expression-approx values
//   ToolAndServerFlag             gaia-tool render with lowrank:8:56 on fork weights; bad values
//                                 and the procedural generator rejected by gaia-tool and gaia-server
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/avatar/identity.h"
#include "core/generator/neural/low_rank_expression.h"
#include "core/generator/neural/neural_generator.h"
#include "core/generator/neural/random_weights.h"
#include "core/io/safetensors.h"
#include "core/util/parallel.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kExprDim = 50;
constexpr int kPsiDim = kExprDim + 5;

std::vector<float> Normals(size_t n, uint64_t seed, double sigma = 1.0) {
  SplitMix64 rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(sigma * rng.Normal());
  return v;
}

// max|got − want| / max|want − base|: error relative to the expression-dependent part.
double RelError(std::span<const float> got, std::span<const double> want, std::span<const float> base) {
  double diff = 0, ref = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    diff = std::max(diff, std::abs(got[i] - want[i]));
    ref = std::max(ref, std::abs(want[i] - base[i]));
  }
  return diff / std::max(ref, 1e-30);
}

// δA(ψ) = a + J ψ with J = A·B of rank r (A [P, r], B [r, D]); evaluated in double.
struct AffineBranch {
  AffineBranch(size_t p, int r, uint64_t seed) : a(Normals(p, seed)), left(Normals(p * r, seed + 1)),
                                                  right(Normals(static_cast<size_t>(r) * kPsiDim, seed + 2)), rank(r) {}
  std::vector<double> operator()(std::span<const float> psi) const {
    std::vector<double> bpsi(rank, 0.0);
    for (int k = 0; k < rank; ++k) {
      for (int d = 0; d < kPsiDim; ++d) bpsi[k] += static_cast<double>(right[k * kPsiDim + d]) * psi[d];
    }
    std::vector<double> out(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      double v = a[i];
      for (int k = 0; k < rank; ++k) v += static_cast<double>(left[i * rank + k]) * bpsi[k];
      out[i] = v;
    }
    return out;
  }
  std::vector<float> a, left, right;
  int rank;
};

// Samples → (mean, residuals) for FitLowRankExpression.
template <typename F>
void Sample(const F& f, const std::vector<float>& psi, int n, std::vector<float>& mean, std::vector<float>& residuals) {
  std::vector<double> y0 = f(std::span<const float>(psi.data(), kPsiDim));
  mean.assign(y0.begin(), y0.end());
  residuals.assign(static_cast<size_t>(n) * mean.size(), 0.0f);
  for (int s = 0; s < n; ++s) {
    const std::vector<double> y = f(std::span<const float>(psi.data() + static_cast<size_t>(s) * kPsiDim, kPsiDim));
    for (size_t i = 0; i < mean.size(); ++i) residuals[s * mean.size() + i] = static_cast<float>(y[i]) - mean[i];
  }
}

TEST(LowRankExpression, FastMatchesReference) {
  const int t = 16;
  const size_t p = static_cast<size_t>(t) * t * kAttrChannels;
  ThreadPool pool(2);
  for (int k : {7, 0}) {
    LowRankExpressionModel model(t, kPsiDim, Normals(p, 1), Normals(p * k, 2), Normals(static_cast<size_t>(k) * kPsiDim, 3));
    ASSERT_EQ(model.rank(), k);
    const std::vector<float> psi = Normals(kPsiDim, 4, 0.5);
    std::vector<float> fast(p);
    model.Evaluate(psi, &pool, fast.data());
    const std::vector<double> ref = model.EvaluateReference(psi);
    double diff = 0, scale = 0;
    for (size_t i = 0; i < p; ++i) {
      diff = std::max(diff, std::abs(fast[i] - ref[i]));
      scale = std::max(scale, std::abs(ref[i]));
    }
    EXPECT_LE(diff / scale, 1e-6) << "K = " << k;
  }
}

TEST(LowRankExpression, FitIsExactForLowRankAffine) {
  const int t = 8, n = 112, r = 6;
  const size_t p = static_cast<size_t>(t) * t * kAttrChannels;
  const AffineBranch f(p, r, 11);
  const std::vector<float> psi = SampleExpressionInputs(kExprDim, n, 5);
  std::vector<float> mean, residuals;
  Sample(f, psi, n, mean, residuals);
  const std::vector<float> held_out = SampleExpressionInputs(kExprDim, 8, 99);
  for (int k : {r, kPsiDim, 3}) {
    auto model = FitLowRankExpression(t, psi, mean, residuals, k, nullptr);
    ASSERT_TRUE(model.ok()) << model.status();
    EXPECT_EQ((*model)->rank(), std::min(k, r));  // components beyond rank J have λ ≈ 0
    double worst = 0;
    for (int s = 1; s < 8; ++s) {
      std::span<const float> x(held_out.data() + s * kPsiDim, kPsiDim);
      std::vector<float> got(p);
      (*model)->Evaluate(x, nullptr, got.data());
      worst = std::max(worst, RelError(got, f(x), mean));
    }
    if (k >= r) {
      EXPECT_LE(worst, 1e-6) << "K = " << k;
    } else {
      EXPECT_GT(worst, 1e-2) << "K = " << k << " < rank J must not fit";
    }
  }
}

// A generator whose branch is affine in ψ55 (and whose identity is a constant map).
class AffineGenerator : public Generator {
 public:
  explicit AffineGenerator(int t) : t_(t), f_(static_cast<size_t>(t) * t * kAttrChannels, 4, 21) {}
  std::string_view kind() const override { return "affine"; }
  int resolution() const override { return t_; }
  const ActivationConstants& activation() const override { return k_; }
  absl::StatusOr<GeneratedIdentity> GenerateIdentity(const IdentitySpec&, ThreadPool*) const override {
    GeneratedIdentity g;
    g.w_s = {1.0f};
    g.maps = AttributeMaps(t_);
    return g;
  }
  class Branch : public ExpressionBranch {
   public:
    explicit Branch(const AffineBranch& f) : f_(f) {}
    void Generate(const ExpressionInput& in, AttributeMaps& delta) override {
      std::vector<float> psi(kPsiDim, 0.0f);
      for (int i = 0; i < kExprDim && i < static_cast<int>(in.expr.size()); ++i) psi[i] = in.expr[i];
      for (int i = 0; i < 3; ++i) psi[kExprDim + i] = in.jaw_pose[i];
      for (int i = 0; i < 2; ++i) psi[kExprDim + 3 + i] = in.eyelids[i];
      const std::vector<double> y = f_(psi);
      delta.values.assign(y.begin(), y.end());
    }
    const AffineBranch& f_;
  };
  std::unique_ptr<ExpressionBranch> NewExpressionBranch(std::shared_ptr<const GeneratedIdentity>) const override {
    return std::make_unique<Branch>(f_);
  }
  const AffineBranch& f() const { return f_; }

 private:
  int t_;
  AffineBranch f_;
  ActivationConstants k_;
};

TEST(LowRankExpression, GeneratorWrapsAffineBranch) {
  const AffineGenerator exact(8);
  const LowRankExpressionGenerator approx(exact, kExprDim, {.rank = 4, .samples = 60});
  EXPECT_EQ(approx.kind(), "affine");
  ThreadPool pool(2);
  auto id = approx.GenerateIdentity({}, &pool);
  ASSERT_TRUE(id.ok()) << id.status();
  ASSERT_NE(id->expression_model, nullptr);
  auto identity = std::make_shared<const GeneratedIdentity>(*id);
  auto branch = approx.NewExpressionBranch(identity);
  auto reference = exact.NewExpressionBranch(identity);
  AttributeMaps got, want;
  std::vector<float> expr = {0.8f, 1.0f, 0.0f, 0.7f};  // a demo-track-like frame: 4 of 50 given
  ExpressionInput in{.expr = expr, .jaw_pose = {0.2f, 0.01f, 0.0f}, .eyelids = {0.9f, 0.9f}, .posed = nullptr, .pool = &pool};
  branch->Generate(in, got);
  reference->Generate(in, want);
  in.expr = {};
  in.jaw_pose = {};
  in.eyelids = {};
  AttributeMaps neutral;
  reference->Generate(in, neutral);
  ASSERT_EQ(got.values.size(), want.values.size());
  std::vector<double> want_d(want.values.begin(), want.values.end());
  EXPECT_LE(RelError(got.values, want_d, neutral.values), 1e-6);
  EXPECT_EQ(got.resolution, 8);
}

// Random weights with a random Z (N(0, 1/22)) so that δA ≠ 0.
std::string ForkWeightsWithRandomZ() {
  const std::string bytes = RandomNeuralWeights({.resolution = 16, .channel_base = 64, .channel_max = 16, .z_dim = 8,
                                                 .w_dim = 8, .expression = "fork", .fork_resolution = 8});
  const Safetensors st = *ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> t;
  for (const auto& [name, info] : st.tensors()) t[name] = {info.shape, *st.ReadFloats(name, info.shape)};
  t["expression.zero_conv.weight"].second = Normals(kAttrChannels * kAttrChannels, 7, 1.0 / std::sqrt(22.0));
  return SerializeSafetensors(t, st.metadata());
}

TEST(LowRankExpression, NeuralForkRunsThroughWrapper) {
  const std::string bytes = ForkWeightsWithRandomZ();
  auto exact = NeuralGenerator::Load(*ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}), {});
  ASSERT_TRUE(exact.ok()) << exact.status();
  auto options = ParseExpressionApprox("lowrank:8", (*exact)->expr_dim() + 5);
  ASSERT_TRUE(options.ok() && options->has_value());
  const LowRankExpressionGenerator approx(**exact, (*exact)->expr_dim(), **options);
  ThreadPool pool(2);
  IdentitySpec spec;
  spec.seed = 3;
  auto a = approx.GenerateIdentity(spec, &pool);
  auto e = (*exact)->GenerateIdentity(spec, &pool);
  ASSERT_TRUE(a.ok() && e.ok());
  EXPECT_EQ(a->maps.values, e->maps.values);
  ASSERT_NE(a->expression_model, nullptr);
  const auto& model = static_cast<const LowRankExpressionModel&>(*a->expression_model);
  EXPECT_EQ(model.rank(), 8);
  EXPECT_EQ(model.bytes(), sizeof(LowRankExpressionModel) + sizeof(float) * (model.size() * 9 + 8 * 55));

  auto with_model = std::make_shared<const GeneratedIdentity>(*a);
  auto without_model = std::make_shared<const GeneratedIdentity>(*e);
  AttributeMaps got, want;
  ExpressionInput neutral;
  neutral.pool = &pool;
  approx.NewExpressionBranch(with_model)->Generate(neutral, got);
  (*exact)->NewExpressionBranch(without_model)->Generate(neutral, want);
  EXPECT_EQ(got.values, want.values);  // δA(0) is the mean term, c = G·0 = 0
  double norm = 0;
  for (float v : want.values) norm += std::abs(v);
  EXPECT_GT(norm, 0.0);  // Z is random: δA(0) is not trivially 0

  // Identity::bytes() counts the model; an identity without one builds it per branch.
  Identity counted, plain;
  counted.generated = with_model;
  plain.generated = without_model;
  EXPECT_EQ(counted.bytes(), plain.bytes() + model.bytes());
  AttributeMaps from_built;
  approx.NewExpressionBranch(without_model)->Generate(neutral, from_built);
  EXPECT_EQ(from_built.values, want.values);
}

TEST(LowRankExpression, DeterministicOverThreadCounts) {
  const int t = 64, n = 60;  // P = 90,112: two fit blocks
  const size_t p = static_cast<size_t>(t) * t * kAttrChannels;
  const AffineBranch f(p, 3, 31);
  auto nonlinear = [&](std::span<const float> psi) {
    std::vector<double> y = f(psi);
    for (double& v : y) v = std::tanh(0.3 * v);
    return y;
  };
  const std::vector<float> psi = SampleExpressionInputs(kExprDim, n, 8);
  std::vector<float> mean, residuals;
  Sample(nonlinear, psi, n, mean, residuals);
  const std::vector<float> x = Normals(kPsiDim, 9, 0.5);
  std::vector<float> first;
  ThreadPool two(2), three(3);
  for (ThreadPool* fit_pool : {static_cast<ThreadPool*>(nullptr), &two, &three}) {
    auto model = FitLowRankExpression(t, psi, mean, residuals, 16, fit_pool);
    ASSERT_TRUE(model.ok()) << model.status();
    for (ThreadPool* eval_pool : {static_cast<ThreadPool*>(nullptr), &two, &three}) {
      std::vector<float> out(p);
      (*model)->Evaluate(x, eval_pool, out.data());
      if (first.empty()) first = out;
      EXPECT_EQ(std::memcmp(out.data(), first.data(), p * sizeof(float)), 0);
    }
  }
}

TEST(LowRankExpression, ParseNamesFlagAndLimits) {
  using ::testing::HasSubstr;
  auto none = ParseExpressionApprox("none", kPsiDim);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  auto k16 = ParseExpressionApprox("lowrank:16", kPsiDim);
  ASSERT_TRUE(k16.ok() && k16->has_value());
  EXPECT_EQ((*k16)->rank, 16);
  EXPECT_EQ((*k16)->samples, 2 * (kPsiDim + 1));
  auto k8 = ParseExpressionApprox("lowrank:8:200", kPsiDim);
  ASSERT_TRUE(k8.ok() && k8->has_value());
  EXPECT_EQ((*k8)->samples, 200);
  for (const char* bad : {"lowrank:0", "lowrank:56", "lowrank:x", "lowrank", "lowrank:16:55", "lowrank:16:4097",
                          "lowrank:4:100:1", "pca:16", ""}) {
    auto r = ParseExpressionApprox(bad, kPsiDim);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(r.status().message(), HasSubstr("--expression-approx: '" + std::string(bad) + "'"));
    EXPECT_THAT(r.status().message(), HasSubstr("1 ≤ K ≤ 55 and 56 ≤ N ≤ 4096"));
  }
  auto fit = FitLowRankExpression(8, std::vector<float>(10 * kPsiDim), std::vector<float>(8 * 8 * 22),
                                  std::vector<float>(10 * 8 * 8 * 22), 4, nullptr);
  EXPECT_THAT(fit.status().message(), HasSubstr("need at least D + 1 = 56"));
}

TEST(LowRankExpression, ToolAndServerFlag) {
  const auto dir = ScratchDir();
  const std::string w = (dir / "fork.safetensors").string();
  ASSERT_EQ(RunTool("random-weights --uv-resolution 32 --expression fork --out " + w).exit_code, 0);
  const std::string png = (dir / "x.png").string();
  const std::string neural = "render --generator neural --weights " + w + " --uv-resolution 32 --resolution 64 --out " + png;
  const CommandResult ok = RunTool(neural + " --expression-approx lowrank:8:56");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_GT(std::filesystem::file_size(png), 100u);
  const CommandResult big = RunTool(neural + " --expression-approx lowrank:56");
  EXPECT_NE(big.exit_code, 0);
  EXPECT_THAT(big.output, ::testing::HasSubstr("--expression-approx: 'lowrank:56' has K out of range; expected none, "
                                               "lowrank:K or lowrank:K:N with 1 ≤ K ≤ 55 and 56 ≤ N ≤ 4096"));
  const CommandResult procedural = RunTool("render --expression-approx lowrank:8 --out " + png);
  EXPECT_THAT(procedural.output, ::testing::HasSubstr("--expression-approx: 'lowrank:8' needs --generator neural"));
  const CommandResult server = RunCommand(GAIA_SERVER_BINARY, "--port 0 --uv-resolution 32 --expression-approx lowrank:8");
  EXPECT_NE(server.exit_code, 0);
  EXPECT_THAT(server.output, ::testing::HasSubstr("--expression-approx: 'lowrank:8' needs --generator neural"));
}

}  // namespace
}  // namespace gaia
