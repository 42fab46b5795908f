// Raw Gaussian outputs of one avatar frame (procedural head and generator, tracked-looking frames,
// one thread for the avatar): the encode cost per frame of each format and its bytes per frame
// (counter bytes_per_frame), at T = 256 and 512. Formats: 0 GAUSSIANS_F32, 1 GAUSSIANS_F16,
// 2 GAUSSIANS_Q (core/encode/gaussian_quantized.h), 3 RIG (core/rig/rig_frame.h: the parameters
// and the expression's change to the lift), 4 RIG of a stream without expression-dependent
// appearance (the parameters alone). Arguments: T, format, threads of the encode (GAUSSIANS_Q's
// parts run on a pool of that many; time is wall time, CPU time the caller's). RIG reports its
// static part's size (counter static_bytes, sent once).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_avatar_model.h"
#include "bench/bench_frames.h"
#include "core/avatar/avatar_model.h"
#include "core/encode/gaussian_buffer.h"
#include "core/encode/gaussian_quantized.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"

namespace gaia {
namespace {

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
    frames.push_back(avatar->Animate(TrackedBenchFrame(i)));
    canonical.push_back(avatar->canonical());
  }
  GaussianQuantizedEncoder quantized;
  RigFrameEncoder rig;
  const int expr_dim = model.head().n_expr;
  std::vector<FlameParams> params;
  for (int i = 0; i < kFrames; ++i) params.push_back(TrackedBenchFrame(i));
  std::string out;
  double bytes = 0;
  int64_t n = 0;
  for (auto _ : state) {
    const GaussianCloud& cloud = frames[n % kFrames];
    if (format >= 3) {
      const LiftedAttributes& current = format == 3 ? canonical[n % kFrames] : identity->lifted;
      rig.Encode(params[n % kFrames], expr_dim, current, identity->lifted, layout, n, out);
    } else if (format == 2) {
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
  if (format >= 3) {
    const std::string part = EncodeRigStatic({.head = &model.head(),
                                              .beta = identity->generated->beta,
                                              .rig = &model.rig(),
                                              .lifted = &identity->lifted,
                                              .dynamic_index = dynamic,
                                              .expr_dim = expr_dim,
                                              .camera = OrbitCamera(model.DefaultOrbit(0, 0), 512, 512)});
    state.counters["static_bytes"] = static_cast<double>(part.size());
  }
}
BENCHMARK(BM_GaussianEncode)
    ->ArgsProduct({{256, 512}, {0, 1, 2, 3, 4}, {1}})
    ->Args({256, 2, 2})
    ->Args({512, 2, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaia
