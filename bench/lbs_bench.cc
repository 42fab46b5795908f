// LBS for one frame: FLAME-sized synthetic model (5023 vertices, 300 shape + 100 expression,
// dense bases) and the procedural head, through the fast LbsEngine and the double reference.
#include <benchmark/benchmark.h>

#include "core/head/lbs.h"
#include "core/head/procedural_head.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

// Random FLAME-shaped model: values are irrelevant to the cost, sizes are FLAME's.
HeadModel FlameSizedModel() {
  constexpr int kV = 5023, kF = 9976;
  SplitMix64 rng(7);
  HeadModel m;
  m.name = "flame-sized";
  m.n_shape = kFlameShapeDim;
  m.n_expr = kFlameExprDim;
  auto fill = [&](auto& mat, int rows, int cols, double scale) {
    mat.resize(rows, cols);
    for (Eigen::Index i = 0; i < mat.size(); ++i) mat.data()[i] = static_cast<float>(scale * rng.Normal());
  };
  fill(m.v_template, kV, 3, 0.1);
  fill(m.shapedirs, m.n_shape + m.n_expr, 3 * kV, 1e-3);
  fill(m.posedirs, kNumPoseFeatures, 3 * kV, 1e-3);
  m.j_regressor.setConstant(kNumJoints, kV, 1.0f / kV);
  m.weights.setZero(kV, kNumJoints);
  for (int v = 0; v < kV; ++v) {
    const int j = static_cast<int>(rng.NextU64() % kNumJoints);
    m.weights(v, j) = 0.6f;
    m.weights(v, (j + 1) % kNumJoints) = 0.4f;
  }
  m.faces.setZero(kF, 3);
  m.uv.setZero(1, 2);
  m.uv_faces.setZero(kF, 3);
  fill(m.l_eyelid, kV, 3, 1e-3);
  fill(m.r_eyelid, kV, 3, 1e-3);
  return m;
}

const HeadModel& FlameSized() {
  static const HeadModel* m = new HeadModel(FlameSizedModel());
  return *m;
}

// A tracked frame: every β and ψ component nonzero, all joints rotated, eyelids half closed.
FlameParams FullFrame(uint64_t seed) {
  SplitMix64 rng(seed);
  FlameParams p;
  for (int i = 0; i < kFlameShapeDim; ++i) p.shape.push_back(static_cast<float>(rng.Normal()));
  for (int i = 0; i < kFlameExprDim; ++i) p.expr.push_back(static_cast<float>(rng.Normal()));
  for (auto* a : {&p.rotation, &p.neck_pose, &p.jaw_pose}) {
    for (float& x : *a) x = static_cast<float>(0.3 * rng.Normal());
  }
  for (float& x : p.eyes_pose) x = static_cast<float>(0.2 * rng.Normal());
  p.eyelids = {0.5f, 0.5f};
  p.translation = {0.01f, -0.02f, 0.3f};
  return p;
}

// Poses alternating frames a, b, a, b, ...
void AlternateFrames(benchmark::State& state, const HeadModel& model, const FlameParams& a,
                     const FlameParams& b) {
  LbsEngine lbs(model);
  PosedHead out;
  bool flip = false;
  for (auto _ : state) {
    lbs.Pose(flip ? a : b, out);
    flip = !flip;
    benchmark::DoNotOptimize(out.vertices.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// Every frame has a new β: the whole 400-component blend is recomputed.
void BM_LbsFullFrame(benchmark::State& state, const HeadModel& model) {
  AlternateFrames(state, model, FullFrame(1), FullFrame(2));
}

// Streaming: β fixed (the identity part is cached), ψ and pose change every frame.
void BM_LbsStreamingFrame(benchmark::State& state, const HeadModel& model) {
  FlameParams b = FullFrame(2);
  b.shape = FullFrame(1).shape;
  AlternateFrames(state, model, FullFrame(1), b);
}

void BM_LbsReference(benchmark::State& state, const HeadModel& model) {
  const FlameParams p = FullFrame(1);
  for (auto _ : state) {
    PosedHead out = PoseHeadReference(model, p);
    benchmark::DoNotOptimize(out.vertices.data());
  }
}

void BM_BuildProceduralHead(benchmark::State& state) {
  for (auto _ : state) {
    HeadModel m = BuildProceduralHead();
    benchmark::DoNotOptimize(m.shapedirs.data());
  }
}

BENCHMARK_CAPTURE(BM_LbsFullFrame, flame_5023, FlameSized())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LbsStreamingFrame, flame_5023, FlameSized())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LbsReference, flame_5023, FlameSized())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LbsFullFrame, procedural, ProceduralHead())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LbsStreamingFrame, procedural, ProceduralHead())->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildProceduralHead)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaia
