#include "core/uv/bilinear.h"

#include <cmath>

namespace gaia {

BilinearTaps BilinearTapsAt(const Vec2d& uv_texels, int r) {
  const double x = uv_texels.x() - 0.5, y = uv_texels.y() - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  const double fx = x - x0, fy = y - y0;
  BilinearTaps taps;
  int k = 0;
  for (int di = 0; di < 2; ++di) {
    for (int dj = 0; dj < 2; ++dj, ++k) {
      const int i = static_cast<int>(y0) + di, j = static_cast<int>(x0) + dj;
      const double w = (di ? fy : 1.0 - fy) * (dj ? fx : 1.0 - fx);
      if (i < 0 || i >= r || j < 0 || j >= r) continue;
      taps.texel[k] = i * r + j;
      taps.weight[k] = static_cast<float>(w);
    }
  }
  return taps;
}

std::vector<BilinearTaps> BindingTaps(const UvBindings& bindings, int r) {
  std::vector<BilinearTaps> taps(bindings.size());
  const double scale = static_cast<double>(r) / bindings.resolution;
  for (int g = 0; g < bindings.size(); ++g) {
    const int i = bindings.texel[g] / bindings.resolution, j = bindings.texel[g] % bindings.resolution;
    taps[g] = BilinearTapsAt(Vec2d((j + 0.5) * scale, (i + 0.5) * scale), r);
  }
  return taps;
}

float SampleBilinearReference(const std::vector<float>& map, int r, int channels, int channel,
                              const Vec2d& uv) {
  const double x = uv.x() * r - 0.5, y = uv.y() * r - 0.5;
  const int j0 = static_cast<int>(std::floor(x)), i0 = static_cast<int>(std::floor(y));
  double sum = 0;
  for (int i = i0; i <= i0 + 1; ++i) {
    for (int j = j0; j <= j0 + 1; ++j) {
      if (i < 0 || i >= r || j < 0 || j >= r) continue;
      const double w = (1.0 - std::abs(y - i)) * (1.0 - std::abs(x - j));
      sum += w * map[(static_cast<size_t>(i) * r + j) * channels + channel];
    }
  }
  return static_cast<float>(sum);
}

}  // namespace gaia
