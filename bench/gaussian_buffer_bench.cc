// Raw Gaussian outputs of one avatar frame (procedural head and generator, tracked-looking frames,
// one thread for the avatar): the encode cost per frame of each format and its bytes per frame
// (counter bytes_per_frame), at T = 256 and 512. Formats: 0 GAUSSIANS_F32, 1 GAUSSIANS_F16,
// 2 GAUSSIANS_Q (core/encode/gaussian_quantized.h). Arguments: T, format, threads of the encode
// (GAUSSIANS_Q's parts run on a pool of that many; time is wall time, CPU time the caller's).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_avatar_model.h"
#include "core/avatar/avatar_model.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

FlameParams Frame(int i) {
  SplitMix64 rng(2000 + i);
  auto u = [&](double a) { return static_cast<float>(rng.Uniform(-a, a)); };
  FlameParams f;
  f.expr.resize(50);
  for (float& e : f.expr) e = u(1.0);
  f.jaw_pose = {static_cast<float>(rng.Uniform(0, 0.3)), 0, 0};
  f.rotation = {u(0.3), u(0.5), u(0.1)};
  f.neck_pose = {u(0.2), u(0.2), 0};
  return f;
}

constexpr int kFrames = 8;

void BM_GaussianEncode(benchmark::State& state) {
  const AvatarModel& model = BenchAvatarModel(static_cast<int>(state.range(0)));
  const int format = static_cast<int>(state.range(1));
  ThreadPool pool(1);
  ThreadPool encode_pool(static_cast<int>(state.range(2)));
  IdentitySpec spec;
  spec.seed = 1;
  spec.beta = {0.8f, -0.4f, 0.2f};
  const std::shared_ptr<const Identity> identity = *model.NewIdentity(spec, &pool);
  const std::unique_ptr<Avatar> avatar = model.NewAvatar(identity, &pool);
  const std::vector<int>& dynamic = model.rig().expression_gaussians;
  const GaussianQuantizedLayout layout{model.rig().bindings->resolution, model.rig().bindings->texel, dynamic};
  std::vector<GaussianCloud> frames;
  std::vector<LiftedAttributes> canonical;
  for (int i = 0; i < kFrames; ++i) {
    frames.push_back(avatar->Animate(Frame(i)));
    canonical.push_back(avatar->canonical());
  }
  GaussianQuantizedEncoder quantized;
  std::string out;
  double bytes = 0;
  int64_t n = 0;
  for (auto _ : state) {
    const GaussianCloud& cloud = frames[n % kFrames];
    if (format == 2) {
      quantized.Encode(cloud, CanonicalOf(canonical[n % kFrames]), CanonicalOf(identity->lifted), layout, n, out,
                       state.range(2) > 1 ? &encode_pool : nullptr);
    } else {
      EncodeGaussianDynamic(cloud, dynamic, n, format == 0 ? GaussianDType::kF32 : GaussianDType::kF16, out);
    }
    bytes += static_cast<double>(out.size());
    ++n;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes_per_frame"] = bytes / static_cast<double>(n);
  state.counters["gaussians"] = model.rig().size();
  state.counters["dynamic"] = static_cast<double>(dynamic.size());
}
BENCHMARK(BM_GaussianEncode)
    ->ArgsProduct({{256, 512}, {0, 1, 2}, {1}})
    ->Args({256, 2, 2})
    ->Args({512, 2, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaia
