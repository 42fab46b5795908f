#include "core/generator/neural/upfirdn.h"

#include <cmath>
#include <cstddef>

#include "core/util/parallel.h"

namespace gaia {

void FirAfterDeconv(const float* y, int h, int w, int c, float* tmp, float* out, ThreadPool* pool) {
  const int yh = 2 * h + 1, yw = 2 * w + 1;
  // Vertical: tmp[a, x] = Σ_u f[u]·y[a+u−1, x].
  ForChunks(pool, 2 * h, 8, [&](int begin, int end) {
    for (int a = begin; a < end; ++a) {
      float* dst = tmp + static_cast<size_t>(a) * yw * c;
      for (int i = 0; i < yw * c; ++i) dst[i] = 0.0f;
      for (int u = 0; u < 4; ++u) {
        const int row = a + u - 1;
        if (row < 0 || row >= yh) continue;
        const float* src = y + static_cast<size_t>(row) * yw * c;
        for (int i = 0; i < yw * c; ++i) dst[i] += kFirTaps[u] * src[i];
      }
    }
  });
  // Horizontal: out[a, b] = Σ_v f[v]·tmp[a, b+v−1].
  ForChunks(pool, 2 * h, 8, [&](int begin, int end) {
    for (int a = begin; a < end; ++a) {
      const float* src = tmp + static_cast<size_t>(a) * yw * c;
      float* dst = out + static_cast<size_t>(a) * 2 * w * c;
      for (int b = 0; b < 2 * w; ++b) {
        float* o = dst + static_cast<size_t>(b) * c;
        for (int k = 0; k < c; ++k) o[k] = 0.0f;
        for (int v = 0; v < 4; ++v) {
          const int col = b + v - 1;
          if (col < 0 || col >= yw) continue;
          const float* s = src + static_cast<size_t>(col) * c;
          for (int k = 0; k < c; ++k) o[k] += kFirTaps[v] * s[k];
        }
      }
    }
  });
}

void Upsample2d(const float* x, int h, int w, int c, float* out, ThreadPool* pool) {
  auto at = [&](int i, int j, int k) -> float {
    return (i < 0 || i >= h || j < 0 || j >= w) ? 0.0f : x[(static_cast<size_t>(i) * w + j) * c + k];
  };
  ForChunks(pool, 2 * h, 16, [&](int begin, int end) {
    for (int a = begin; a < end; ++a) {
      const int m = a / 2;
      const int m2 = a % 2 == 0 ? m - 1 : m + 1;  // the 1/4-weight neighbour row
      for (int b = 0; b < 2 * w; ++b) {
        const int n = b / 2;
        const int n2 = b % 2 == 0 ? n - 1 : n + 1;
        float* o = out + (static_cast<size_t>(a) * 2 * w + b) * c;
        for (int k = 0; k < c; ++k) {
          const float row_n = 0.75f * at(m, n, k) + 0.25f * at(m2, n, k);
          const float row_n2 = 0.75f * at(m, n2, k) + 0.25f * at(m2, n2, k);
          o[k] = 0.75f * row_n + 0.25f * row_n2;
        }
      }
    }
  });
}

bool IsStandardResampleFilter(std::span<const float> filter) {
  if (filter.size() != 16) return false;
  const float f[4] = {1, 3, 3, 1};
  for (int u = 0; u < 4; ++u) {
    for (int v = 0; v < 4; ++v) {
      if (std::abs(filter[u * 4 + v] - f[u] * f[v] / 64.0f) > 1e-7f) return false;
    }
  }
  return true;
}

}  // namespace gaia
