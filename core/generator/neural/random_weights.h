// File: random_weights.h
//
// A weight file in GAIA's neural layout (docs/neural.md) with random weights, for running the
// neural generator end to end without a trained checkpoint (its output is noise) and for
// benchmarks: conv/FC weights N(0, 1) from the seeded SplitMix64, biases 0, affine biases 1,
// noise strengths 0, w_avg 0, and zero-initialised output convolutions (GAIA Sec. 3.5.2), as a
// freshly initialised network has them.
//
//   std::string bytes = RandomNeuralWeights({.resolution = 256, .expression = "fork"});
#pragma once

#include <cstdint>
#include <string>

namespace gaia {

struct RandomNeuralConfig {
  int resolution = 256;          // T
  int channel_base = 32768;
  int channel_max = 512;
  int z_dim = 512, w_dim = 512;
  int map_layers = 2;            // EG3D/GGHead
  int camera_dim = 25, beta_dim = 0;
  std::string expression = "none";  // none | full | fork
  int fork_resolution = 64;
  int expr_dim = 50;
  uint64_t seed = 0;
};

// The serialized safetensors file.
std::string RandomNeuralWeights(const RandomNeuralConfig& config);

}  // namespace gaia
