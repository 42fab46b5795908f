// The fast path's oneDNN convolutions against the reference ops (tfjs semantics), for the
// geometries the face nets use and odd ones: 3×3 and 1×1, stride 1 and 2 ('same' padding with
// the extra row/column after), depthwise, with and without bias, each activation.
#include "core/face/onednn_conv.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/face/face_layers.h"
#include "core/face/nn_reference.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

std::vector<float> Random(size_t n, uint64_t seed, double scale) {
  SplitMix64 rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(-scale, scale));
  return v;
}

FeatureMap Reference(const FeatureMap& x, const ConvGeometry& g, const std::vector<float>& filters,
                     const std::vector<float>& bias, Activation act) {
  FeatureMap y = g.depthwise ? DepthwiseConv2d(x, filters, g.kernel, g.kernel, g.stride)
                             : Conv2d(x, filters, g.kernel, g.kernel, g.out_channels, g.stride);
  if (!bias.empty()) AddBias(y, bias);
  if (act == Activation::kRelu) Relu(y);
  if (act == Activation::kRelu6) Relu6(y);
  return y;
}

struct Case {
  ConvGeometry geometry;
  bool bias;
  Activation activation;
};

TEST(OneDnnConv, MatchesTheReferenceOps) {
  const std::vector<Case> cases = {
      {{512, 512, 3, 32, 3, 2}, true, Activation::kRelu6},         // the detector's conv_0
      {{32, 32, 512, 512, 1, 1}, true, Activation::kRelu6},        // a body pointwise conv
      {{16, 16, 256, 512, 3, 2}, true, Activation::kRelu6},        // a prediction conv
      {{32, 32, 512, 12, 1, 1}, true, Activation::kNone},          // a box predictor
      {{112, 112, 3, 32, 3, 2}, true, Activation::kRelu},          // dense0/conv0
      {{56, 56, 32, 32, 3, 1, true}, false, Activation::kNone},    // a separable conv's depthwise
      {{64, 64, 128, 128, 3, 2, true}, true, Activation::kRelu6},  // a folded depthwise + batch norm
      {{13, 9, 5, 7, 3, 2}, false, Activation::kNone},             // odd sizes, both padding cases
      {{7, 10, 6, 6, 3, 2, true}, true, Activation::kRelu},
      {{1, 1, 64, 128, 3, 2}, true, Activation::kRelu6},           // the detector's last prediction conv
  };
  for (const Case& c : cases) {
    const ConvGeometry& g = c.geometry;
    SCOPED_TRACE(::testing::Message() << g.in_height << "×" << g.in_width << "×" << g.in_channels << " → "
                                      << g.out_channels << " k" << g.kernel << " s" << g.stride
                                      << (g.depthwise ? " depthwise" : ""));
    const size_t taps = static_cast<size_t>(g.kernel) * g.kernel * (g.depthwise ? 1 : g.in_channels);
    const std::vector<float> filters =
        Random(taps * g.out_channels, 7, std::sqrt(3.0 / taps));  // unit-variance outputs
    const std::vector<float> bias = c.bias ? Random(g.out_channels, 8, 1.0) : std::vector<float>();
    FeatureMap x(g.in_height, g.in_width, g.in_channels);
    const std::vector<float> input = Random(x.values.size(), 9, 1.0);
    x.values.assign(input.begin(), input.end());
    const OneDnnConv conv(g, filters, bias, c.activation);
    const FeatureMap want = Reference(x, g, filters, bias, c.activation);
    ASSERT_EQ(conv.out_height(), want.height);
    ASSERT_EQ(conv.out_width(), want.width);
    const FeatureMap got = RunOneDnn(conv, x);
    float max_error = 0;
    for (size_t i = 0; i < want.values.size(); ++i) max_error = std::max(max_error, std::abs(got.values[i] - want.values[i]));
    EXPECT_LT(max_error, 2e-5f);
    // Not vacuous: the outputs are of order one and the activation clips some of them.
    const auto [lo, hi] = std::minmax_element(want.values.begin(), want.values.end());
    EXPECT_GT(*hi - *lo, 0.5f);
  }
}

TEST(OneDnnConv, ConcurrentRunsOfOnePrimitiveAgree) {
  const ConvGeometry g{64, 64, 32, 64, 3, 1};
  const std::vector<float> filters = Random(9 * 32 * 64, 1, 0.1), bias = Random(64, 2, 1);
  const OneDnnConv conv(g, filters, bias, Activation::kRelu);
  FeatureMap x(64, 64, 32);
  const std::vector<float> input = Random(x.values.size(), 3, 1);
  x.values.assign(input.begin(), input.end());
  const FeatureMap once = RunOneDnn(conv, x);
  std::vector<FeatureMap> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&] { r = RunOneDnn(conv, x); });
  for (auto& t : threads) t.join();
  for (const FeatureMap& r : results) EXPECT_EQ(r.values, once.values);
}

}  // namespace
}  // namespace gaia
