#include "core/generator/neural/condition_maps.h"

#include <algorithm>
#include <cmath>

namespace gaia {
namespace {

// One axis of torch's bilinear map (area_pixel_compute_source_index, align_corners False).
struct Tap {
  int i0, i1;
  float l1;
};

Tap SourceTap(int dst, int s, int r) {
  const float scale = static_cast<float>(s) / static_cast<float>(r);
  const float src = std::max(scale * (static_cast<float>(dst) + 0.5f) - 0.5f, 0.0f);
  const int i0 = static_cast<int>(src);
  return {i0, std::min(i0 + 1, s - 1), src - static_cast<float>(i0)};
}

}  // namespace

const float* ConditionMaps::at(int resolution) const {
  for (size_t k = 0; k < resolutions.size(); ++k) {
    if (resolutions[k] == resolution) return maps[k].data();
  }
  return nullptr;
}

void ResizeBilinear(const float* src, int s, int c, int r, float* out) {
  for (int y = 0; y < r; ++y) {
    const Tap ty = SourceTap(y, s, r);
    for (int x = 0; x < r; ++x) {
      const Tap tx = SourceTap(x, s, r);
      const float* p00 = src + (static_cast<size_t>(ty.i0) * s + tx.i0) * c;
      const float* p01 = src + (static_cast<size_t>(ty.i0) * s + tx.i1) * c;
      const float* p10 = src + (static_cast<size_t>(ty.i1) * s + tx.i0) * c;
      const float* p11 = src + (static_cast<size_t>(ty.i1) * s + tx.i1) * c;
      float* o = out + (static_cast<size_t>(y) * r + x) * c;
      for (int ch = 0; ch < c; ++ch) {
        o[ch] = (1.0f - ty.l1) * ((1.0f - tx.l1) * p00[ch] + tx.l1 * p01[ch]) +
                ty.l1 * ((1.0f - tx.l1) * p10[ch] + tx.l1 * p11[ch]);
      }
    }
  }
}

ConditionMaps MakeConditionMaps(const float* d, int s, int c) {
  ConditionMaps out;
  out.channels = c;
  for (int r = 4; r <= s; r *= 2) {
    std::vector<float> m(static_cast<size_t>(r) * r * c);
    ResizeBilinear(d, s, c, r, m.data());
    double mean = 0.0;
    for (float v : m) mean += v;
    mean /= static_cast<double>(m.size());
    double var = 0.0;
    for (float v : m) var += (v - mean) * (v - mean);
    const float inv_std = static_cast<float>(1.0 / std::sqrt(var / static_cast<double>(m.size()) + 1e-8));
    for (float& v : m) v *= inv_std;
    out.resolutions.push_back(r);
    out.maps.push_back(std::move(m));
  }
  return out;
}

}  // namespace gaia
