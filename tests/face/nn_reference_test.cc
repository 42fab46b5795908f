// The reference ops of the face nets against independent double-precision evaluations written
// from TensorFlow's definitions (an explicitly zero-padded input for 'same'), on random maps.
#include "core/face/nn_reference.h"

#include <cmath>

#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

FeatureMap RandomMap(int h, int w, int c, uint64_t seed) {
  SplitMix64 rng(seed);
  FeatureMap x(h, w, c);
  for (float& v : x.values) v = static_cast<float>(rng.Uniform(-1, 1));
  return x;
}

std::vector<float> RandomValues(size_t n, uint64_t seed, double lo = -1, double hi = 1) {
  SplitMix64 rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

// x zero-padded the way TensorFlow's 'same' does: before = ⌊total / 2⌋ with total =
// max((⌈in / s⌉ − 1)·s + k − in, 0), written out independently of SamePaddingFor.
struct Padded {
  std::vector<double> values;
  int height, width, channels, top, left;
  double at(int y, int x, int c) const { return values[(static_cast<size_t>(y) * width + x) * channels + c]; }
};

Padded PadSame(const FeatureMap& x, int k, int stride) {
  const auto before = [&](int in) {
    const int out = static_cast<int>(std::ceil(static_cast<double>(in) / stride));
    return std::max((out - 1) * stride + k - in, 0) / 2;
  };
  Padded p{{}, x.height + 2 * k, x.width + 2 * k, x.channels, before(x.height), before(x.width)};
  p.values.assign(static_cast<size_t>(p.height) * p.width * p.channels, 0.0);
  for (int y = 0; y < x.height; ++y) {
    for (int xx = 0; xx < x.width; ++xx) {
      for (int c = 0; c < x.channels; ++c) {
        p.values[(static_cast<size_t>(y + p.top) * p.width + xx + p.left) * p.channels + c] = x.at(y, xx, c);
      }
    }
  }
  return p;
}

void ExpectClose(const FeatureMap& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.values.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got.values[i], want[i], tol) << "at " << i;
}

TEST(FaceNnReference, SamePaddingIsTensorFlows) {
  const struct {
    int in, k, s, out, before, after;
  } cases[] = {{512, 3, 2, 256, 0, 1}, {7, 3, 1, 7, 1, 1}, {5, 3, 2, 3, 1, 1}, {6, 1, 1, 6, 0, 0},
               {1, 3, 2, 1, 1, 1},     {2, 3, 2, 1, 0, 1}, {112, 3, 2, 56, 0, 1}};
  for (const auto& c : cases) {
    const SamePadding p = SamePaddingFor(c.in, c.k, c.s);
    EXPECT_EQ(p.out, c.out) << c.in << " " << c.k << " " << c.s;
    EXPECT_EQ(p.before, c.before) << c.in << " " << c.k << " " << c.s;
    EXPECT_EQ(p.after, c.after) << c.in << " " << c.k << " " << c.s;
  }
}

TEST(FaceNnReference, Conv2dMatchesTheDefinition) {
  for (const int stride : {1, 2}) {
    for (const int k : {1, 3}) {
      const FeatureMap x = RandomMap(9, 8, 5, 11 + stride + k);
      const int cout = 7;
      const std::vector<float> w = RandomValues(static_cast<size_t>(k) * k * 5 * cout, 3);
      const FeatureMap y = Conv2d(x, w, k, k, cout, stride);
      const Padded p = PadSame(x, k, stride);
      ASSERT_EQ(y.height, (9 + stride - 1) / stride);
      ASSERT_EQ(y.width, (8 + stride - 1) / stride);
      std::vector<double> want;
      for (int oy = 0; oy < y.height; ++oy) {
        for (int ox = 0; ox < y.width; ++ox) {
          for (int co = 0; co < cout; ++co) {
            double sum = 0;
            for (int ky = 0; ky < k; ++ky) {
              for (int kx = 0; kx < k; ++kx) {
                for (int ci = 0; ci < 5; ++ci) {
                  sum += p.at(oy * stride + ky, ox * stride + kx, ci) * w[((ky * k + kx) * 5 + ci) * cout + co];
                }
              }
            }
            want.push_back(sum);
          }
        }
      }
      ExpectClose(y, want, 1e-5);
    }
  }
}

TEST(FaceNnReference, DepthwiseAndPointwiseMatchTheDefinition) {
  for (const int stride : {1, 2}) {
    const FeatureMap x = RandomMap(10, 7, 6, 21 + stride);
    const std::vector<float> w = RandomValues(3 * 3 * 6, 4);
    const FeatureMap y = DepthwiseConv2d(x, w, 3, 3, stride);
    const Padded p = PadSame(x, 3, stride);
    std::vector<double> want;
    for (int oy = 0; oy < y.height; ++oy) {
      for (int ox = 0; ox < y.width; ++ox) {
        for (int c = 0; c < 6; ++c) {
          double sum = 0;
          for (int ky = 0; ky < 3; ++ky) {
            for (int kx = 0; kx < 3; ++kx) sum += p.at(oy * stride + ky, ox * stride + kx, c) * w[(ky * 3 + kx) * 6 + c];
          }
          want.push_back(sum);
        }
      }
    }
    ExpectClose(y, want, 1e-5);
  }
  const FeatureMap x = RandomMap(4, 3, 5, 31);
  const std::vector<float> w = RandomValues(5 * 9, 5);
  const FeatureMap y = PointwiseConv2d(x, w, 9);
  EXPECT_EQ(y.channels, 9);
  std::vector<double> want;
  for (int i = 0; i < 12; ++i) {
    for (int co = 0; co < 9; ++co) {
      double sum = 0;
      for (int ci = 0; ci < 5; ++ci) sum += static_cast<double>(x.values[i * 5 + ci]) * w[ci * 9 + co];
      want.push_back(sum);
    }
  }
  ExpectClose(y, want, 1e-5);
  // A 1×1 conv2d is the pointwise conv, to the bit (both sum over c_in in order).
  EXPECT_EQ(Conv2d(x, w, 1, 1, 9, 1).values, y.values);
}

TEST(FaceNnReference, ElementwiseOpsPoolAndFullyConnected) {
  FeatureMap x = RandomMap(7, 7, 4, 41);
  for (float& v : x.values) v *= 8;  // spans below 0 and above 6
  const std::vector<float> bias = {0.5f, -1, 2, 0};
  FeatureMap b = x;
  AddBias(b, bias);
  FeatureMap r = b, r6 = b;
  Relu(r);
  Relu6(r6);
  for (size_t i = 0; i < x.values.size(); ++i) {
    ASSERT_EQ(b.values[i], x.values[i] + bias[i % 4]);
    ASSERT_EQ(r.values[i], std::max(b.values[i], 0.0f));
    ASSERT_EQ(r6.values[i], std::min(std::max(b.values[i], 0.0f), 6.0f));
  }
  const FeatureMap sum = Add(x, b);
  for (size_t i = 0; i < x.values.size(); ++i) ASSERT_EQ(sum.values[i], x.values[i] + b.values[i]);

  const std::vector<float> mean = {0.1f, -0.2f, 0.3f, 0}, var = {1, 0.5f, 2, 1e-30f}, offset = {1, 2, 3, 4},
                           scale = {2, 1, 0.5f, 3};
  FeatureMap n = x;
  BatchNorm(n, {mean, var, offset, scale, 1e-3f});
  for (size_t i = 0; i < x.values.size(); ++i) {
    const size_t c = i % 4;
    ASSERT_NEAR(n.values[i], offset[c] + (x.values[i] - mean[c]) * scale[c] / std::sqrt(var[c] + 1e-3), 1e-4);
  }

  const FeatureMap pooled = AvgPool(x, 7, 2);
  ASSERT_EQ(pooled.height, 1);
  ASSERT_EQ(pooled.width, 1);
  for (int c = 0; c < 4; ++c) {
    double s = 0;
    for (int i = 0; i < 49; ++i) s += x.values[i * 4 + c];
    ASSERT_NEAR(pooled.values[c], s / 49, 1e-5);
  }
  const FeatureMap windows = AvgPool(RandomMap(9, 11, 2, 43), 3, 2);
  EXPECT_EQ(windows.height, 4);
  EXPECT_EQ(windows.width, 5);

  const std::vector<float> in = RandomValues(6, 44), w = RandomValues(6 * 3, 45), fb = {1, 2, 3};
  const std::vector<float> fc = FullyConnected(in, w, fb);
  ASSERT_EQ(fc.size(), 3u);
  for (int o = 0; o < 3; ++o) {
    double s = fb[o];
    for (int i = 0; i < 6; ++i) s += static_cast<double>(in[i]) * w[i * 3 + o];
    EXPECT_NEAR(fc[o], s, 1e-5);
  }
}

}  // namespace
}  // namespace gaia
