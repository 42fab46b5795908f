// GAUSSIANS_Q (core/encode/gaussian_quantized.h): every field round-trips within its
// quantization step (positions: half a 16-bit step of the frame's box; rotations: smallest-three
// at 10 bits; the dynamic Gaussians' log scale, opacity and SH: half an 8-bit step of the frame's
// range; the static Gaussians' attributes exactly), band 1 comes back turned by the skinning
// rotation; the render of a decoded T = 256 avatar frame is within 45 dB PSNR of the float32
// render; malformed bytes are rejected naming the problem.
#include "core/encode/gaussian_quantized.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <zstd.h>

#include <Eigen/Geometry>

#include "core/head/face_anchors.h"
#include "core/render/camera.h"
#include "core/render/renderer.h"
#include "core/render/sh_rotation.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

Eigen::Quaternionf RandomRotation(SplitMix64& rng) {
  return Eigen::Quaternionf(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                            static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()))
      .normalized();
}

void Store(const Eigen::Quaternionf& q, float* out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

// A canonical cloud and a frame of it: every Gaussian turned by its own R (SH band 1 with it),
// moved, and the dynamic ones given new scale, opacity and SH.
struct Scene {
  GaussianCloud canonical, frame;
  std::vector<int> dynamic_index;
  std::vector<Mat3f> turn;
  int resolution = 0;
  std::vector<int> texel;  // a random increasing subset of the T×T grid
  GaussianQuantizedLayout layout() const { return {resolution, texel, dynamic_index}; }
};

Scene RandomScene(int n) {
  SplitMix64 rng(7);
  Scene s;
  s.canonical.Resize(n, 1);
  for (int g = 0; g < n; ++g) {
    Store(RandomRotation(rng), s.canonical.rotations.data() + 4 * g);
    for (int i = 0; i < 3; ++i) s.canonical.scales[3 * g + i] = static_cast<float>(std::exp(rng.Uniform(-8, -3)));
    s.canonical.opacities[g] = static_cast<float>(rng.Uniform());
    for (int i = 0; i < 12; ++i) s.canonical.sh[12 * g + i] = static_cast<float>(rng.Uniform(-1, 1));
  }
  for (int g = 0; g < n; g += 3) s.dynamic_index.push_back(g);
  s.resolution = static_cast<int>(std::ceil(std::sqrt(1.5 * n)));
  for (int t = 0; static_cast<int>(s.texel.size()) < n; ++t) {
    const int left = s.resolution * s.resolution - t, need = n - static_cast<int>(s.texel.size());
    if (left <= need || rng.Uniform() < 0.7) s.texel.push_back(t);
  }
  s.frame = s.canonical;
  for (float& p : s.frame.positions) p = static_cast<float>(rng.Uniform(-0.2, 0.3));
  for (int g : s.dynamic_index) {
    for (int i = 0; i < 3; ++i) s.frame.scales[3 * g + i] *= static_cast<float>(rng.Uniform(0.5, 2));
    s.frame.opacities[g] = static_cast<float>(rng.Uniform());
    for (int i = 0; i < 12; ++i) s.frame.sh[12 * g + i] = static_cast<float>(rng.Uniform(-1.5, 1.5));
  }
  s.turn.resize(n);
  for (int g = 0; g < n; ++g) {
    const Eigen::Quaternionf r = RandomRotation(rng);
    s.turn[g] = r.toRotationMatrix();
    const float* q_t = s.canonical.rotations.data() + 4 * g;
    Store(r * Eigen::Quaternionf(q_t[0], q_t[1], q_t[2], q_t[3]), s.frame.rotations.data() + 4 * g);
    const std::vector<float> canonical_sh(s.frame.sh.begin() + 12 * g, s.frame.sh.begin() + 12 * g + 12);
    RotateShBand1(s.turn[g], canonical_sh.data(), s.frame.sh.data() + 12 * g);
  }
  return s;
}

float Range(const std::vector<float>& v, const std::vector<int>& index, int stride, int offset, bool log) {
  float lo = INFINITY, hi = -INFINITY;
  for (int g : index) {
    const float x = log ? std::log(v[stride * g + offset]) : v[stride * g + offset];
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return hi - lo;
}

TEST(GaussianQuantized, EveryFieldRoundTripsWithinItsStep) {
  const Scene s = RandomScene(3000);
  GaussianQuantizedEncoder encoder;
  std::string payload;
  encoder.Encode(s.frame, s.canonical.rotations, s.layout(), 77, payload);
  auto part = DecodeGaussianQuantizedStatic(EncodeGaussianQuantizedStatic(s.canonical, s.layout()));
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->dynamic_index, s.dynamic_index);
  EXPECT_EQ(part->texel, s.texel);
  EXPECT_EQ(part->resolution, s.resolution);
  EXPECT_EQ(part->canonical.rotations, s.canonical.rotations);
  EXPECT_EQ(part->canonical.sh, s.canonical.sh);
  GaussianCloud out;
  auto seq = ApplyGaussianQuantized(payload, *part, out);
  ASSERT_TRUE(seq.ok()) << seq.status();
  EXPECT_EQ(*seq, 77u);
  ASSERT_EQ(out.size(), s.frame.size());
  const int n = s.frame.size();
  for (int a = 0; a < 3; ++a) {
    const std::vector<int> all = [&] {
      std::vector<int> v(n);
      for (int g = 0; g < n; ++g) v[g] = g;
      return v;
    }();
    const float half_step = Range(s.frame.positions, all, 3, a, false) / 65535 / 2 * 1.01f + 1e-7f;
    for (int g = 0; g < n; ++g) ASSERT_NEAR(out.positions[3 * g + a], s.frame.positions[3 * g + a], half_step) << g;
  }
  // Smallest three at 10 bits: each stored component within √2/1023/2, the rebuilt largest one
  // and the normalization add at most as much again.
  for (int g = 0; g < n; ++g) {
    const Eigen::Map<const Eigen::Vector4f> want(s.frame.rotations.data() + 4 * g);
    const Eigen::Map<const Eigen::Vector4f> got(out.rotations.data() + 4 * g);
    const float sign = want.dot(got) < 0 ? -1.0f : 1.0f;
    ASSERT_LT((sign * got - want).cwiseAbs().maxCoeff(), 2.2e-3f) << g;
  }
  std::vector<bool> dynamic(n, false);
  for (int g : s.dynamic_index) dynamic[g] = true;
  float log_step[3], sh_step[12];
  for (int i = 0; i < 3; ++i) log_step[i] = Range(s.frame.scales, s.dynamic_index, 3, i, true) / 255;
  const float opacity_step = Range(s.frame.opacities, s.dynamic_index, 1, 0, false) / 255;
  // The canonical SH range (band 1 before the turn) bounds the 8-bit step of the SH channels.
  GaussianCloud canonical_frame = s.frame;
  for (int g : s.dynamic_index) RotateShBand1(s.turn[g].transpose(), s.frame.sh.data() + 12 * g, canonical_frame.sh.data() + 12 * g);
  for (int i = 0; i < 12; ++i) sh_step[i] = Range(canonical_frame.sh, s.dynamic_index, 12, i, false) / 255;
  for (int g = 0; g < n; ++g) {
    for (int i = 0; i < 3; ++i) {
      const float want = s.frame.scales[3 * g + i], got = out.scales[3 * g + i];
      if (dynamic[g]) {
        ASSERT_NEAR(std::log(got), std::log(want), log_step[i] / 2 * 1.01f + 1e-6f) << g;
      } else {
        ASSERT_EQ(got, want) << g;
      }
    }
    if (dynamic[g]) {
      ASSERT_NEAR(out.opacities[g], s.frame.opacities[g], opacity_step / 2 * 1.01f + 1e-6f) << g;
    } else {
      ASSERT_EQ(out.opacities[g], s.frame.opacities[g]) << g;
    }
    for (int i = 0; i < 12; ++i) {
      // Band 1 is turned by the decoded rotation: its error adds ~2·2.2e-3 of the coefficients' size.
      const float quantization = dynamic[g] ? sh_step[i] / 2 * 1.01f * (i < 3 ? 1.0f : std::sqrt(3.0f)) : 0.0f;
      const float turn = i < 3 ? 0.0f : 1.2e-2f * 1.5f * std::sqrt(3.0f);
      ASSERT_NEAR(out.sh[12 * g + i], s.frame.sh[12 * g + i], quantization + turn + 1e-6f) << g << " sh " << i;
      if (!dynamic[g] && i < 3) {
        ASSERT_EQ(out.sh[12 * g + i], s.frame.sh[12 * g + i]) << g;
      }
    }
  }
}

double Psnr(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return 10 * std::log10(1.0 / (sum / a.size()));
}

TEST(GaussianQuantized, RenderOfAT256FrameIsWithin45DbOfFloat32) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 256, 3);
  auto avatar = p.NewAvatar();
  FlameParams frame;
  frame.expr = {0.8f, -0.6f, 0.4f};
  frame.rotation = {0.05f, 0.3f, 0.0f};
  frame.jaw_pose = {0.2f, 0, 0};
  const GaussianCloud& cloud = avatar->Animate(frame);
  GaussianCloud canonical(cloud.size(), 1);
  canonical.rotations = p.identity->lifted.rotations;
  canonical.scales = p.identity->lifted.scales;
  canonical.opacities = p.identity->lifted.opacities;
  canonical.sh = p.identity->lifted.sh;
  const GaussianQuantizedLayout layout{p.rig->bindings->resolution, p.rig->bindings->texel,
                                       p.rig->expression_gaussians};
  GaussianQuantizedEncoder encoder;
  std::string payload;
  encoder.Encode(cloud, canonical.rotations, layout, 0, payload);
  auto part = DecodeGaussianQuantizedStatic(EncodeGaussianQuantizedStatic(canonical, layout));
  ASSERT_TRUE(part.ok()) << part.status();
  GaussianCloud decoded;
  ASSERT_TRUE(ApplyGaussianQuantized(payload, *part, decoded).ok());
  const Camera camera = OrbitCamera(FramingOrbit(ComputeFaceAnchors(*ProceduralHeadShared()), 0.3, 0.05, 1.0), 512, 512);
  Renderer renderer(p.pool.get());
  RenderOutput want, got;
  renderer.Render(cloud, camera, {}, want);
  renderer.Render(decoded, camera, {}, got);
  const double psnr = Psnr(want.rgb, got.rgb);
  std::printf("GAUSSIANS_Q at T = 256: %zu bytes per frame, render PSNR %.2f dB vs float32\n", payload.size(), psnr);
  EXPECT_GE(psnr, 45.0);
}

TEST(GaussianQuantized, MalformedBytesAreRejectedNamingTheProblem) {
  const Scene s = RandomScene(40);
  const std::string good_static = EncodeGaussianQuantizedStatic(s.canonical, s.layout());
  GaussianCloud bad_rotation = s.canonical;
  bad_rotation.rotations[4 * 5] = 3;
  // dynamic_index[D − 1] (just before the texels) out of range; the last texel out of T².
  const size_t texels_at = good_static.size() - 4 * s.texel.size();
  std::string out_of_range = good_static;
  out_of_range.replace(texels_at - 4, 4, std::string("\xFF\x00\x00\x00", 4));
  std::string texel_out = good_static;
  texel_out.replace(good_static.size() - 4, 4, std::string("\xFF\xFF\x00\x00", 4));
  std::string texel_repeated = good_static;
  texel_repeated.replace(texels_at + 4, 4, good_static.substr(texels_at, 4));
  for (const auto& [bytes, what] : std::vector<std::pair<std::string, std::string>>{
           {"", "magic"},
           {good_static.substr(0, 20), "truncated header"},
           {good_static.substr(0, good_static.size() - 1), "bytes, not"},
           {good_static + "x", "bytes, not"},
           {std::string(good_static).replace(8, 1, "\x09"), "version"},
           {std::string(good_static).replace(16, 1, "\x02"), "sh_degree"},
           {std::string(good_static).replace(8, 1, "\x01"), "version 1, expected 2"},
           {std::string(good_static).replace(24, 4, std::string("\x04\x01\x01\xBB", 4)), "T = 3137405188, expected 1 to 65535"},
           {std::string(good_static).replace(24, 4, std::string(4, '\0')), "T = 0"},
           {EncodeGaussianQuantizedStatic(bad_rotation, s.layout()), "rotations[5]"},
           {out_of_range, "dynamic_index is not increasing below N = 40"},
           {texel_out, "texel is not increasing below T²"},
           {texel_repeated, "texel is not increasing"},
       }) {
    auto r = DecodeGaussianQuantizedStatic(bytes);
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(what));
  }
  auto part = DecodeGaussianQuantizedStatic(good_static);
  ASSERT_TRUE(part.ok());
  GaussianQuantizedEncoder encoder;
  std::string good;
  encoder.Encode(s.frame, s.canonical.rotations, s.layout(), 1, good);
  std::string other_n;
  const Scene other = RandomScene(41);
  encoder.Encode(other.frame, other.canonical.rotations, other.layout(), 1, other_n);
  const auto set_float = [&](size_t offset, float v) {
    std::string b = good;
    std::memcpy(b.data() + offset, &v, 4);
    return b;
  };
  std::string corrupt = good;
  corrupt[corrupt.size() - 5] ^= 0x5A;
  // A well-formed zstd body whose `largest` plane (after the 6·N position bytes) names index 7.
  std::string bad_largest = good.substr(0, 184);
  {
    const size_t n = s.frame.size();
    std::string body(13 * n + 16 * s.dynamic_index.size(), '\0');
    ASSERT_EQ(ZSTD_decompress(body.data(), body.size(), good.data() + 184, good.size() - 184), body.size());
    body[6 * n + 2] = 7;
    std::string packed(ZSTD_compressBound(body.size()), '\0');
    packed.resize(ZSTD_compress(packed.data(), packed.size(), body.data(), body.size(), 1));
    bad_largest += packed;
  }
  for (const auto& [bytes, what] : std::vector<std::pair<std::string, std::string>>{
           {"GAIAGD01", "magic"},
           {good.substr(0, 40), "truncated header"},
           {std::string(good).replace(8, 1, "\x01"), "version 1, expected 2"},
           {other_n, "do not match"},
           {set_float(28, NAN), "non-finite"},
           {set_float(28, 1e9f), "box_min[0] > box_max[0]"},
           {set_float(52, 1e9f), "channel 0: lo > hi"},
           {std::string(good).replace(180, 1, "\x01"), "body_size"},
           {good.substr(0, good.size() - 3), "zstd"},
           {corrupt, "zstd"},
           {bad_largest, "rotation 2: largest component index 7 > 3"},
       }) {
    GaussianCloud cloud;
    auto r = ApplyGaussianQuantized(bytes, *part, cloud);
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(what));
  }
}

}  // namespace
}  // namespace gaia
