// The viewer's GAUSSIANS_Q decoder (web/gaussians_q.js, run in Node by
// tests/web/decode_gaussians_q.js with fzstd from deploy/fetch-web-modules.sh) against the C++
// decoder (ApplyGaussianQuantized) on frames of the C++ encoder: a random cloud on a UV grid with
// gaps and escapes, and procedural-identity avatar frames at T = 256 and 512 with a turned head
// and an open jaw. Every field within float rounding:
//   positions  2e-7 m      (a float ulp at the head's 0.3 m is 3e-8; one 16-bit step is ≥ 4e-6)
//   rotations  5e-7        (ulp of a unit component 6e-8; one 10-bit step 1.4e-3)
//   scales     1e-6 · s    (exp and a product in float)
//   opacities  1e-6
//   sh         1e-6 · (1 + |sh|)  (R built in double here, in float in C++: a few ulps)
// A wrong dequantization step, a wrong prediction neighbour or band 1 left unturned misses these
// by orders of magnitude (the frames' band 1 is checked to differ from the canonical one). Bad
// frames (truncated, another N, bad zstd, a bad body) are rejected by both decoders with the C++
// decoder's message. The driver prints the median Node decode time of the avatar frames.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <zstd.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/encode/gaussian_quantized.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"
#include "tests/encode/quantized_test_frames.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kWebModules[] = "/usr/local/share/gaia/web-modules";

// node with fzstd on its module path, or a failure naming what installs them.
std::string NodeWithFzstd() {
  const bool fzstd = std::filesystem::exists(std::filesystem::path(kWebModules) / "fzstd.js");
  const bool node = RunCommand("node", "--version").exit_code == 0;
  if (!fzstd || !node) {
    ADD_FAILURE() << (node ? "" : "node is missing; ") << (fzstd ? "" : absl::StrCat(kWebModules, "/fzstd.js is missing; "))
                  << "install them with deploy/install-deps.sh (node) and deploy/fetch-web-modules.sh (fzstd)";
    return "";
  }
  return absl::StrCat("NODE_PATH=", kWebModules, " node ", GAIA_SOURCE_DIR, "/tests/web/decode_gaussians_q.js");
}

// An encoded stream: the static part, one frame and what the C++ decoder makes of them.
struct Encoded {
  std::string static_bytes, frame;
  GaussianQuantizedStatic part;
  GaussianCloud want;
  uint64_t sequence = 0;
};

Encoded EncodeFrame(const GaussianCloud& frame, const GaussianCloud& current, const GaussianCloud& canonical,
                    const GaussianQuantizedLayout& layout, uint64_t sequence) {
  Encoded e;
  e.sequence = sequence;
  GaussianQuantizedEncoder encoder;
  encoder.Encode(frame, CanonicalOf(current), CanonicalOf(canonical), layout, sequence, e.frame);
  e.static_bytes = EncodeGaussianQuantizedStatic(canonical, layout);
  auto part = DecodeGaussianQuantizedStatic(e.static_bytes);
  EXPECT_TRUE(part.ok()) << part.status();
  if (part.ok()) e.part = *std::move(part);
  auto seq = ApplyGaussianQuantized(e.frame, e.part, e.want);
  EXPECT_TRUE(seq.ok()) << seq.status();
  return e;
}

// RandomQuantizedTestFrame (quantized_test_frames.h): a random cloud on a grid with gaps, escapes.
Encoded RandomCloudFrame() {
  const QuantizedTestFrame f = RandomQuantizedTestFrame();
  return EncodeFrame(f.frame, f.current, f.canonical, f.layout(), 314);
}

// A procedural identity at T = `t`: the head turned by 0.25 rad of yaw, the jaw open by 0.2 rad,
// an expression.
Encoded AvatarFrame(int t) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), t, 3);
  auto avatar = p.NewAvatar();
  const GaussianCloud& cloud = avatar->Animate(TurnedExpressiveFrame(0.25f));
  GaussianCloud current(cloud.size(), 1);
  const CanonicalAttributes now = CanonicalOf(avatar->canonical());
  current.scales.assign(now.scales.begin(), now.scales.end());
  current.opacities.assign(now.opacities.begin(), now.opacities.end());
  current.sh.assign(now.sh.begin(), now.sh.end());
  return EncodeFrame(cloud, current, IdentityCanonical(p), RigLayout(p), 27);
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Decodes e's frame with the JS decoder (and times it `repeats` times where > 0); every field
// against the C++ decoder's within the tolerances above.
void ExpectJsMatchesCpp(const Encoded& e, int repeats) {
  const std::string node = NodeWithFzstd();
  if (node.empty()) return;
  const auto dir = ScratchDir();
  std::ofstream(dir / "static.bin", std::ios::binary) << e.static_bytes;
  std::ofstream(dir / "frame.bin", std::ios::binary) << e.frame;
  const CommandResult r = RunCommand(node, absl::StrCat((dir / "static.bin").string(), " ", (dir / "frame.bin").string(),
                                                        " ", (dir / "out.f32").string(),
                                                        repeats > 0 ? absl::StrCat(" ", repeats) : ""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  const GaussianCloud& want = e.want;
  EXPECT_THAT(r.output, HasSubstr(absl::StrCat("sequence ", e.sequence, " count ", want.size())));
  const std::string bytes = ReadFile(dir / "out.f32");
  std::vector<float> got(bytes.size() / 4);
  std::memcpy(got.data(), bytes.data(), got.size() * 4);
  size_t o = 0;
  // absolute + relative·|want|
  for (const auto& [name, v, absolute, relative] :
       std::vector<std::tuple<std::string, const std::vector<float>*, float, float>>{
           {"positions", &want.positions, 2e-7f, 0.0f},
           {"rotations", &want.rotations, 5e-7f, 0.0f},
           {"scales", &want.scales, 0.0f, 1e-6f},
           {"opacities", &want.opacities, 1e-6f, 0.0f},
           {"sh", &want.sh, 1e-6f, 1e-6f}}) {
    ASSERT_LE(o + v->size(), got.size()) << name;
    float worst = 0;
    for (size_t i = 0; i < v->size(); ++i) {
      const float error = std::abs(got[o + i] - (*v)[i]);
      worst = std::max(worst, error);
      ASSERT_LE(error, absolute + relative * std::abs((*v)[i])) << name << "[" << i << "]: JS " << got[o + i]
                                                                << ", C++ " << (*v)[i];
    }
    std::printf("%-9s worst |JS - C++| %.3g\n", name.c_str(), worst);
    o += v->size();
  }
  EXPECT_EQ(o, got.size());
  // The frame turns band 1: the canonical band 1 misses the decoded one far beyond the tolerance
  // on most Gaussians (so an unturned band 1 would fail above).
  const std::vector<float>& canonical_sh = e.part.canonical.sh;
  int turned = 0;
  for (int g = 0; g < want.size(); ++g) {
    float most = 0;
    for (int i = 3; i < 12; ++i) most = std::max(most, std::abs(want.sh[12 * g + i] - canonical_sh[12 * g + i]));
    turned += most > 1e-3f;
  }
  EXPECT_GT(turned, want.size() / 2);
}

TEST(GaussiansQJs, RandomCloudMatchesTheCppDecoder) { ExpectJsMatchesCpp(RandomCloudFrame(), 0); }

TEST(GaussiansQJs, TurnedHeadAtT256MatchesTheCppDecoder) { ExpectJsMatchesCpp(AvatarFrame(256), 50); }

TEST(GaussiansQJs, TurnedHeadAtT512MatchesTheCppDecoder) { ExpectJsMatchesCpp(AvatarFrame(512), 50); }

// Bad frames, each rejected by the C++ decoder (checked) and by the JS decoder with the C++
// decoder's message (or, for zstd's own errors, its "zstd" prefix).
TEST(GaussiansQJs, BadFramesAreRejectedNamingTheProblem) {
  const std::string node = NodeWithFzstd();
  if (node.empty()) return;
  const Encoded e = RandomCloudFrame();
  const std::string& good = e.frame;
  const size_t n = e.want.size();
  const auto set_u32 = [&](size_t offset, uint32_t v) {
    std::string b = good;
    std::memcpy(b.data() + offset, &v, 4);
    return b;
  };
  const auto set_float = [&](size_t offset, float v) {
    std::string b = good;
    std::memcpy(b.data() + offset, &v, 4);
    return b;
  };
  const auto flip = [&](size_t offset) {
    std::string b = good;
    b[offset] ^= 0x5A;
    return b;
  };
  // Well-formed zstd bodies that are not: `largest` naming index 9; one escape more than the
  // planes name; one fewer.
  uint32_t body_size;
  std::memcpy(&body_size, good.data() + 132, 4);
  std::string body(body_size, '\0');
  ASSERT_EQ(ZSTD_decompress(body.data(), body.size(), good.data() + 136, good.size() - 136), body.size());
  ASSERT_GE(body.size(), 7 * n + 2) << "the random cloud's positions need escapes";
  const auto with_body = [&](const std::string& b) {
    std::string frame = good.substr(0, 136);
    const uint32_t size = static_cast<uint32_t>(b.size());
    std::memcpy(frame.data() + 132, &size, 4);
    std::string packed(ZSTD_compressBound(b.size()), '\0');
    packed.resize(ZSTD_compress(packed.data(), packed.size(), b.data(), b.size(), 1));
    return frame + packed;
  };
  std::string largest_9 = body;
  largest_9[3 * n + 5] = 9;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"GAIAQD0", "magic is not GAIAQD01"},
      {good.substr(0, 100), "truncated header"},
      {set_u32(8, 2), "version 2, expected 3"},
      {set_u32(12, static_cast<uint32_t>(n + 1)), "N = 701, D = 175 do not match the static part (700, 175)"},
      {set_float(28, NAN), "non-finite bounding box or channel step"},
      {set_float(28, 1e9f), "box_min[0] > box_max[0]"},
      {set_float(52, -1.0f), "channel 0: step < 0"},
      {set_u32(132, 1), "body_size 1 is not"},
      {good.substr(0, good.size() - 3), "zstd"},
      {flip(136), "zstd frames missing, corrupt or of the wrong size"},       // the first frame's magic
      {flip(140), "zstd"},                                                    // its frame header
      {good + "junk", "zstd frames missing, corrupt or of the wrong size"},
      {with_body(largest_9), "rotation 5: largest component index 9 > 3"},
      {with_body(body + std::string(2, '\0')), "escapes, the planes name"},
      {with_body(body.substr(0, body.size() - 2)), "fewer escapes than the planes name"},
  };
  const auto dir = ScratchDir();
  std::ofstream(dir / "static.bin", std::ios::binary) << e.static_bytes;
  std::string files;
  std::vector<std::string> cpp_messages;
  for (size_t i = 0; i < cases.size(); ++i) {
    GaussianCloud cloud;
    auto cpp = ApplyGaussianQuantized(cases[i].first, e.part, cloud);
    ASSERT_FALSE(cpp.ok()) << cases[i].second;
    cpp_messages.emplace_back(cpp.status().message());
    ASSERT_THAT(cpp_messages.back(), HasSubstr(cases[i].second));
    const auto file = dir / absl::StrCat("bad", i, ".bin");
    std::ofstream(file, std::ios::binary) << cases[i].first;
    absl::StrAppend(&files, " ", file.string());
  }
  const CommandResult r = RunCommand(node, absl::StrCat("--check ", (dir / "static.bin").string(), files));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> lines = absl::StrSplit(r.output, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), cases.size()) << r.output;
  for (size_t i = 0; i < cases.size(); ++i) {
    EXPECT_THAT(lines[i], AllOf(StartsWith("error: GAUSSIANS_Q frame: "), HasSubstr(cases[i].second))) << "case " << i;
    // The C++ decoder's words, but where zstd itself (libzstd there, fzstd here) names the error.
    if (cpp_messages[i].rfind("GAUSSIANS_Q frame: zstd: ", 0) != 0) {
      EXPECT_EQ(lines[i], "error: " + cpp_messages[i]) << "case " << i;
    }
    std::printf("%s\n", lines[i].c_str());
  }
  // A bad static part: its size.
  std::ofstream(dir / "short.bin", std::ios::binary) << e.static_bytes.substr(0, e.static_bytes.size() - 4);
  const CommandResult s = RunCommand(node, absl::StrCat("--check ", (dir / "short.bin").string()));
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_THAT(s.output, HasSubstr("error: GAUSSIANS_Q static: 700 Gaussians and 175 dynamic take 59500 bytes, not 59496"));
}

// Garbled frames (bytes set at random, cut short, random bytes after the magic: 4000 of them,
// the driver's fixed seed) only ever make the JS decoder throw its GAUSSIANS_Q Error: no other
// exception (an out-of-range read surfacing as a TypeError, fzstd's own errors unwrapped), no hang.
TEST(GaussiansQJs, GarbledFramesOnlyEverThrowTheDecodersError) {
  const std::string node = NodeWithFzstd();
  if (node.empty()) return;
  const Encoded e = RandomCloudFrame();
  const auto dir = ScratchDir();
  std::ofstream(dir / "static.bin", std::ios::binary) << e.static_bytes;
  std::ofstream(dir / "frame.bin", std::ios::binary) << e.frame;
  const CommandResult r = RunCommand(
      node, absl::StrCat("--mutate ", (dir / "static.bin").string(), " ", (dir / "frame.bin").string(), " 4000"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  EXPECT_THAT(r.output, HasSubstr(", 0 other errors"));
  int rejected = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str(), "mutated 4000 frames: %d rejected", &rejected), 1) << r.output;
  EXPECT_GT(rejected, 3000);  // most garbling is caught (fzstd checks no checksum: not all)
}

}  // namespace GAIA_TEST_FILE
}  // namespace gaia
