// Encoders: JPEG/PNG in memory carry the XMP provenance packet and still decode (OpenImageIO
// reads them back with the right size and colours); Gaussian buffers round-trip exactly in f32
// and within half precision in f16, and reject malformed bytes naming the problem (chunking:
// tests/server/outbound_queue_test.cc).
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
namespace {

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
  auto seq = ApplyGaussianDynamic(EncodeGaussianDynamic(moved, dynamic, 42, GaussianDType::kF32), part->dynamic_index,
                                  part->cloud);
  ASSERT_TRUE(seq.ok()) << seq.status();
  EXPECT_EQ(*seq, 42u);
  EXPECT_EQ(part->cloud.positions, moved.positions);
  EXPECT_EQ(part->cloud.rotations, moved.rotations);
  EXPECT_EQ(part->cloud.opacities, moved.opacities);
}

TEST(GaussianBuffer, Float16StaysWithinHalfPrecision) {
  const GaussianCloud cloud = RandomCloud(300);
  const std::vector<int> dynamic = {1, 2};
  const std::string s16 = EncodeGaussianStatic(cloud, dynamic, GaussianDType::kF16);
  const std::string d16 = EncodeGaussianDynamic(cloud, dynamic, 7, GaussianDType::kF16);
  EXPECT_LT(d16.size(), EncodeGaussianDynamic(cloud, dynamic, 7, GaussianDType::kF32).size() * 0.51);
  auto part = DecodeGaussianStatic(s16);
  ASSERT_TRUE(part.ok());
  ASSERT_TRUE(ApplyGaussianDynamic(d16, part->dynamic_index, part->cloud).ok());
  for (size_t i = 0; i < cloud.positions.size(); ++i) {
    ASSERT_NEAR(part->cloud.positions[i], cloud.positions[i], 1e-3 * std::abs(cloud.positions[i]) + 1e-7);
  }
  for (size_t i = 0; i < cloud.scales.size(); ++i) {
    ASSERT_NEAR(part->cloud.scales[i], cloud.scales[i], 1e-3 * cloud.scales[i]);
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
