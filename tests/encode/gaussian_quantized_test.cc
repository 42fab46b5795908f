// GAUSSIANS_Q (core/encode/gaussian_quantized.h): every field round-trips within its
// quantization step (positions: half a 16-bit step of the frame's box; rotations: smallest-three
// at 10 bits; the dynamic Gaussians' changes of log scale, opacity and SH: half an 8-bit step of
// the frame's range of changes; unchanged values and the static Gaussians' attributes exactly),
// band 1 comes back turned by the skinning rotation; channels a frame leaves alone cost no body
// bytes; a pool gives the same bytes; the render of a decoded T = 256 avatar frame is within 45 dB
// PSNR of the float32 render; malformed bytes are rejected naming the problem.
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
#include "tests/encode/quantized_test_frames.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// A canonical cloud (the identity), the frame's canonical attributes (`current`: two thirds of
// the dynamic Gaussians given new scale, opacity and SH but for channel 2, the z scale, which no
// Gaussian changes) and the frame: every Gaussian turned by its own R (SH band 1 with it), moved.
struct Scene {
  GaussianCloud canonical, current, frame;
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
    StoreRotation(RandomRotation(rng), s.canonical.rotations.data() + 4 * g);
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
  s.current = s.canonical;
  for (size_t i = 0; i < s.dynamic_index.size(); i += 3) {
    for (const size_t j : {i, i + 1}) {
      if (j >= s.dynamic_index.size()) continue;
      const int g = s.dynamic_index[j];
      for (int a = 0; a < 2; ++a) s.current.scales[3 * g + a] *= static_cast<float>(rng.Uniform(0.5, 2));
      s.current.opacities[g] = static_cast<float>(rng.Uniform());
      for (int k = 0; k < 12; ++k) s.current.sh[12 * g + k] = static_cast<float>(rng.Uniform(-1.5, 1.5));
    }
  }
  s.frame = s.current;
  for (float& p : s.frame.positions) p = static_cast<float>(rng.Uniform(-0.2, 0.3));
  s.turn.resize(n);
  for (int g = 0; g < n; ++g) {
    const Eigen::Quaternionf r = RandomRotation(rng);
    s.turn[g] = r.toRotationMatrix();
    const float* q_t = s.canonical.rotations.data() + 4 * g;
    StoreRotation(r * Eigen::Quaternionf(q_t[0], q_t[1], q_t[2], q_t[3]), s.frame.rotations.data() + 4 * g);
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

// The 8-bit step of a channel of changes: its range with 0 included, over 254.
float DeltaStep(const std::vector<float>& now, const std::vector<float>& was, const std::vector<int>& index,
                int stride, int offset, bool log) {
  float lo = 0, hi = 0;
  for (int g : index) {
    const float a = now[stride * g + offset], b = was[stride * g + offset];
    const float x = log ? std::log(a / b) : a - b;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return (hi - lo) / 254;
}

std::string Encode(GaussianQuantizedEncoder& encoder, const Scene& s, uint64_t sequence, ThreadPool* pool = nullptr) {
  std::string payload;
  encoder.Encode(s.frame, CanonicalOf(s.current), CanonicalOf(s.canonical), s.layout(), sequence, payload, pool);
  return payload;
}

uint32_t BodySize(const std::string& frame) {
  uint32_t size;
  std::memcpy(&size, frame.data() + 132, 4);
  return size;
}

TEST(GaussianQuantized, EveryFieldRoundTripsWithinItsStep) {
  const Scene s = RandomScene(3000);
  GaussianQuantizedEncoder encoder;
  const std::string payload = Encode(encoder, s, 77);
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
  for (int i = 0; i < 3; ++i) log_step[i] = DeltaStep(s.current.scales, s.canonical.scales, s.dynamic_index, 3, i, true);
  const float opacity_step = DeltaStep(s.current.opacities, s.canonical.opacities, s.dynamic_index, 1, 0, false);
  for (int i = 0; i < 12; ++i) sh_step[i] = DeltaStep(s.current.sh, s.canonical.sh, s.dynamic_index, 12, i, false);
  EXPECT_EQ(log_step[2], 0.0f);
  int unchanged = 0;
  for (int g = 0; g < n; ++g) {
    const bool changed = s.current.opacities[g] != s.canonical.opacities[g];
    unchanged += dynamic[g] && !changed;
    for (int i = 0; i < 3; ++i) {
      const float want = s.frame.scales[3 * g + i], got = out.scales[3 * g + i];
      if (changed) {
        ASSERT_NEAR(std::log(got), std::log(want), log_step[i] / 2 * 1.01f + 1e-6f) << g;
      } else {
        ASSERT_EQ(got, want) << g;  // the identity's, bit for bit
      }
    }
    if (changed) {
      ASSERT_NEAR(out.opacities[g], s.frame.opacities[g], opacity_step / 2 * 1.01f + 1e-6f) << g;
    } else {
      ASSERT_EQ(out.opacities[g], s.frame.opacities[g]) << g;
    }
    for (int i = 0; i < 12; ++i) {
      // Band 1 is turned by the decoded rotation: its error adds ~2·2.2e-3 of the coefficients' size.
      const float quantization = changed ? sh_step[i] / 2 * 1.01f * (i < 3 ? 1.0f : std::sqrt(3.0f)) : 0.0f;
      const float turn = i < 3 ? 0.0f : 1.2e-2f * 1.5f * std::sqrt(3.0f);
      ASSERT_NEAR(out.sh[12 * g + i], s.frame.sh[12 * g + i], quantization + turn + 1e-6f) << g << " sh " << i;
      if (!changed && i < 3) {
        ASSERT_EQ(out.sh[12 * g + i], s.frame.sh[12 * g + i]) << g;
      }
    }
  }
  EXPECT_GT(unchanged, 300);
}

TEST(GaussianQuantized, ChannelsAFrameLeavesAloneCostNoBodyBytes) {
  Scene s = RandomScene(3000);
  const size_t n = s.frame.size(), d = s.dynamic_index.size();
  GaussianQuantizedEncoder encoder;
  auto escapes = [&](const std::string& frame) { return BodySize(frame) - 7 * n; };
  // 15 channels change (not the z scale): 15 planes of D besides the escapes.
  const std::string changed = Encode(encoder, s, 1);
  const uint32_t changed_escapes = (BodySize(changed) - 7 * n - 15 * d);
  EXPECT_EQ(changed_escapes % 2, 0u);
  s.current = s.canonical;
  const std::string still = Encode(encoder, s, 2);
  EXPECT_EQ(escapes(still), changed_escapes);  // the same positions and rotations
  auto part = DecodeGaussianQuantizedStatic(EncodeGaussianQuantizedStatic(s.canonical, s.layout()));
  ASSERT_TRUE(part.ok());
  GaussianCloud out;
  ASSERT_TRUE(ApplyGaussianQuantized(still, *part, out).ok());
  EXPECT_EQ(out.scales, s.canonical.scales);
  EXPECT_EQ(out.opacities, s.canonical.opacities);
  for (size_t g = 0; g < n; ++g) {
    for (int i = 0; i < 3; ++i) ASSERT_EQ(out.sh[12 * g + i], s.canonical.sh[12 * g + i]) << g;
  }
}

TEST(GaussianQuantized, APoolGivesTheSameBytes) {
  const Scene s = RandomScene(5000);
  ThreadPool pool(2);
  GaussianQuantizedEncoder alone, pooled;
  for (uint64_t sequence : {1, 2}) EXPECT_EQ(Encode(pooled, s, sequence, &pool), Encode(alone, s, sequence));
}

double Psnr(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return 10 * std::log10(1.0 / (sum / a.size()));
}

TEST(GaussianQuantized, RenderOfAT256FrameIsWithin45DbOfFloat32) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 256, 3);
  auto avatar = p.NewAvatar();
  FlameParams frame = TurnedExpressiveFrame(0.3f);
  frame.rotation[0] = 0.05f;
  const GaussianCloud& cloud = avatar->Animate(frame);
  const GaussianCloud canonical = IdentityCanonical(p);
  const GaussianQuantizedLayout layout = RigLayout(p);
  GaussianQuantizedEncoder encoder;
  std::string payload;
  encoder.Encode(cloud, CanonicalOf(avatar->canonical()), CanonicalOf(canonical), layout, 0, payload);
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
           {std::string(good_static).replace(8, 1, "\x02"), "version 2, expected 3"},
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
  const std::string good = Encode(encoder, s, 1);
  const std::string other_n = Encode(encoder, RandomScene(41), 1);
  const auto set_float = [&](size_t offset, float v) {
    std::string b = good;
    std::memcpy(b.data() + offset, &v, 4);
    return b;
  };
  std::string corrupt = good;
  corrupt[corrupt.size() - 5] ^= 0x5A;
  // Well-formed zstd bodies: `largest` (after the 3·N position bytes) naming index 7; one escape
  // more than the planes name; one fewer.
  const size_t n = s.frame.size();
  std::string body(BodySize(good), '\0');
  ASSERT_EQ(ZSTD_decompress(body.data(), body.size(), good.data() + 136, good.size() - 136), body.size());
  ASSERT_GE(body.size(), 7 * n + 2) << "the random scene's positions need escapes";
  const auto with_body = [&](std::string b) {
    std::string frame = good.substr(0, 136);
    const uint32_t size = static_cast<uint32_t>(b.size());
    std::memcpy(frame.data() + 132, &size, 4);
    std::string packed(ZSTD_compressBound(b.size()), '\0');
    packed.resize(ZSTD_compress(packed.data(), packed.size(), b.data(), b.size(), 1));
    return frame + packed;
  };
  // The body as one zstd frame instead of the encoder's two: the same frame.
  GaussianCloud two_frames, one_frame;
  ASSERT_TRUE(ApplyGaussianQuantized(good, *part, two_frames).ok());
  ASSERT_TRUE(ApplyGaussianQuantized(with_body(body), *part, one_frame).ok());
  EXPECT_EQ(one_frame.positions, two_frames.positions);
  EXPECT_EQ(one_frame.sh, two_frames.sh);
  std::string extra_frame(ZSTD_compressBound(2), '\0');
  extra_frame.resize(ZSTD_compress(extra_frame.data(), extra_frame.size(), "ab", 2, 1));
  std::string largest_7 = body;
  largest_7[3 * n + 2] = 7;
  for (const auto& [bytes, what] : std::vector<std::pair<std::string, std::string>>{
           {"GAIAGD01", "magic"},
           {good.substr(0, 40), "truncated header"},
           {std::string(good).replace(8, 1, "\x02"), "version 2, expected 3"},
           {other_n, "do not match"},
           {set_float(28, NAN), "non-finite"},
           {set_float(28, 1e9f), "box_min[0] > box_max[0]"},
           {set_float(52, -1.0f), "channel 0: step < 0"},
           {set_float(60, NAN), "non-finite bounding box or channel step"},
           {std::string(good).replace(132, 4, std::string("\x01\x00\x00\x00", 4)), "body_size 1 is not"},
           {std::string(good).replace(132, 4, std::string("\xFF\xFF\xFF\x7F", 4)), "two-byte escapes"},
           {good.substr(0, good.size() - 3), "zstd"},
           {corrupt, "zstd"},
           {good + extra_frame, "zstd frames missing, corrupt or of the wrong size"},
           {good + "junk", "zstd frames missing, corrupt or of the wrong size"},
           {with_body(largest_7), "rotation 2: largest component index 7 > 3"},
           {with_body(body + std::string(2, '\0')), "escapes, the planes name"},
           {with_body(body.substr(0, body.size() - 2)), "fewer escapes than the planes name"},
       }) {
    GaussianCloud cloud;
    auto r = ApplyGaussianQuantized(bytes, *part, cloud);
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(what));
  }
}

}  // namespace
}  // namespace gaia
