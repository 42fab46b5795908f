// Benchmarks of the neural generator at T = 256 with GGHead's channel table (cbase 32768, cmax
// 512, 2 mapping layers) and random weights (speed does not depend on the values):
//
//   BM_NeuralIdentity            identity branch (mapping + synthesis + zero_conv_position)
//   BM_NeuralExpressionFull      expression branch per frame, a full second StyleGAN
//   BM_NeuralExpressionFork      expression branch per frame, AGORA-style fork at 64²
//   BM_LowRankExpressionFrame/K  `--expression-approx lowrank:K` per frame: δA = δA(0) + U·(G ψ55)
//                                (a random model of rank K: the cost does not depend on values)
//   BM_LowRankExpressionError/<branch>/<mlp>/<N>   one run (minutes): branch 0 fork, 1 full; mlp 0
//                                N(0, 1) weights as RandomNeuralWeights, 1 the fork's ψ-MLP at
//                                nn.Linear's init scale (std 1/√in: a smoother δA(ψ)); Z random.
//                                Identity seed 0; N exact samples (112 = the default, counter build_s), fits
//                                for K = 8, 16, 32, 55 (fit_s_K; K = 0: δA(0) only, the
//                                baseline), errors against the exact
//                                branch on held-out ψ: 8 in-distribution samples (rel_rms_iid_K)
//                                and every 5th frame of the 150-frame demo track (rel_rms_demo_K,
//                                and psnr_demo_K of 512² renders of the avatar; proj_*_K: the
//                                error of the best coefficients in the basis), medians over frames
//
// Counters: weight_MB (fp32 weights held). Our pool has 2 threads; oneDNN uses OMP_NUM_THREADS.
// CPU time is the whole process's (all threads), so on a shared machine CPU/threads bounds
// the uncontended wall time from below.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "common/demo_track.h"
#include "core/avatar/avatar.h"
#include "core/generator/neural/low_rank_expression.h"
#include "core/generator/neural/neural_generator.h"
#include "core/generator/neural/random_weights.h"
#include "core/head/procedural_head.h"
#include "core/render/camera.h"
#include "core/render/renderer.h"
#include "core/util/parallel.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

std::unique_ptr<NeuralGenerator> Make(const std::string& expression, int resolution) {
  const std::string bytes = RandomNeuralWeights({.resolution = resolution, .expression = expression});
  auto st = ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  auto g = NeuralGenerator::Load(*st, {});
  return g.ok() ? std::move(*g) : nullptr;
}

void BM_NeuralIdentity(benchmark::State& state) {
  auto g = Make("none", static_cast<int>(state.range(0)));
  ThreadPool pool(2);
  IdentitySpec spec;
  benchmark::DoNotOptimize(g->GenerateIdentity(spec, &pool));  // warm-up: workspace, oneDNN JIT
  for (auto _ : state) {
    spec.seed++;
    auto id = g->GenerateIdentity(spec, &pool);
    benchmark::DoNotOptimize(id->maps.values.data());
  }
  state.counters["weight_MB"] = g->weight_bytes() / 1e6;
}
BENCHMARK(BM_NeuralIdentity)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// One δA per iteration at T×T, ψ moving a little each frame, after one warm-up frame.
void TimeFrames(benchmark::State& state, ExpressionBranch& branch, int t, ThreadPool& pool) {
  AttributeMaps delta(t);
  std::vector<float> expr(50, 0.1f);
  ExpressionInput in;
  in.expr = expr;
  in.pool = &pool;
  branch.Generate(in, delta);  // warm-up
  for (auto _ : state) {
    expr[0] += 0.01f;
    branch.Generate(in, delta);
    benchmark::DoNotOptimize(delta.values.data());
  }
}

void ExpressionFrames(benchmark::State& state, const std::string& mode) {
  auto g = Make(mode, static_cast<int>(state.range(0)));
  ThreadPool pool(2);
  auto id = std::make_shared<const GeneratedIdentity>(*g->GenerateIdentity({}, &pool));
  auto branch = g->NewExpressionBranch(id);
  TimeFrames(state, *branch, g->resolution(), pool);
  state.counters["weight_MB"] = g->weight_bytes() / 1e6;
}
void BM_NeuralExpressionFull(benchmark::State& state) { ExpressionFrames(state, "full"); }
void BM_NeuralExpressionFork(benchmark::State& state) { ExpressionFrames(state, "fork"); }
BENCHMARK(BM_NeuralExpressionFull)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_NeuralExpressionFork)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_LowRankExpressionFrame(benchmark::State& state) {
  const int t = 256, k = static_cast<int>(state.range(0)), d = 55;
  const size_t p = static_cast<size_t>(t) * t * kAttrChannels;
  SplitMix64 rng(1);
  auto normals = [&](size_t n) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(rng.Normal());
    return v;
  };
  auto model = std::make_shared<const LowRankExpressionModel>(t, d, normals(p), normals(p * k),
                                                              normals(static_cast<size_t>(k) * d));
  auto exact = Make("none", 16);  // not run: the identity below carries the model
  LowRankExpressionGenerator approx(*exact, 50, {.rank = k});
  GeneratedIdentity id;
  id.expression_model = model;
  auto branch = approx.NewExpressionBranch(std::make_shared<const GeneratedIdentity>(id));
  ThreadPool pool(2);
  TimeFrames(state, *branch, t, pool);
  state.counters["model_MB"] = model->bytes() / 1e6;
}
BENCHMARK(BM_LowRankExpressionFrame)->Arg(8)->Arg(16)->Arg(32)->Arg(55)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// Random weights with a random Z (N(0, 1/22), so δA ≠ 0) and, for mlp_init_scale, the fork's
// ψ-MLP at nn.Linear's scale (N(0, 1/in) instead of N(0, 1)).
std::unique_ptr<NeuralGenerator> MakeWithExpression(const std::string& mode, bool mlp_init_scale) {
  const std::string bytes = RandomNeuralWeights({.resolution = 256, .expression = mode});
  const Safetensors st = *ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> tensors;
  for (const auto& [name, info] : st.tensors()) tensors[name] = {info.shape, *st.ReadFloats(name, info.shape)};
  SplitMix64 rng(77);
  auto scale_normal = [&](const std::string& name, double sigma) {
    for (float& v : tensors.at(name).second) v = static_cast<float>(sigma * rng.Normal());
  };
  scale_normal("expression.zero_conv.weight", 1.0 / std::sqrt(22.0));
  if (mlp_init_scale) {
    scale_normal("expression.flame_mlp.0.weight", 1.0 / std::sqrt(55.0));
    scale_normal("expression.flame_mlp.2.weight", 1.0 / std::sqrt(512.0));
  }
  const std::string patched = SerializeSafetensors(tensors, st.metadata());
  auto g = NeuralGenerator::Load(*ParseSafetensors({reinterpret_cast<const uint8_t*>(patched.data()), patched.size()}), {});
  return g.ok() ? std::move(*g) : nullptr;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// ‖got − want‖ / ‖want − δA(0)‖ (RMS of the error relative to the expression-dependent part).
double RelRms(const std::vector<float>& got, const std::vector<float>& want, const std::vector<float>& neutral) {
  double err = 0, ref = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    err += (static_cast<double>(got[i]) - want[i]) * (static_cast<double>(got[i]) - want[i]);
    ref += (static_cast<double>(want[i]) - neutral[i]) * (static_cast<double>(want[i]) - neutral[i]);
  }
  return std::sqrt(err / std::max(ref, 1e-30));
}

// ‖r − U Uᵀ r‖ / ‖r‖ for r = δA − δA(0): the error of the best coefficients in the basis.
double ProjectionError(const LowRankExpressionModel& model, const std::vector<float>& want,
                       const std::vector<float>& neutral) {
  std::vector<double> r(want.size());
  for (size_t i = 0; i < r.size(); ++i) r[i] = static_cast<double>(want[i]) - neutral[i];
  double norm = 0;
  for (double v : r) norm += v * v;
  for (int k = 0; k < model.rank(); ++k) {
    const std::span<const float> u = model.basis_row(k);
    double a = 0;
    for (size_t i = 0; i < r.size(); ++i) a += u[i] * r[i];
    for (size_t i = 0; i < r.size(); ++i) r[i] -= a * u[i];
  }
  double rest = 0;
  for (double v : r) rest += v * v;
  return std::sqrt(rest / std::max(norm, 1e-30));
}

double Psnr(const std::vector<float>& a, const std::vector<float>& b) {
  double mse = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::clamp(a[i], 0.0f, 1.0f) - std::clamp(b[i], 0.0f, 1.0f);
    mse += d * d;
  }
  mse /= static_cast<double>(a.size());
  return mse > 0 ? 10.0 * std::log10(1.0 / mse) : 999.0;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

ExpressionInput InputOf(const FlameParams& f, ThreadPool* pool) {
  ExpressionInput in;
  in.expr = f.expr;
  in.jaw_pose = f.jaw_pose;
  in.eyelids = f.eyelids;
  in.pool = pool;
  return in;
}

void BM_LowRankExpressionError(benchmark::State& state) {
  const std::string mode = state.range(0) == 0 ? "fork" : "full";
  auto exact = MakeWithExpression(mode, state.range(1) == 1);
  ThreadPool pool(2);
  static AvatarRigCache rigs;
  const auto rig = *rigs.Get(std::make_shared<const HeadModel>(ProceduralHead()), 256, 256);
  const std::vector<FlameParams> demo = MakeDemoTrack(6, 25).frames;
  for (auto _ : state) {
    auto generated = std::make_shared<const GeneratedIdentity>(*exact->GenerateIdentity({}, &pool));
    const int n = static_cast<int>(state.range(2));
    const LowRankExpressionOptions options{.rank = 55, .samples = n};
    auto start = std::chrono::steady_clock::now();
    const ExpressionSamples samples = SampleExpressionBranch(*exact, generated, 50, options, &pool);
    state.counters["build_s"] = Seconds(start);

    // Held-out exact δA: in-distribution ψ (another seed) and the demo track's frames.
    auto branch = exact->NewExpressionBranch(generated);
    AttributeMaps delta;
    const std::vector<float> iid = SampleExpressionInputs(50, 9, 12345);
    std::vector<std::vector<float>> iid_exact;
    for (int s = 1; s < 9; ++s) {
      FlameParams f;
      f.expr.assign(iid.begin() + s * 55, iid.begin() + s * 55 + 50);
      std::copy_n(iid.begin() + s * 55 + 50, 3, f.jaw_pose.begin());
      std::copy_n(iid.begin() + s * 55 + 53, 2, f.eyelids.begin());
      branch->Generate(InputOf(f, &pool), delta);
      iid_exact.push_back(delta.values);
    }
    std::vector<int> frames;
    for (int i = 0; i < static_cast<int>(demo.size()); i += 5) frames.push_back(i);
    std::vector<std::vector<float>> demo_exact;
    for (int i : frames) {
      branch->Generate(InputOf(demo[i], &pool), delta);
      demo_exact.push_back(delta.values);
    }
    std::vector<std::vector<float>> exact_images;
    Renderer renderer(&pool);
    OrbitParams orbit;
    orbit.radius = 1.45;
    orbit.target = Vec3d(0, -0.007, 0.004);
    const Camera camera = OrbitCamera(orbit, 512, 512);
    RenderOutput out;
    {
      Avatar avatar(rig, LiftIdentity(*rig, exact->activation(), generated, &pool), *exact, &pool);
      for (int i : frames) {
        renderer.Render(avatar.Animate(demo[i]), camera, RenderOptions{}, out);
        exact_images.push_back(out.rgb);
      }
    }

    for (int k : {0, 8, 16, 32, 55}) {  // K = 0: δA(0) for every frame (the baseline)
      start = std::chrono::steady_clock::now();
      auto model = k == 0 ? std::make_shared<const LowRankExpressionModel>(256, 55, samples.mean, std::vector<float>(),
                                                                           std::vector<float>())
                          : *FitLowRankExpression(256, samples.psi, samples.mean, samples.residuals, k, &pool);
      state.counters[absl::StrCat("fit_s_", k)] = Seconds(start);
      GeneratedIdentity with_model = *generated;
      with_model.expression_model = model;
      auto id = std::make_shared<const GeneratedIdentity>(std::move(with_model));
      LowRankExpressionGenerator approx(*exact, 50, {.rank = std::max(k, 1), .samples = n});
      auto fast = approx.NewExpressionBranch(id);
      std::vector<double> iid_err, demo_err, iid_proj, demo_proj, psnr;
      for (size_t s = 0; s < iid_exact.size(); ++s) {
        FlameParams f;
        f.expr.assign(iid.begin() + (s + 1) * 55, iid.begin() + (s + 1) * 55 + 50);
        std::copy_n(iid.begin() + (s + 1) * 55 + 50, 3, f.jaw_pose.begin());
        std::copy_n(iid.begin() + (s + 1) * 55 + 53, 2, f.eyelids.begin());
        fast->Generate(InputOf(f, &pool), delta);
        iid_err.push_back(RelRms(delta.values, iid_exact[s], samples.mean));
        iid_proj.push_back(ProjectionError(*model, iid_exact[s], samples.mean));
      }
      for (size_t j = 0; j < frames.size(); ++j) {
        fast->Generate(InputOf(demo[frames[j]], &pool), delta);
        demo_err.push_back(RelRms(delta.values, demo_exact[j], samples.mean));
        demo_proj.push_back(ProjectionError(*model, demo_exact[j], samples.mean));
      }
      Avatar avatar(rig, LiftIdentity(*rig, exact->activation(), id, &pool), approx, &pool);
      for (size_t j = 0; j < frames.size(); ++j) {
        renderer.Render(avatar.Animate(demo[frames[j]]), camera, RenderOptions{}, out);
        psnr.push_back(Psnr(out.rgb, exact_images[j]));
      }
      const std::string suffix = absl::StrCat("_", k);
      state.counters["rel_rms_iid" + suffix] = Median(iid_err);
      state.counters["rel_rms_demo" + suffix] = Median(demo_err);
      state.counters["psnr_demo" + suffix] = Median(psnr);
      state.counters["proj_iid" + suffix] = Median(iid_proj);
      state.counters["proj_demo" + suffix] = Median(demo_proj);
      state.counters["model_MB" + suffix] = model->bytes() / 1e6;
    }
  }
}
BENCHMARK(BM_LowRankExpressionError)
    ->Args({0, 0, 112})
    ->Args({0, 1, 112})
    ->Args({1, 0, 112})
    ->Args({0, 1, 448})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace gaia
