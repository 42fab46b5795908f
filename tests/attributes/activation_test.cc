// Attribute activations (Eq. 7–9) against GGHead's formulas in torch
// (tests/reference/gaussian_activation_reference.py), and the inverses the procedural painter uses.
#include "core/attributes/activation.h"

#include <cstdlib>

#include "absl/strings/str_format.h"
#include "core/attributes/attribute_maps.h"
#include "core/io/npy.h"
#include "core/io/npz.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Activation, MatchesGgheadInTorch) {
  const std::filesystem::path dir = ScratchDir();
  constexpr int kN = 500;
  SplitMix64 rng(5);
  std::vector<float> raw(kN * kAttrChannels);
  for (int n = 0; n < kN; ++n) {
    for (int c = 0; c < kAttrChannels; ++c) {
      // Wide values, tiny rotations (the θ < 1e-6 branch) and exact zeros.
      float v = static_cast<float>(rng.Uniform(-6, 6));
      if (n % 50 == 1 && c >= kAttrRotation && c < kAttrColor) v = static_cast<float>(rng.Uniform(-1e-8, 1e-8));
      if (n % 50 == 2) v = 0.0f;
      raw[n * kAttrChannels + c] = v;
    }
  }
  WriteBytes(dir / "raw.npy", SerializeNpy(MakeNpy({kN, kAttrChannels}, raw.data())));
  const std::string cmd = absl::StrFormat("\"%s\" \"%s/tests/reference/gaussian_activation_reference.py\" \"%s\" \"%s\"",
                                          GAIA_PYTHON, GAIA_SOURCE_DIR, (dir / "raw.npy").string(),
                                          (dir / "out.npz").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto ref = ReadNpz((dir / "out.npz").string());
  ASSERT_TRUE(ref.ok()) << ref.status();
  auto offset = ref->ReadDoubles("offset", {kN, 3});
  auto scale = ref->ReadDoubles("scale", {kN, 3});
  auto quat = ref->ReadDoubles("quat", {kN, 4});
  auto quat_gghead = ref->ReadDoubles("quat_gghead", {kN, 4});
  auto opacity = ref->ReadDoubles("opacity", {kN});
  auto color = ref->ReadDoubles("color", {kN, 12});
  ASSERT_TRUE(offset.ok() && scale.ok() && quat.ok() && quat_gghead.ok() && opacity.ok() && color.ok());
  ActivationConstants k;
  ActivationConstants gghead;
  gghead.gghead_quaternion_permutation = true;
  double worst[6] = {0, 0, 0, 0, 0, 0};
  for (int n = 0; n < kN; ++n) {
    const float* a = raw.data() + n * kAttrChannels;
    const Vec3f o = ActivatePositionOffset(a + kAttrPosition, k);
    const Vec3f s = ActivateScale(a + kAttrScale, k);
    const Eigen::Vector4f q = ActivateRotation(a + kAttrRotation, k);
    const Eigen::Vector4f qg = ActivateRotation(a + kAttrRotation, gghead);
    float sh[12];
    ActivateColor(a + kAttrColor, sh, k);
    for (int i = 0; i < 3; ++i) {
      worst[0] = std::max(worst[0], std::abs(o[i] - (*offset)[3 * n + i]));
      worst[1] = std::max(worst[1], std::abs(s[i] - (*scale)[3 * n + i]) / (*scale)[3 * n + i]);
    }
    for (int i = 0; i < 4; ++i) {
      worst[2] = std::max(worst[2], std::abs(q[i] - (*quat)[4 * n + i]));
      worst[3] = std::max(worst[3], std::abs(qg[i] - (*quat_gghead)[4 * n + i]));
    }
    const double o_ref = std::clamp((*opacity)[n], 0.0, 1.0);
    worst[4] = std::max(worst[4], std::abs(ActivateOpacity(a[kAttrOpacity], k) - o_ref));
    for (int i = 0; i < 12; ++i) worst[5] = std::max(worst[5], std::abs(sh[i] - (*color)[12 * n + i]));
  }
  EXPECT_LT(worst[0], 1e-7) << "position offset";
  EXPECT_LT(worst[1], 3e-6) << "scale (relative; float32 exp of up to ~10)";
  EXPECT_LT(worst[2], 1e-6) << "quaternion";
  EXPECT_LT(worst[3], 1e-6) << "GGHead-permuted quaternion";
  EXPECT_LT(worst[4], 3e-7) << "opacity (a few float32 ulps)";
  EXPECT_LT(worst[5], 1e-6) << "colour";
}

TEST(Activation, ScaleIsEquationEightWithThePapersConstants) {
  const ActivationConstants k;  // s_max = 3, s_init = 5
  for (float a : {-20.0f, -3.0f, 0.0f, 2.0f, 5.0f, 30.0f}) {
    const float in[3] = {a, a, a};
    const double expected = std::exp(-3.0 - std::log1p(std::exp(-(a - 5.0) - 3.0)));
    EXPECT_NEAR(ActivateScale(in, k)[0], expected, 1e-6 * expected) << a;
    EXPECT_LE(ActivateScale(in, k)[0], std::exp(-3.0f) * (1 + 1e-6f));
  }
}

TEST(Activation, InversesRoundTrip) {
  const ActivationConstants k;
  for (float offset : {-0.2f, -0.01f, 0.0f, 0.003f, 0.24f}) {
    const float a = InversePositionOffset(offset, k);
    const float in[3] = {a, a, a};
    EXPECT_NEAR(ActivatePositionOffset(in, k)[0], offset, 1e-6f);
  }
  for (float scale : {1e-5f, 3e-4f, 2e-3f, 0.02f, 0.045f}) {
    const float a = InverseScale(scale, k);
    const float in[3] = {a, a, a};
    EXPECT_NEAR(ActivateScale(in, k)[0], scale, 1e-4f * scale) << scale;
  }
  for (float o : {0.0f, 0.3f, 0.97f, 1.0f}) EXPECT_NEAR(ActivateOpacity(InverseOpacity(o, k), k), o, 2e-6f);
  for (float rgb : {0.02f, 0.5f, 0.93f}) {
    float a[12], sh[12];
    for (float& v : a) v = InverseColorDc(rgb, k);
    ActivateColor(a, sh, k);
    EXPECT_NEAR(kShC0 * sh[0] + 0.5f, rgb, 1e-5f);
  }
  SplitMix64 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaternionf q = Eigen::Quaternionf(Eigen::Vector4f(static_cast<float>(rng.Normal()),
        static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()))).normalized();
    const Vec3f a = InverseRotation(q, k);
    const Eigen::Vector4f back = ActivateRotation(a.data(), k);
    const float dot = std::abs(back[0] * q.w() + back[1] * q.x() + back[2] * q.y() + back[3] * q.z());
    EXPECT_GT(dot, 1.0f - 1e-5f);
  }
}

}  // namespace
}  // namespace gaia
