// Encoders: JPEG/PNG in memory carry the XMP provenance packet and still decode (OpenImageIO
// reads them back with the right size and colours); Gaussian buffers round-trip exactly in f32
// and within half precision in f16 (every field, and as the documented layout reads), and reject
// malformed bytes naming the problem (chunking: tests/server/outbound_queue_test.cc).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/encode/gaussian_buffer.h"
#include "core/encode/image_encoder.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"
#include "tools/image_io.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::vector<float> Gradient(int w, int h) {
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = x / (w - 1.0f);
      p[1] = y / (h - 1.0f);
      p[2] = 0.25f;
    }
  }
  return rgb;
}

TEST(ImageEncoder, JpegAndPngCarryProvenanceAndDecode) {
  const auto dir = ScratchDir();
  const std::vector<float> rgb = Gradient(64, 48);
  ImageEncoder encoder;
  for (ImageFormat format : {ImageFormat::kJpeg, ImageFormat::kPng}) {
    ImageEncoding e;
    e.format = format;
    e.digital_source_type = kDigitalSourceTrainedAlgorithmic;
    e.identity_id = "abc123";
    e.model_fingerprint = "f00d";
    std::string bytes;
    ASSERT_TRUE(encoder.Encode(rgb.data(), 64, 48, e, bytes).ok());
    EXPECT_THAT(bytes, HasSubstr("http://cv.iptc.org/newscodes/digitalsourcetype/trainedAlgorithmicMedia"));
    EXPECT_THAT(bytes, HasSubstr("gaia:IdentityId=\"abc123\""));
    EXPECT_THAT(bytes, HasSubstr("gaia:ModelFingerprint=\"f00d\""));
    const auto path = dir / (format == ImageFormat::kJpeg ? "x.jpg" : "x.png");
    std::ofstream(path, std::ios::binary) << bytes;
    auto image = ReadImage(path.string());
    ASSERT_TRUE(image.ok()) << image.status();
    ASSERT_EQ(image->width, 64);
    ASSERT_EQ(image->height, 48);
    // ReadImage linearizes; compare in display space at a few pixels.
    for (auto [x, y] : {std::pair{0, 0}, {63, 0}, {32, 24}, {63, 47}}) {
      const Vec3f got = PixelAt(*image, x, y);
      for (int c = 0; c < 3; ++c) {
        const float want = rgb[(static_cast<size_t>(y) * 64 + x) * 3 + c];
        EXPECT_NEAR(LinearToSrgb(got[c]), want, format == ImageFormat::kPng ? 0.003f : 0.05f) << x << "," << y;
      }
    }
  }
}

GaussianCloud RandomCloud(int n) {
  SplitMix64 rng(4);
  GaussianCloud c(n, 1);
  for (float& v : c.positions) v = static_cast<float>(rng.Uniform(-1, 1));
  for (float& v : c.scales) v = static_cast<float>(rng.Uniform(1e-4, 0.04));
  for (int i = 0; i < n; ++i) {
    c.SetRotation(i, Eigen::Vector4f(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                                     static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal())));
  }
  for (float& v : c.opacities) v = static_cast<float>(rng.Uniform());
  for (float& v : c.sh) v = static_cast<float>(rng.Uniform(-1.7, 1.7));
  return c;
}

TEST(GaussianBuffer, Float32RoundTripIsExact) {
  const GaussianCloud cloud = RandomCloud(500);
  const std::vector<int> dynamic = {3, 17, 256, 499};
  auto part = DecodeGaussianStatic(EncodeGaussianStatic(cloud, dynamic, GaussianDType::kF32));
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->dynamic_index, dynamic);
  EXPECT_EQ(part->cloud.scales, cloud.scales);
  EXPECT_EQ(part->cloud.sh, cloud.sh);
  GaussianCloud moved = cloud;
  for (float& p : moved.positions) p += 0.5f;
  for (int g : dynamic) moved.opacities[g] = 0.123f;
  for (float& v : moved.sh) v = -v;  // band 1 turns with the head: every Gaussian's SH every frame
  auto seq = ApplyGaussianDynamic(EncodeGaussianDynamic(moved, dynamic, 42, GaussianDType::kF32), part->dynamic_index,
                                  part->cloud);
  ASSERT_TRUE(seq.ok()) << seq.status();
  EXPECT_EQ(*seq, 42u);
  EXPECT_EQ(part->cloud.positions, moved.positions);
  EXPECT_EQ(part->cloud.rotations, moved.rotations);
  EXPECT_EQ(part->cloud.opacities, moved.opacities);
  EXPECT_EQ(part->cloud.sh, moved.sh);
}

// IEEE binary16 bits → float, written from the format (1 sign, 5 exponent bits with bias 15,
// 10 fraction bits; exponent 0 is subnormal), independent of the encoder's Eigen::half.
float HalfBitsToFloat(uint16_t h) {
  const int exponent = (h >> 10) & 0x1F, fraction = h & 0x3FF;
  const float magnitude = exponent == 0 ? std::ldexp(static_cast<float>(fraction), -24)
                                        : std::ldexp(1.0f + static_cast<float>(fraction) / 1024.0f, exponent - 15);
  return (h & 0x8000) ? -magnitude : magnitude;
}

// `n` half values at byte `offset` of `bytes`, read as docs/gaussian-buffers.md lays them out.
std::vector<float> HalvesAt(const std::string& bytes, size_t offset, size_t n) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) {
    uint16_t h;
    std::memcpy(&h, bytes.data() + offset + 2 * i, 2);
    v[i] = HalfBitsToFloat(h);
  }
  return v;
}

// |f16 − f32| ≤ 2⁻¹¹·|f32| (round to nearest with 11 significant bits), or ≤ 2⁻²⁵ below half's
// normal range (half the subnormal spacing 2⁻²⁴).
void ExpectWithinHalfPrecision(const float* got, const float* want, size_t n, const std::string& what) {
  for (size_t i = 0; i < n; ++i) {
    const double bound = std::max(std::ldexp(std::abs(static_cast<double>(want[i])), -11), std::ldexp(1.0, -25));
    ASSERT_LE(std::abs(static_cast<double>(got[i]) - want[i]), bound) << what << "[" << i << "]: " << got[i]
                                                                       << " for " << want[i];
  }
}

TEST(GaussianBuffer, Float16IsWithinHalfPrecisionInEveryField) {
  const GaussianCloud first = RandomCloud(300);
  const std::vector<int> dynamic = {1, 2, 150, 299};
  // The frame: every Gaussian moved and turned, the dynamic ones with new scale, opacity and SH;
  // some values in half's subnormal range.
  GaussianCloud frame = first;
  for (float& p : frame.positions) p = 0.7f * p + 0.05f;
  for (int i = 0; i < frame.size(); ++i) {
    frame.SetRotation(i, Eigen::Vector4f(frame.rotations[4 * i + 1], -frame.rotations[4 * i],
                                         frame.rotations[4 * i + 3], 0.3f));
  }
  for (int g : dynamic) {
    for (int k = 0; k < 3; ++k) frame.scales[3 * g + k] *= 1.5f;
    frame.opacities[g] = 0.25f + 0.001f * static_cast<float>(g);
    for (int k = 0; k < 12; ++k) frame.sh[12 * g + k] = -0.5f * frame.sh[12 * g + k];
  }
  for (int i = 0; i < frame.size(); ++i) frame.sh[12 * i + 3] += 0.125f;  // band 1 of every Gaussian turns
  frame.positions[5] = 3e-6f;
  frame.sh[12 * 150 + 4] = -1e-5f;
  const std::string s16 = EncodeGaussianStatic(first, dynamic, GaussianDType::kF16);
  const std::string d16 = EncodeGaussianDynamic(frame, dynamic, 7, GaussianDType::kF16);
  EXPECT_LT(d16.size(), EncodeGaussianDynamic(frame, dynamic, 7, GaussianDType::kF32).size() * 0.51);
  auto part = DecodeGaussianStatic(s16);
  ASSERT_TRUE(part.ok()) << part.status();
  ExpectWithinHalfPrecision(part->cloud.scales.data(), first.scales.data(), first.scales.size(), "static scales");
  ExpectWithinHalfPrecision(part->cloud.opacities.data(), first.opacities.data(), first.opacities.size(),
                            "static opacities");
  ExpectWithinHalfPrecision(part->cloud.sh.data(), first.sh.data(), first.sh.size(), "static sh");
  ASSERT_TRUE(ApplyGaussianDynamic(d16, part->dynamic_index, part->cloud).ok());
  const GaussianCloud& got = part->cloud;
  ExpectWithinHalfPrecision(got.positions.data(), frame.positions.data(), frame.positions.size(), "positions");
  ExpectWithinHalfPrecision(got.rotations.data(), frame.rotations.data(), frame.rotations.size(), "rotations (w,x,y,z)");
  ExpectWithinHalfPrecision(got.scales.data(), frame.scales.data(), frame.scales.size(), "scales");
  ExpectWithinHalfPrecision(got.opacities.data(), frame.opacities.data(), frame.opacities.size(), "opacities");
  ExpectWithinHalfPrecision(got.sh.data(), frame.sh.data(), frame.sh.size(), "sh");

  // The decoder agrees with the documented layout, read here from the bytes: dynamic header
  // 8 + 4·4 + 8 bytes, then positions[N][3], rotations[N][4], scales[D][3], opacities[D], sh[N][K][3]
  // (version 2: every Gaussian's SH, band 1 turning with the head).
  const size_t n = 300, d = dynamic.size();
  size_t at = 32;
  EXPECT_EQ(HalvesAt(d16, at, 3 * n), got.positions);
  at += 2 * 3 * n;
  EXPECT_EQ(HalvesAt(d16, at, 4 * n), got.rotations);
  at += 2 * 4 * n;
  const std::vector<float> scales = HalvesAt(d16, at, 3 * d), opacities = HalvesAt(d16, at + 6 * d, d);
  EXPECT_EQ(HalvesAt(d16, at + 8 * d, 12 * n), got.sh);
  EXPECT_EQ(at + 8 * d + 24 * n, d16.size());
  for (size_t j = 0; j < d; ++j) {
    const int g = dynamic[j];
    EXPECT_EQ(std::vector<float>(scales.begin() + 3 * j, scales.begin() + 3 * j + 3),
              std::vector<float>(got.scales.begin() + 3 * g, got.scales.begin() + 3 * g + 3));
    EXPECT_EQ(opacities[j], got.opacities[g]);
  }
}

TEST(GaussianBuffer, MalformedBytesAreRejectedNamingTheProblem) {
  const GaussianCloud cloud = RandomCloud(10);
  const std::string good = EncodeGaussianStatic(cloud, {1}, GaussianDType::kF32);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "magic"},
      {good.substr(0, good.size() - 1), "truncated"},
      {good + "x", "trailing"},
      {std::string(good).replace(12, 1, "\x07"), "dtype"},
  };
  for (const auto& [bytes, what] : cases) {
    auto r = DecodeGaussianStatic(bytes);
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(what));
  }
  auto part = DecodeGaussianStatic(good);
  ASSERT_TRUE(part.ok());
  const std::string dyn = EncodeGaussianDynamic(RandomCloud(11), {1}, 0, GaussianDType::kF32);
  EXPECT_FALSE(ApplyGaussianDynamic(dyn, part->dynamic_index, part->cloud).ok()) << "N mismatch";
}

}  // namespace
}  // namespace gaia
