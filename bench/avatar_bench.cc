// The avatar's per-identity and per-frame costs on the procedural head: identity creation
// (procedural identity branch + lifting Ā), and one frame of LBS + expression + compose + lift +
// skin (Avatar::Animate), optionally followed by the 512² render on the same thread pool.
// Arguments: UV resolution T, threads.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench/bench_avatar_model.h"
#include "core/avatar/avatar_model.h"
#include "core/render/camera.h"
#include "core/render/renderer.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

IdentitySpec Spec(uint64_t seed) {
  IdentitySpec spec;
  spec.seed = seed;
  spec.beta = {0.8f, -0.4f, 0.2f, 0.5f, -0.3f};
  return spec;
}

// A tracked-looking frame: 50 expression components, jaw, neck, eyes, eyelids, translation.
FlameParams Frame(int i) {
  SplitMix64 rng(1000 + i);
  auto u = [&](double a) { return static_cast<float>(rng.Uniform(-a, a)); };
  FlameParams f;
  f.expr.resize(50);
  for (float& e : f.expr) e = u(1.0);
  f.jaw_pose = {static_cast<float>(rng.Uniform(0, 0.3)), 0, 0};
  f.rotation = {u(0.3), u(0.5), u(0.1)};
  f.neck_pose = {u(0.2), u(0.2), 0};
  f.eyes_pose = {u(0.2), u(0.3), 0, u(0.2), u(0.3), 0};
  f.eyelids = {static_cast<float>(rng.Uniform()), static_cast<float>(rng.Uniform())};
  f.translation = {u(0.01), u(0.01), u(0.01)};
  return f;
}

void BM_CreateIdentity(benchmark::State& state) {
  const AvatarModel& model = BenchAvatarModel(static_cast<int>(state.range(0)));
  ThreadPool pool(static_cast<int>(state.range(1)));
  uint64_t seed = 0;
  for (auto _ : state) {
    auto identity = model.NewIdentity(Spec(seed++), &pool);
    benchmark::DoNotOptimize(identity);
  }
  state.counters["gaussians"] = model.rig().size();
}
BENCHMARK(BM_CreateIdentity)->Args({256, 1})->Args({256, 2})->Args({512, 2})->Unit(benchmark::kMillisecond);

void BM_AvatarFrame(benchmark::State& state) {
  const AvatarModel& model = BenchAvatarModel(static_cast<int>(state.range(0)));
  ThreadPool pool(static_cast<int>(state.range(1)));
  const std::unique_ptr<Avatar> avatar_owner = model.NewAvatar(*model.NewIdentity(Spec(1), &pool), &pool);
  Avatar& avatar = *avatar_owner;
  std::vector<FlameParams> frames;
  for (int i = 0; i < 16; ++i) frames.push_back(Frame(i));
  AvatarTimings sum;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(avatar.Animate(frames[i++ % frames.size()]).positions.data());
    const AvatarTimings& t = avatar.timings();
    sum.lbs_ms += t.lbs_ms;
    sum.expression_ms += t.expression_ms;
    sum.compose_ms += t.compose_ms;
    sum.lift_ms += t.lift_ms;
    sum.skin_ms += t.skin_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["lbs_ms"] = sum.lbs_ms / n;
  state.counters["expression_ms"] = sum.expression_ms / n;
  state.counters["compose_ms"] = sum.compose_ms / n;
  state.counters["lift_ms"] = sum.lift_ms / n;
  state.counters["skin_ms"] = sum.skin_ms / n;
  state.counters["gaussians"] = model.rig().size();
}
BENCHMARK(BM_AvatarFrame)->Args({256, 1})->Args({256, 2})->Args({512, 1})->Args({512, 2})->Unit(benchmark::kMillisecond);

// Animate + render at 512² (the whole per-frame core work of a stream, before encoding).
void BM_AvatarFrameAndRender(benchmark::State& state) {
  const AvatarModel& model = BenchAvatarModel(static_cast<int>(state.range(0)));
  ThreadPool pool(2);
  const std::unique_ptr<Avatar> avatar = model.NewAvatar(*model.NewIdentity(Spec(1), &pool), &pool);
  Renderer renderer(&pool);
  OrbitParams orbit;
  orbit.radius = 1.45;
  orbit.target = Vec3d(0, -0.007, 0.004);
  const Camera camera = OrbitCamera(orbit, 512, 512);
  RenderOutput out;
  int i = 0;
  for (auto _ : state) {
    renderer.Render(avatar->Animate(Frame(i++ % 16)), camera, RenderOptions{}, out);
    benchmark::DoNotOptimize(out.rgb.data());
  }
}
BENCHMARK(BM_AvatarFrameAndRender)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaia
