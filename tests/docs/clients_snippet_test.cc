// The Python GAUSSIANS_Q decoder printed in docs/clients.md, run as printed
// (tests/docs/run_clients_snippet.py) on a frame of the C++ encoder: it decodes the same
// Gaussians as ApplyGaussianQuantized, every field within float rounding, and the same sequence.
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/encode/gaussian_quantized.h"
#include "core/rig/rig_animator.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"
#include "tests/encode/quantized_test_frames.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ClientsSnippet, PythonGaussiansQDecoderMatchesTheCppDecoder) {
  const QuantizedTestFrame f = RandomQuantizedTestFrame();
  const GaussianCloud& canonical = f.canonical;
  const GaussianQuantizedLayout layout = f.layout();
  GaussianQuantizedEncoder encoder;
  std::string payload;
  encoder.Encode(f.frame, CanonicalOf(f.current), CanonicalOf(canonical), layout, 314, payload);
  const std::string static_bytes = EncodeGaussianQuantizedStatic(canonical, layout);
  auto part = DecodeGaussianQuantizedStatic(static_bytes);
  ASSERT_TRUE(part.ok()) << part.status();
  GaussianCloud want;
  ASSERT_TRUE(ApplyGaussianQuantized(payload, *part, want).ok());

  const auto dir = ScratchDir();
  std::ofstream(dir / "static.bin", std::ios::binary) << static_bytes;
  std::ofstream(dir / "frame.bin", std::ios::binary) << payload;
  const CommandResult r = RunCommand(
      GAIA_PYTHON, std::string(GAIA_SOURCE_DIR) + "/tests/docs/run_clients_snippet.py " + GAIA_SOURCE_DIR +
                       "/docs/clients.md " + (dir / "static.bin").string() + " " + (dir / "frame.bin").string() +
                       " " + (dir / "out.f32").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("sequence 314"));
  std::ifstream in(dir / "out.f32", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> got(bytes.size() / 4);
  std::memcpy(got.data(), bytes.data(), got.size() * 4);
  size_t o = 0;
  for (const auto& [name, v, tolerance] : std::vector<std::tuple<std::string, const std::vector<float>*, float>>{
           {"positions", &want.positions, 1e-6f},
           {"rotations", &want.rotations, 1e-6f},
           {"scales", &want.scales, 1e-6f},
           {"opacities", &want.opacities, 1e-6f},
           {"sh", &want.sh, 1e-5f}}) {
    ASSERT_LE(o + v->size(), got.size()) << name;
    for (size_t i = 0; i < v->size(); ++i) {
      ASSERT_NEAR(got[o + i], (*v)[i], tolerance * (1 + std::abs((*v)[i]))) << name << "[" << i << "]";
    }
    o += v->size();
  }
  EXPECT_EQ(o, got.size());
}

// Runs the snippet on `static_bytes` and `frame` (`mode` "" or "rig "), returning its floats.
std::vector<float> RunSnippet(const std::string& mode, const std::string& static_bytes, const std::string& frame,
                              const std::string& sequence) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "static.bin", std::ios::binary) << static_bytes;
  std::ofstream(dir / "frame.bin", std::ios::binary) << frame;
  const CommandResult r = RunCommand(
      GAIA_PYTHON, std::string(GAIA_SOURCE_DIR) + "/tests/docs/run_clients_snippet.py " + GAIA_SOURCE_DIR +
                       "/docs/clients.md " + mode + (dir / "static.bin").string() + " " +
                       (dir / "frame.bin").string() + " " + (dir / "out.f32").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("sequence " + sequence));
  std::ifstream in(dir / "out.f32", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> got(bytes.size() / 4);
  std::memcpy(got.data(), bytes.data(), got.size() * 4);
  return got;
}

// The numpy RIG animator animates a frame of the C++ encoder (procedural head, T = 32, a turned
// head with an open jaw, eyelids and an expression) to RigAnimator's Gaussians: positions within
// 1e-6 m, rotations the same up to sign, the rest within float rounding.
TEST(ClientsSnippet, PythonRigAnimatorMatchesRigAnimator) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 32, 14);
  const AvatarRig& rig = *p.rig;
  const int e = 10;
  const std::string static_bytes = EncodeRigStatic({.head = rig.head.get(),
                                                    .beta = p.identity->generated->beta,
                                                    .rig = &rig,
                                                    .lifted = &p.identity->lifted,
                                                    .dynamic_index = rig.expression_gaussians,
                                                    .expr_dim = e,
                                                    .camera = OrbitCamera({}, 64, 64)});
  SplitMix64 rng(15);
  FlameParams frame = RandomFrame(rng, *rig.head);
  frame.expr.resize(rig.head->n_expr, 0.0f);
  std::fill(frame.expr.begin() + e, frame.expr.end(), 0.0f);
  std::unique_ptr<Avatar> avatar = p.NewAvatar();
  avatar->Animate(frame);
  RigFrameEncoder encoder;
  std::string payload;
  encoder.Encode(frame, e, avatar->canonical(), p.identity->lifted,
                 {rig.bindings->resolution, rig.bindings->texel, rig.expression_gaussians}, 271, payload);
  auto part = DecodeRigStatic(static_bytes);
  ASSERT_TRUE(part.ok()) << part.status();
  RigAnimator animator(*part, nullptr);
  ASSERT_TRUE(animator.Apply(payload).ok());
  const GaussianCloud& want = animator.cloud();
  const std::vector<float> got = RunSnippet("rig ", static_bytes, payload, "271");
  const size_t n = static_cast<size_t>(want.size());
  ASSERT_EQ(got.size(), n * (3 + 4 + 3 + 1 + 12));
  for (size_t i = 0; i < 3 * n; ++i) ASSERT_NEAR(got[i], want.positions[i], 1e-6f) << "positions[" << i << "]";
  for (size_t g = 0; g < n; ++g) {
    float dot = 0;
    for (int i = 0; i < 4; ++i) dot += got[3 * n + 4 * g + i] * want.rotations[4 * g + i];
    ASSERT_NEAR(std::abs(dot), 1.0f, 1e-5f) << "rotations[" << g << "]";
  }
  size_t o = 7 * n;
  for (const auto& [name, v, tolerance] : std::vector<std::tuple<std::string, const std::vector<float>*, float>>{
           {"scales", &want.scales, 1e-6f}, {"opacities", &want.opacities, 1e-6f}, {"sh", &want.sh, 1e-5f}}) {
    for (size_t i = 0; i < v->size(); ++i) {
      ASSERT_NEAR(got[o + i], (*v)[i], tolerance * (1 + std::abs((*v)[i]))) << name << "[" << i << "]";
    }
    o += v->size();
  }
}

}  // namespace
}  // namespace gaia
