#include "core/generator/procedural/value_noise.h"

#include <cmath>

namespace gaia {
namespace {

uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

float Quintic(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

}  // namespace

float ValueNoise::Lattice(int x, int y, int z) const {
  uint64_t h = seed_ * 0x9E3779B97F4A7C15ull;
  h = Mix(h ^ static_cast<uint32_t>(x));
  h = Mix(h ^ (static_cast<uint64_t>(static_cast<uint32_t>(y)) << 21));
  h = Mix(h ^ (static_cast<uint64_t>(static_cast<uint32_t>(z)) << 42));
  return static_cast<float>(h >> 40) * (2.0f / 16777216.0f) - 1.0f;
}

float ValueNoise::At(const Vec3f& p) const {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  const float u = Quintic(p.x() - fx), v = Quintic(p.y() - fy), w = Quintic(p.z() - fz);
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float x00 = lerp(Lattice(x, y, z), Lattice(x + 1, y, z), u);
  const float x10 = lerp(Lattice(x, y + 1, z), Lattice(x + 1, y + 1, z), u);
  const float x01 = lerp(Lattice(x, y, z + 1), Lattice(x + 1, y, z + 1), u);
  const float x11 = lerp(Lattice(x, y + 1, z + 1), Lattice(x + 1, y + 1, z + 1), u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

float ValueNoise::Fbm(const Vec3f& p, int octaves) const {
  float sum = 0, norm = 0, amplitude = 1;
  Vec3f q = p;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * At(q);
    norm += amplitude;
    amplitude *= 0.5f;
    q = q * 2.0f + Vec3f(17.3f, 5.1f, 9.7f);
  }
  return sum / norm;
}

}  // namespace gaia
