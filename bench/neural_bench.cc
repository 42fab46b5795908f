// Benchmarks of the neural generator at T = 256 with GGHead's channel table (cbase 32768, cmax
// 512, 2 mapping layers) and random weights (speed does not depend on the values):
//
//   BM_NeuralIdentity            identity branch (mapping + synthesis + zero_conv_position)
//   BM_NeuralExpressionFull      expression branch per frame, a full second StyleGAN
//   BM_NeuralExpressionFork      expression branch per frame, AGORA-style fork at 64²
//
// Counters: weight_MB (fp32 weights held). Our pool has 2 threads; oneDNN uses OMP_NUM_THREADS.
// CPU time is the whole process's (all threads), so on a shared machine CPU/threads bounds
// the uncontended wall time from below.
#include <memory>
#include <string>

#include "benchmark/benchmark.h"
#include "core/generator/neural/neural_generator.h"
#include "core/generator/neural/random_weights.h"
#include "core/util/parallel.h"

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

void ExpressionFrames(benchmark::State& state, const std::string& mode) {
  auto g = Make(mode, static_cast<int>(state.range(0)));
  ThreadPool pool(2);
  auto id = std::make_shared<const GeneratedIdentity>(*g->GenerateIdentity({}, &pool));
  auto branch = g->NewExpressionBranch(id);
  AttributeMaps delta(g->resolution());
  std::vector<float> expr(50, 0.1f);
  ExpressionInput in;
  in.expr = expr;
  in.pool = &pool;
  branch->Generate(in, delta);  // warm-up
  for (auto _ : state) {
    expr[0] += 0.01f;
    branch->Generate(in, delta);
    benchmark::DoNotOptimize(delta.values.data());
  }
  state.counters["weight_MB"] = g->weight_bytes() / 1e6;
}
void BM_NeuralExpressionFull(benchmark::State& state) { ExpressionFrames(state, "full"); }
void BM_NeuralExpressionFork(benchmark::State& state) { ExpressionFrames(state, "fork"); }
BENCHMARK(BM_NeuralExpressionFull)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_NeuralExpressionFork)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace gaia
