// The client side of RIG (core/rig/rig_animator.h), what `gaia-client replay --format rig
// --render-local` does per frame: decode the frame and animate the identity (LBS, the dynamic
// Gaussians' lift, skinning), then draw it with the splatting renderer. Procedural head and
// generator, the Gaussian-buffer benchmark's frames. Arguments: T, image side (0: animate only),
// threads (the animator's pool and the renderer's).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "bench/bench_avatar_model.h"
#include "bench/bench_frames.h"
#include "core/render/renderer.h"
#include "core/rig/rig_animator.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"

namespace gaia {
namespace {

constexpr int kFrames = 8;

void BM_RigAnimateRender(benchmark::State& state) {
  const AvatarModel& model = BenchAvatarModel(static_cast<int>(state.range(0)));
  const int side = static_cast<int>(state.range(1));
  ThreadPool server_pool(1);
  ThreadPool pool(static_cast<int>(state.range(2)));
  IdentitySpec spec;
  spec.seed = 1;
  spec.beta = {0.8f, -0.4f, 0.2f};
  const std::shared_ptr<const Identity> identity = *model.NewIdentity(spec, &server_pool);
  const std::unique_ptr<Avatar> avatar = model.NewAvatar(identity, &server_pool);
  const AvatarRig& rig = model.rig();
  const int expr_dim = model.head().n_expr;
  const Camera camera = OrbitCamera(model.DefaultOrbit(0, 0), std::max(side, 16), std::max(side, 16));
  auto part = DecodeRigStatic(EncodeRigStatic({.head = &model.head(),
                                               .beta = identity->generated->beta,
                                               .rig = &rig,
                                               .lifted = &identity->lifted,
                                               .dynamic_index = rig.expression_gaussians,
                                               .expr_dim = expr_dim,
                                               .camera = camera}));
  RigFrameEncoder encoder;
  std::vector<std::string> frames(kFrames);
  for (int i = 0; i < kFrames; ++i) {
    const FlameParams params = TrackedBenchFrame(i);
    avatar->Animate(params);
    encoder.Encode(params, expr_dim, avatar->canonical(), identity->lifted,
                   {rig.bindings->resolution, rig.bindings->texel, rig.expression_gaussians}, i, frames[i]);
  }
  RigAnimator animator(*part, &pool);
  Renderer renderer(&pool);
  RenderOutput image;
  int64_t n = 0;
  for (auto _ : state) {
    if (!animator.Apply(frames[n % kFrames]).ok()) state.SkipWithError("RIG frame did not apply");
    if (side > 0) renderer.Render(animator.cloud(), camera, {}, image);
    ++n;
    benchmark::DoNotOptimize(animator.cloud().positions.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  state.counters["gaussians"] = rig.size();
}
BENCHMARK(BM_RigAnimateRender)
    ->ArgsProduct({{256}, {0, 512}, {1, 2}})
    ->Args({512, 0, 2})
    ->Args({512, 512, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaia
