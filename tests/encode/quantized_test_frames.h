// File: quantized_test_frames.h
//
// GAUSSIANS_Q test inputs shared by the encoder's tests, the Python snippet's (docs/clients.md)
// and the JavaScript decoder's (web/gaussians_q.js): random unit rotations, a small random frame
// on a UV grid with gaps, and an avatar's identity lift as the static part's cloud.
//
//   const QuantizedTestFrame f = RandomQuantizedTestFrame();
//   encoder.Encode(f.frame, CanonicalOf(f.current), CanonicalOf(f.canonical), f.layout(), 314, payload);
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/encode/gaussian_quantized.h"
#include "core/head/flame_params.h"
#include "core/render/sh_rotation.h"
#include "core/util/rng.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {

inline Eigen::Quaternionf RandomRotation(SplitMix64& rng) {
  return Eigen::Quaternionf(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                            static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()))
      .normalized();
}

// q as (w, x, y, z) at `out`.
inline void StoreRotation(const Eigen::Quaternionf& q, float* out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

// The avatar frame these tests encode: an expression, the head turned by `yaw` rad, the jaw open
// by 0.2 rad.
inline FlameParams TurnedExpressiveFrame(float yaw) {
  FlameParams params;
  params.expr = {0.8f, -0.6f, 0.4f};
  params.rotation = {0.0f, yaw, 0.0f};
  params.jaw_pose = {0.2f, 0, 0};
  return params;
}

struct QuantizedTestFrame {
  GaussianCloud canonical;  // the identity (the static part)
  GaussianCloud current;    // the frame's canonical attributes
  GaussianCloud frame;      // the skinned frame: every Gaussian turned (band 1 with it) and moved
  std::vector<int> texel, dynamic_index;
  GaussianQuantizedLayout layout() const { return {32, texel, dynamic_index}; }
};

// 700 random Gaussians on a 32 × 32 grid with gaps (rows, columns and runs of every kind of
// neighbour), a quarter of them dynamic; half of those change opacity, x scale and DC colour (the
// other half and the other channels stay the identity's); random positions (their residuals need
// escapes) and skinning rotations.
inline QuantizedTestFrame RandomQuantizedTestFrame() {
  const int n = 700;
  SplitMix64 rng(11);
  QuantizedTestFrame f;
  f.canonical.Resize(n, 1);
  std::vector<int>& dynamic = f.dynamic_index;
  for (int g = 0; g < n; ++g) {
    StoreRotation(RandomRotation(rng), f.canonical.rotations.data() + 4 * g);
    for (int i = 0; i < 3; ++i) f.canonical.scales[3 * g + i] = static_cast<float>(std::exp(rng.Uniform(-7, -3)));
    f.canonical.opacities[g] = static_cast<float>(rng.Uniform());
    for (int i = 0; i < 12; ++i) f.canonical.sh[12 * g + i] = static_cast<float>(rng.Uniform(-1, 1));
    if (g % 4 == 1) dynamic.push_back(g);
  }
  f.current = f.canonical;
  for (size_t i = 0; i < dynamic.size(); i += 2) {
    const int g = dynamic[i];
    f.current.opacities[g] = static_cast<float>(rng.Uniform());
    f.current.scales[3 * g] *= static_cast<float>(rng.Uniform(0.5, 2));
    for (int c = 0; c < 3; ++c) f.current.sh[12 * g + c] = static_cast<float>(rng.Uniform(-1, 1));
  }
  f.frame = f.current;
  for (float& p : f.frame.positions) p = static_cast<float>(rng.Uniform(-0.3, 0.3));
  for (int g = 0; g < n; ++g) {
    const float* q_t = f.canonical.rotations.data() + 4 * g;
    const Eigen::Quaternionf r = RandomRotation(rng);
    StoreRotation(r * Eigen::Quaternionf(q_t[0], q_t[1], q_t[2], q_t[3]), f.frame.rotations.data() + 4 * g);
    RotateShBand1(r.toRotationMatrix(), f.current.sh.data() + 12 * g, f.frame.sh.data() + 12 * g);
  }
  for (int t = 0; static_cast<int>(f.texel.size()) < n; ++t) {
    if (t % 7 != 3 && t % 11 != 5) f.texel.push_back(t);
  }
  return f;
}

// The identity's lift as a cloud (positions zero): what the static part carries.
inline GaussianCloud IdentityCanonical(const TestPipeline& p) {
  GaussianCloud canonical(static_cast<int>(p.identity->lifted.opacities.size()), 1);
  canonical.rotations = p.identity->lifted.rotations;
  canonical.scales = p.identity->lifted.scales;
  canonical.opacities = p.identity->lifted.opacities;
  canonical.sh = p.identity->lifted.sh;
  return canonical;
}

// The stream's layout of `p`'s rig.
inline GaussianQuantizedLayout RigLayout(const TestPipeline& p) {
  return {p.rig->bindings->resolution, p.rig->bindings->texel, p.rig->expression_gaussians};
}

}  // namespace gaia
