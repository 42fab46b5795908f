// File: avatar_test_support.h — a small avatar pipeline for tests (rig, procedural generator,
// pool, identity) and random frames.
#pragma once

#include <algorithm>
#include <memory>

#include "core/avatar/avatar.h"
#include "core/uv/avatar_rig.h"
#include "core/avatar/identity.h"
#include "core/generator/procedural_generator.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {

struct TestPipeline {
  std::shared_ptr<const AvatarRig> rig;
  std::unique_ptr<ProceduralGenerator> generator;
  std::unique_ptr<ThreadPool> pool;
  std::shared_ptr<const Identity> identity;

  std::unique_ptr<Avatar> NewAvatar(SkinningOptions options = {}) const {
    return std::make_unique<Avatar>(rig, identity, *generator, pool.get(), options);
  }
};

inline TestPipeline MakePipeline(std::shared_ptr<const HeadModel> head, int t, uint64_t seed,
                                 int threads = 2, std::vector<float> beta = {0.8f, -0.5f, 0.3f}) {
  TestPipeline p;
  auto rig = BuildAvatarRig(std::move(head), t, t);
  EXPECT_TRUE(rig.ok()) << rig.status();
  p.rig = *rig;
  p.generator = std::make_unique<ProceduralGenerator>(p.rig);
  p.pool = std::make_unique<ThreadPool>(threads);
  IdentitySpec spec;
  spec.seed = seed;
  spec.beta = std::move(beta);
  auto identity = CreateIdentity(*p.rig, *p.generator, spec, p.pool.get());
  EXPECT_TRUE(identity.ok()) << identity.status();
  p.identity = *identity;
  return p;
}

// δA of a fresh expression branch of p's identity for `frame` posed as `posed`; `fill` prefills
// the maps (NaN shows what the branch did not write).
inline AttributeMaps RunExpressionBranch(const TestPipeline& p, const FlameParams& frame, const PosedHead& posed,
                                         float fill = 0.0f) {
  auto branch = p.generator->NewExpressionBranch(p.identity->generated);
  AttributeMaps delta(p.rig->map_resolution());
  std::fill(delta.values.begin(), delta.values.end(), fill);
  ExpressionInput input;
  input.expr = frame.expr;
  input.jaw_pose = frame.jaw_pose;
  input.eyelids = frame.eyelids;
  input.posed = &posed;
  branch->Generate(input, delta);
  return delta;
}

// A frame with every pose part nonzero (random within plausible ranges).
inline FlameParams RandomFrame(SplitMix64& rng, const HeadModel& head) {
  auto u = [&](double a) { return static_cast<float>(rng.Uniform(-a, a)); };
  FlameParams f;
  f.expr.resize(std::min(head.n_expr, 20));
  for (float& e : f.expr) e = u(1.5);
  f.eyelids = {static_cast<float>(rng.Uniform()), static_cast<float>(rng.Uniform())};
  f.rotation = {u(0.6), u(0.8), u(0.3)};
  f.neck_pose = {u(0.3), u(0.3), u(0.2)};
  f.jaw_pose = {static_cast<float>(rng.Uniform(0, 0.35)), u(0.05), u(0.05)};
  f.eyes_pose = {u(0.3), u(0.4), 0, u(0.3), u(0.4), 0};
  f.translation = {u(0.05), u(0.05), u(0.05)};
  return f;
}

}  // namespace gaia
