// The fast splatting renderer on the sizes (65K @256², 262K @512², 262K @1024²), on a
// head-shaped shell and on the random cloud, with one and two threads. Counters give the
// per-stage split of the mean frame: preprocess / sort+bin / raster (ms).
#include <benchmark/benchmark.h>

#include <map>
#include <tuple>

#include "core/render/renderer.h"
#include "tests/render/test_scenes.h"

namespace gaia {
namespace {

const GaussianCloud& Scene(bool head, int n) {
  static std::map<std::pair<bool, int>, GaussianCloud> cache;
  auto it = cache.find({head, n});
  if (it == cache.end()) it = cache.emplace(std::pair{head, n}, head ? HeadShellScene(n) : RandomCloudScene(n)).first;
  return it->second;
}

// args: gaussians, resolution, threads, head (1) or random cloud (0), kernel (0 auto, 1 AVX2)
void BM_Render(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), res = static_cast<int>(state.range(1));
  const bool head = state.range(3) != 0;
  const GaussianCloud& cloud = Scene(head, n);
  const Camera camera = head ? HeadShellCamera(res, res) : RandomCloudCamera(res, res);
  Renderer renderer(static_cast<int>(state.range(2)),
                    state.range(4) == 1 ? RasterKernel::kAvx2 : RasterKernel::kAuto);
  RenderOutput out;
  RenderOptions options;
  for (int warm = 0; warm < 2; ++warm) renderer.Render(cloud, camera, options, out);  // both buffer sets sized
  double pre = 0, sort = 0, raster = 0;
  for (auto _ : state) {
    renderer.Render(cloud, camera, options, out);
    benchmark::DoNotOptimize(out.rgb.data());
    pre += renderer.last_stats().preprocess_ms;
    sort += renderer.last_stats().sort_ms;
    raster += renderer.last_stats().raster_ms;
  }
  const double frames = static_cast<double>(state.iterations());
  state.counters["pre_ms"] = pre / frames;
  state.counters["sort_ms"] = sort / frames;
  state.counters["raster_ms"] = raster / frames;
  state.counters["instances"] = static_cast<double>(renderer.last_stats().instances);
  state.SetLabel(std::string(head ? "head " : "cloud ") + renderer.kernel_name());
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int head : {1, 0}) {
    for (auto [n, res] : {std::pair{65536, 256}, {262144, 512}, {262144, 1024}}) {
      for (int threads : {1, 2}) b->Args({n, res, threads, head, 0});
    }
    b->Args({262144, 512, 2, head, 1});  // the AVX2 baseline kernel
  }
}

BENCHMARK(BM_Render)->Apply(Sizes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gaia
