// antimatter15 .splat I/O: the 32-byte record layout, a write → read round trip within the
// format's quantization (splat.h states the bounds), and the error cases.
#include "core/io/splat.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

constexpr double kC0 = 0.28209479177387814;

std::string Record(const float f[6], const uint8_t rgba[4], const uint8_t rot[4]) {
  std::string r(32, '\0');
  std::memcpy(r.data(), f, 24);
  std::memcpy(r.data() + 24, rgba, 4);
  std::memcpy(r.data() + 28, rot, 4);
  return r;
}

TEST(Splat, WritesTheDocumentedRecord) {
  GaussianCloud cloud(1, 1);
  cloud.SetPosition(0, Vec3f(1, -2, 3.5f));
  cloud.SetScale(0, Vec3f(0.01f, 0.02f, 0.5f));
  cloud.SetRotation(0, Eigen::Vector4f(1, 1, -1, 0));  // (0.577, 0.577, −0.577, 0)
  cloud.opacities[0] = 0.6f;
  float* sh = cloud.sh_of(0);
  sh[0] = 0;                               // 0.5·255 = 127.5 → 128
  sh[1] = static_cast<float>(0.5 / kC0);   // 1.0 → 255
  sh[2] = static_cast<float>(-1.0 / kC0);  // below 0 → clipped to 0
  sh[3] = 5;                               // degree-1 terms are dropped
  const absl::StatusOr<std::string> bytes = SerializeSplat(cloud);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  ASSERT_EQ(bytes->size(), 32u);
  float f[6];
  std::memcpy(f, bytes->data(), 24);
  EXPECT_EQ(f[0], 1.0f);
  EXPECT_EQ(f[1], -2.0f);
  EXPECT_EQ(f[2], 3.5f);
  EXPECT_EQ(f[3], 0.01f);
  EXPECT_EQ(f[4], 0.02f);
  EXPECT_EQ(f[5], 0.5f);
  const auto* u8 = reinterpret_cast<const uint8_t*>(bytes->data());
  EXPECT_EQ(u8[24], 128);
  EXPECT_EQ(u8[25], 255);
  EXPECT_EQ(u8[26], 0);
  EXPECT_EQ(u8[27], 153);                                                   // 0.6·255
  const int q = static_cast<int>(std::lround(128 / std::sqrt(3.0) + 128));  // 202
  EXPECT_EQ(u8[28], q);
  EXPECT_EQ(u8[29], q);
  EXPECT_EQ(u8[30], 256 - q);
  EXPECT_EQ(u8[31], 128);
}

TEST(Splat, ReadsTheDocumentedRecord) {
  const float f[6] = {0.5f, 1.5f, -2.5f, 0.1f, 0.2f, 0.3f};
  const uint8_t rgba[4] = {255, 0, 51, 204};
  const uint8_t rot[4] = {128, 255, 128, 128};  // x axis (127/128 → normalized to 1)
  const uint8_t zero_rot[4] = {128, 128, 128, 128};
  const absl::StatusOr<GaussianCloud> cloud =
      ParseSplat(Record(f, rgba, rot) + Record(f, rgba, zero_rot));
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  ASSERT_EQ(cloud->size(), 2);
  EXPECT_EQ(cloud->sh_degree, 0);
  EXPECT_EQ(cloud->positions[1], 1.5f);
  EXPECT_EQ(cloud->scales[2], 0.3f);
  EXPECT_FLOAT_EQ(cloud->sh[0], static_cast<float>(0.5 / kC0));
  EXPECT_FLOAT_EQ(cloud->sh[1], static_cast<float>(-0.5 / kC0));
  EXPECT_FLOAT_EQ(cloud->sh[2], static_cast<float>((0.2 - 0.5) / kC0));
  EXPECT_FLOAT_EQ(cloud->opacities[0], 0.8f);
  EXPECT_EQ(cloud->rotations[0], 0.0f);
  EXPECT_EQ(cloud->rotations[1], 1.0f);
  EXPECT_EQ(cloud->rotations[4], 1.0f) << "all-128 decodes to the identity";
  EXPECT_EQ(cloud->rotations[5], 0.0f);
}

TEST(Splat, RoundTripsWithinTheQuantization) {
  SplitMix64 rng(99);
  const int n = 2000;
  GaussianCloud cloud(n, 0);
  for (int i = 0; i < n; ++i) {
    cloud.SetPosition(i, Vec3f(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3)));
    cloud.SetScale(i, Vec3f(rng.Uniform(0, 0.1), rng.Uniform(0, 0.1), rng.Uniform(0, 0.1)));
    cloud.SetRotation(i, Eigen::Vector4f(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()));
    cloud.opacities[i] = static_cast<float>(rng.Uniform());
    for (int c = 0; c < 3; ++c) cloud.sh_of(i)[c] = static_cast<float>(rng.Uniform(-1.77, 1.77));
  }
  // A few axis-aligned rotations, where q·128 + 128 = 256 is clipped.
  cloud.SetRotation(0, Eigen::Vector4f(1, 0, 0, 0));
  cloud.SetRotation(1, Eigen::Vector4f(0, 0, -1, 0));
  cloud.SetRotation(2, Eigen::Vector4f(0, 0, 0, 1));
  const std::filesystem::path path = ScratchDir() / "cloud.splat";
  ASSERT_TRUE(WriteSplat(path.string(), cloud).ok());
  EXPECT_EQ(std::filesystem::file_size(path), 32u * n);
  const absl::StatusOr<GaussianCloud> back = ReadSplat(path.string());
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), n);
  EXPECT_EQ(back->positions, cloud.positions);
  EXPECT_EQ(back->scales, cloud.scales);
  double max_dc = 0, max_opacity = 0, max_rot = 0;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c)
      max_dc = std::max(max_dc, std::abs(back->sh[3 * i + c] - cloud.sh[3 * i + c] + 0.0));
    max_opacity = std::max(max_opacity, std::abs(back->opacities[i] - cloud.opacities[i] + 0.0));
    const Eigen::Map<const Eigen::Vector4f> a(back->rotations.data() + 4 * i);
    const Eigen::Map<const Eigen::Vector4f> b(cloud.rotations.data() + 4 * i);
    max_rot = std::max(max_rot, static_cast<double>((a - b).norm()));
  }
  EXPECT_LE(max_dc, 0.5 / 255 / kC0 + 1e-6);
  EXPECT_LE(max_opacity, 0.5 / 255 + 1e-6);
  EXPECT_LE(max_rot, 1.0 / 64);
  EXPECT_EQ(back->rotations[0], 1.0f);
  EXPECT_EQ(back->rotations[6], -1.0f);
  EXPECT_EQ(back->rotations[11], 1.0f);
}

TEST(Splat, EmptyFileIsAnEmptyCloud) {
  const absl::StatusOr<GaussianCloud> cloud = ParseSplat("");
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->size(), 0);
}

TEST(Splat, RejectsBadInput) {
  const float good[6] = {0, 0, 0, 1, 1, 1};
  const uint8_t rgba[4] = {1, 2, 3, 4}, rot[4] = {255, 128, 128, 128};
  const std::string ok = Record(good, rgba, rot);
  const absl::Status size = ParseSplat(ok + "x").status();
  EXPECT_EQ(size.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(size.message()), HasSubstr("size 33 bytes is not a multiple of the 32"));
  struct Case {
    int field;
    float value;
    const char* message;
  } cases[] = {
      {1, std::numeric_limits<float>::quiet_NaN(), "splat 1: position y = nan is not finite"},
      {3, std::numeric_limits<float>::infinity(), "splat 1: scale 0 = inf is not finite"},
      {5, -0.5f, "splat 1: scale 2 = -0.5 is negative"},
  };
  for (const Case& c : cases) {
    float f[6] = {0, 0, 0, 1, 1, 1};
    f[c.field] = c.value;
    const absl::Status status = ParseSplat(ok + Record(f, rgba, rot)).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
  const std::filesystem::path dir = ScratchDir();
  const absl::StatusOr<GaussianCloud> missing = ReadSplat((dir / "none.splat").string());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("none.splat"));
  const std::string odd = (dir / "odd.splat").string();
  std::ofstream(odd, std::ios::binary) << "abc";
  EXPECT_THAT(std::string(ReadSplat(odd).status().message()), HasSubstr("odd.splat"));
  EXPECT_EQ(WriteSplat((dir / "bad.splat").string(), GaussianCloud(1, 0)).code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gaia
