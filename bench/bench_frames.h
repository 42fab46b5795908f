// File: bench_frames.h — tracked-looking FLAME frames for the avatar-output benchmarks: 50 ψ,
// an open-ish jaw, a turned head and neck, drawn from frame i's own seed.
#pragma once

#include "core/head/flame_params.h"
#include "core/util/rng.h"

namespace gaia {

inline FlameParams TrackedBenchFrame(int i) {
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

}  // namespace gaia
