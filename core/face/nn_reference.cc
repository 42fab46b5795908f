#include "core/face/nn_reference.h"

#include <algorithm>
#include <cmath>

namespace gaia {

SamePadding SamePaddingFor(int in, int kernel, int stride) {
  const int out = (in + stride - 1) / stride;
  const int total = std::max((out - 1) * stride + kernel - in, 0);
  return {out, total / 2, total - total / 2};
}

FeatureMap Conv2d(const FeatureMap& x, std::span<const float> filters, int kh, int kw, int out_channels, int stride) {
  const SamePadding py = SamePaddingFor(x.height, kh, stride), px = SamePaddingFor(x.width, kw, stride);
  FeatureMap y(py.out, px.out, out_channels);
  for (int oy = 0; oy < y.height; ++oy) {
    for (int ox = 0; ox < y.width; ++ox) {
      float* acc = y.pixel(oy, ox);
      for (int ky = 0; ky < kh; ++ky) {
        const int iy = oy * stride - py.before + ky;
        if (iy < 0 || iy >= x.height) continue;
        for (int kx = 0; kx < kw; ++kx) {
          const int ix = ox * stride - px.before + kx;
          if (ix < 0 || ix >= x.width) continue;
          for (int ci = 0; ci < x.channels; ++ci) {
            const float v = x.at(iy, ix, ci);
            const float* w = &filters[((static_cast<size_t>(ky) * kw + kx) * x.channels + ci) * out_channels];
            for (int co = 0; co < out_channels; ++co) acc[co] += v * w[co];
          }
        }
      }
    }
  }
  return y;
}

FeatureMap DepthwiseConv2d(const FeatureMap& x, std::span<const float> filters, int kh, int kw, int stride) {
  const SamePadding py = SamePaddingFor(x.height, kh, stride), px = SamePaddingFor(x.width, kw, stride);
  FeatureMap y(py.out, px.out, x.channels);
  for (int oy = 0; oy < y.height; ++oy) {
    for (int ox = 0; ox < y.width; ++ox) {
      float* acc = y.pixel(oy, ox);
      for (int ky = 0; ky < kh; ++ky) {
        const int iy = oy * stride - py.before + ky;
        if (iy < 0 || iy >= x.height) continue;
        for (int kx = 0; kx < kw; ++kx) {
          const int ix = ox * stride - px.before + kx;
          if (ix < 0 || ix >= x.width) continue;
          const float* v = x.pixel(iy, ix);
          const float* w = &filters[(static_cast<size_t>(ky) * kw + kx) * x.channels];
          for (int c = 0; c < x.channels; ++c) acc[c] += v[c] * w[c];
        }
      }
    }
  }
  return y;
}

FeatureMap PointwiseConv2d(const FeatureMap& x, std::span<const float> filters, int out_channels) {
  FeatureMap y(x.height, x.width, out_channels);
  for (int p = 0; p < x.height * x.width; ++p) {
    const float* v = &x.values[static_cast<size_t>(p) * x.channels];
    float* acc = &y.values[static_cast<size_t>(p) * out_channels];
    for (int ci = 0; ci < x.channels; ++ci) {
      const float* w = &filters[static_cast<size_t>(ci) * out_channels];
      for (int co = 0; co < out_channels; ++co) acc[co] += v[ci] * w[co];
    }
  }
  return y;
}

void AddBias(FeatureMap& x, std::span<const float> bias) {
  for (size_t i = 0; i < x.values.size(); ++i) x.values[i] += bias[i % x.channels];
}

void BatchNorm(FeatureMap& x, const BatchNormParams& bn) {
  std::vector<float> norm(x.channels);
  for (int c = 0; c < x.channels; ++c) norm[c] = std::sqrt(bn.variance[c] + bn.epsilon);
  for (size_t i = 0; i < x.values.size(); ++i) {
    const size_t c = i % x.channels;
    x.values[i] = bn.offset[c] + (x.values[i] - bn.mean[c]) * bn.scale[c] / norm[c];
  }
}

void Relu(FeatureMap& x) {
  for (float& v : x.values) v = std::max(v, 0.0f);
}

void Relu6(FeatureMap& x) {
  for (float& v : x.values) v = std::clamp(v, 0.0f, 6.0f);
}

FeatureMap Add(const FeatureMap& a, const FeatureMap& b) {
  FeatureMap y = FeatureMap::Uninitialized(a.height, a.width, a.channels);
  for (size_t i = 0; i < y.values.size(); ++i) y.values[i] = a.values[i] + b.values[i];
  return y;
}

FeatureMap AvgPool(const FeatureMap& x, int k, int stride) {
  FeatureMap y((x.height - k) / stride + 1, (x.width - k) / stride + 1, x.channels);
  for (int oy = 0; oy < y.height; ++oy) {
    for (int ox = 0; ox < y.width; ++ox) {
      for (int c = 0; c < x.channels; ++c) {
        float sum = 0;
        for (int ky = 0; ky < k; ++ky) {
          for (int kx = 0; kx < k; ++kx) sum += x.at(oy * stride + ky, ox * stride + kx, c);
        }
        y.at(oy, ox, c) = sum / static_cast<float>(k * k);
      }
    }
  }
  return y;
}

std::vector<float> FullyConnected(std::span<const float> x, std::span<const float> weights, std::span<const float> bias) {
  const size_t n = bias.size();
  std::vector<float> y(n, 0.0f);
  for (size_t i = 0; i < x.size(); ++i) {
    for (size_t o = 0; o < n; ++o) y[o] += x[i] * weights[i * n + o];
  }
  for (size_t o = 0; o < n; ++o) y[o] += bias[o];
  return y;
}

}  // namespace gaia
