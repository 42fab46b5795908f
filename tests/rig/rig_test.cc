// RIG (core/rig): the static part and frames round-trip every field, and a client animating them
// (RigAnimator) gets the server's Gaussians (Avatar::Animate, what GAUSSIANS_F32 carries) within
// the rounding the format states (docs/gaussian-buffers.md, "RIG"): the dynamic Gaussians' lift
// within half a step of each 8-bit channel, everything else within float rounding of LBS.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/rig/rig_animator.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"
#include "core/render/camera.h"
#include "core/util/rng.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr int kUv = 64;

GaussianQuantizedLayout LayoutOf(const AvatarRig& rig) {
  return {rig.bindings->resolution, rig.bindings->texel, rig.expression_gaussians};
}

Camera TestCamera() { return OrbitCamera({.yaw = 0.2, .pitch = 0.1, .radius = 2.7}, 96, 80); }

std::string StaticOf(const TestPipeline& p, int expr_dim) {
  return EncodeRigStatic({.head = p.rig->head.get(),
                          .beta = p.identity->generated->beta,
                          .rig = p.rig.get(),
                          .lifted = &p.identity->lifted,
                          .dynamic_index = p.rig->expression_gaussians,
                          .expr_dim = expr_dim,
                          .composition = Composition::kGaiaEq6,
                          .camera = TestCamera(),
                          .background = Vec3f(0.1f, 0.2f, 0.3f)});
}

// The frame's 23 channel steps, read from their place in the layout (after the E + 20 parameters).
std::vector<float> StepsOf(const std::string& frame, int expr_dim) {
  std::vector<float> step(kRigChannels);
  std::memcpy(step.data(), frame.data() + 32 + 4 * (expr_dim + 20), 4 * kRigChannels);
  return step;
}

float MaxAbs(const std::vector<float>& a, const std::vector<float>& b, int stride, int first, int count,
             const std::vector<int>* only = nullptr) {
  float worst = 0;
  const int n = static_cast<int>(a.size()) / stride;
  auto one = [&](int g) {
    for (int i = first; i < first + count; ++i) worst = std::max(worst, std::abs(a[stride * g + i] - b[stride * g + i]));
  };
  if (only != nullptr) {
    for (int g : *only) one(g);
  } else {
    for (int g = 0; g < n; ++g) one(g);
  }
  return worst;
}

TEST(RigStatic, RoundTripsEveryField) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), kUv, 5);
  const HeadModel& head = *p.rig->head;
  const int e = 12;
  auto part = DecodeRigStatic(StaticOf(p, e));
  ASSERT_TRUE(part.ok()) << part.status();
  const RigStatic& s = **part;
  // The head: T + B_S(β) as LBS computes it, the first E ψ bases and the rest as they are.
  LbsEngine lbs(head);
  const Eigen::VectorXf& identity = lbs.IdentityVertices(p.identity->generated->beta);
  ASSERT_EQ(s.head->num_vertices(), head.num_vertices());
  EXPECT_EQ(std::memcmp(s.head->v_template.data(), identity.data(), 4 * identity.size()), 0);
  EXPECT_EQ(s.head->n_shape, 0);
  ASSERT_EQ(s.expr_dim(), e);
  for (int l = 0; l < e; ++l) EXPECT_EQ(s.head->shapedirs.row(l), head.shapedirs.row(head.n_shape + l));
  EXPECT_EQ(s.head->posedirs, head.posedirs);
  EXPECT_EQ(s.head->j_regressor, head.j_regressor);
  EXPECT_EQ(s.head->weights, head.weights);
  EXPECT_EQ(s.head->parents, head.parents);
  EXPECT_EQ(s.head->l_eyelid, head.l_eyelid);
  EXPECT_EQ(s.head->r_eyelid, head.r_eyelid);
  // The bindings and the skinning data built from them.
  const UvBindings& b = *p.rig->bindings;
  EXPECT_EQ(s.rig->bindings->resolution, b.resolution);
  EXPECT_EQ(s.rig->bindings->texel, b.texel);
  EXPECT_EQ(s.rig->bindings->vertices, b.vertices);
  EXPECT_EQ(s.rig->bindings->bary, b.bary);
  EXPECT_EQ(s.rig->blend_weights, p.rig->blend_weights);
  EXPECT_EQ(s.rig->single_joint, p.rig->single_joint);
  ASSERT_EQ(s.rig->eyelids.size(), p.rig->eyelids.size());
  // The lift, the dynamic list, the camera.
  const LiftedAttributes& l = p.identity->lifted;
  EXPECT_EQ(s.identity.offsets, l.offsets);
  EXPECT_EQ(s.identity.scales, l.scales);
  EXPECT_EQ(s.identity.rotations, l.rotations);
  EXPECT_EQ(s.identity.opacities, l.opacities);
  EXPECT_EQ(s.identity.sh, l.sh);
  EXPECT_EQ(s.dynamic_index, p.rig->expression_gaussians);
  EXPECT_EQ(s.composition, Composition::kGaiaEq6);
  const Camera c = TestCamera();
  EXPECT_EQ(s.camera.width, c.width);
  EXPECT_EQ(s.camera.height, c.height);
  EXPECT_EQ(s.camera.fx, c.fx);
  EXPECT_EQ(s.camera.cy, c.cy);
  EXPECT_EQ(s.camera.camera_from_world, c.camera_from_world);
  EXPECT_EQ(s.background, Vec3f(0.1f, 0.2f, 0.3f));
}

TEST(RigFrame, RoundTripsTheParameters) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), kUv, 6);
  const int e = 20;
  auto part = DecodeRigStatic(StaticOf(p, e));
  ASSERT_TRUE(part.ok()) << part.status();
  SplitMix64 rng(3);
  const FlameParams frame = RandomFrame(rng, *p.rig->head);
  RigFrameEncoder encoder;
  std::string bytes;
  encoder.Encode(frame, e, p.identity->lifted, p.identity->lifted, LayoutOf(*p.rig), 77, bytes);
  // Nothing changed the lift: the parameters alone, 32 + 4·(E + 20) + 23·5 + 4 bytes.
  EXPECT_EQ(bytes.size(), 32u + 4 * (e + 20) + 23 * 5 + 4);
  FlameParams got;
  LiftedAttributes lifted = (*part)->identity;
  auto sequence = ApplyRigFrame(bytes, **part, got, lifted);
  ASSERT_TRUE(sequence.ok()) << sequence.status();
  EXPECT_EQ(*sequence, 77u);
  EXPECT_EQ(got.expr, frame.expr);
  EXPECT_EQ(got.eyelids, frame.eyelids);
  EXPECT_EQ(got.rotation, frame.rotation);
  EXPECT_EQ(got.neck_pose, frame.neck_pose);
  EXPECT_EQ(got.jaw_pose, frame.jaw_pose);
  EXPECT_EQ(got.eyes_pose, frame.eyes_pose);
  EXPECT_EQ(got.translation, frame.translation);
  EXPECT_EQ(lifted.scales, p.identity->lifted.scales);
  EXPECT_EQ(lifted.sh, p.identity->lifted.sh);
}

// The server's frames, animated on the client, against the server's Gaussians.
TEST(RigAnimator, GivesTheServersGaussiansWithinTheStatedRounding) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), kUv, 7);
  const HeadModel& head = *p.rig->head;
  const int e = head.n_expr;
  auto part = DecodeRigStatic(StaticOf(p, e));
  ASSERT_TRUE(part.ok()) << part.status();
  RigAnimator animator(*part, p.pool.get());
  std::unique_ptr<Avatar> avatar = p.NewAvatar();
  RigFrameEncoder encoder;
  SplitMix64 rng(11);
  const std::vector<int>& dynamic = p.rig->expression_gaussians;
  std::vector<int> fixed;
  for (int g = 0, k = 0; g < p.rig->size(); ++g) {
    if (k < static_cast<int>(dynamic.size()) && dynamic[k] == g) {
      ++k;
    } else {
      fixed.push_back(g);
    }
  }
  for (int f = 0; f < 4; ++f) {
    SCOPED_TRACE(f);
    FlameParams frame = RandomFrame(rng, head);
    frame.expr.resize(e, 0.0f);
    const GaussianCloud& server = avatar->Animate(frame);
    std::string bytes;
    encoder.Encode(frame, e, avatar->canonical(), p.identity->lifted, LayoutOf(*p.rig), f, bytes);
    EXPECT_LE(bytes.size(), 100'000u);
    auto sequence = animator.Apply(bytes);
    ASSERT_TRUE(sequence.ok()) << sequence.status();
    const GaussianCloud& client = animator.cloud();
    const std::vector<float> step = StepsOf(bytes, e);
    float offset_step = 0, sh_step = 0;
    for (int k = 0; k < 3; ++k) offset_step = std::max(offset_step, step[k]);
    for (int k = 11; k < 23; ++k) sh_step = std::max(sh_step, step[k]);
    // Positions: the offset's half step turned by the skinning (a length: √3 of the largest), plus
    // float rounding of LBS (1e-7 m, a few ulp on a head of 0.3 m; the client regresses its rest
    // joints from T + B_S(β) where the server adds β's regressed bases).
    EXPECT_LE(MaxAbs(client.positions, server.positions, 3, 0, 3), 1e-7f + 0.5f * std::sqrt(3.0f) * offset_step * 1.01f);
    EXPECT_LE(MaxAbs(client.positions, server.positions, 3, 0, 3, &fixed), 1e-7f);
    // Scales and opacities: the identity's where the expression cannot reach, bit for bit.
    EXPECT_EQ(MaxAbs(client.scales, server.scales, 3, 0, 3, &fixed), 0.0f);
    EXPECT_EQ(MaxAbs(client.opacities, server.opacities, 1, 0, 1, &fixed), 0.0f);
    float scale_ratio = 0;
    for (int g : dynamic) {
      for (int i = 0; i < 3; ++i) {
        scale_ratio = std::max(scale_ratio, std::abs(std::log(client.scales[3 * g + i] / server.scales[3 * g + i])));
      }
    }
    EXPECT_LE(scale_ratio, 0.5f * std::max({step[3], step[4], step[5]}) * 1.01f + 1e-6f);
    EXPECT_LE(MaxAbs(client.opacities, server.opacities, 1, 0, 1), 0.5f * step[10] * 1.01f + 1e-7f);
    // SH: DC within half a step; band 1 turned by the same rotation (a vector of 3 coefficients).
    EXPECT_LE(MaxAbs(client.sh, server.sh, 12, 0, 3), 0.5f * sh_step * 1.01f + 1e-6f);
    EXPECT_LE(MaxAbs(client.sh, server.sh, 12, 3, 9), 0.5f * std::sqrt(3.0f) * sh_step * 1.01f + 1e-5f);
    // Rotations: the same unit quaternion up to float rounding (and its sign).
    float worst_dot = 1;
    for (int g = 0; g < client.size(); ++g) {
      float dot = 0;
      for (int i = 0; i < 4; ++i) dot += client.rotations[4 * g + i] * server.rotations[4 * g + i];
      worst_dot = std::min(worst_dot, std::abs(dot));
    }
    EXPECT_GE(worst_dot, 1.0f - 1e-5f);
    std::printf("frame %d: %zu B, position %.3g (fixed %.3g), offset step %.3g, sh step %.3g, dc %.3g, band1 %.3g\n", f,
                bytes.size(), MaxAbs(client.positions, server.positions, 3, 0, 3),
                MaxAbs(client.positions, server.positions, 3, 0, 3, &fixed), offset_step, sh_step,
                MaxAbs(client.sh, server.sh, 12, 0, 3), MaxAbs(client.sh, server.sh, 12, 3, 9));
  }
}

// OutputConfig.neutral_appearance: the expression branch off, the frames carry the parameters
// alone and the client's Gaussians are the server's within float rounding of LBS.
TEST(RigAnimator, WithoutExpressionAppearanceSendsParametersOnly) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), kUv, 8);
  const int e = p.rig->head->n_expr;
  auto part = DecodeRigStatic(StaticOf(p, e));
  ASSERT_TRUE(part.ok()) << part.status();
  RigAnimator animator(*part, nullptr);
  std::unique_ptr<Avatar> avatar = p.NewAvatar();
  avatar->SetExpressionAppearance(false);
  RigFrameEncoder encoder;
  SplitMix64 rng(12);
  FlameParams frame = RandomFrame(rng, *p.rig->head);
  frame.expr.resize(e, 0.0f);
  const GaussianCloud& server = avatar->Animate(frame);
  std::string bytes;
  encoder.Encode(frame, e, avatar->canonical(), p.identity->lifted, LayoutOf(*p.rig), 1, bytes);
  EXPECT_EQ(bytes.size(), 32u + 4 * (e + 20) + 23 * 5 + 4);
  EXPECT_LE(bytes.size(), 1024u);
  ASSERT_TRUE(animator.Apply(bytes).ok());
  const GaussianCloud& client = animator.cloud();
  EXPECT_LE(MaxAbs(client.positions, server.positions, 3, 0, 3), 1e-7f);
  EXPECT_EQ(client.scales, server.scales);
  EXPECT_EQ(client.opacities, server.opacities);
  EXPECT_EQ(client.scales, p.identity->lifted.scales);
  EXPECT_LE(MaxAbs(client.sh, server.sh, 12, 0, 12), 1e-5f);
}

TEST(RigStatic, RejectsMalformedBytesNamingTheProblem) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 16, 9);
  const std::string good = StaticOf(p, 4);
  ASSERT_TRUE(DecodeRigStatic(good).ok());
  auto expect = [](std::string bytes, const char* what) {
    auto part = DecodeRigStatic(bytes);
    ASSERT_FALSE(part.ok()) << what;
    EXPECT_EQ(part.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(part.status().message().find(what), std::string::npos) << part.status();
  };
  expect(good.substr(0, 100), "truncated header");
  expect("GAIARS02" + good.substr(8), "magic");
  std::string version = good;
  version[8] = 2;
  expect(version, "version 2");
  expect(good.substr(0, good.size() - 10), "zstd");
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x55;
  expect(corrupt, "RIG static");
  std::string big = good;
  const uint32_t huge = 1u << 22;
  std::memcpy(big.data() + 12, &huge, 4);
  expect(big, "body of");
  std::string no_camera = good;
  const double zero = 0;
  std::memcpy(no_camera.data() + 48, &zero, 8);  // fx
  expect(no_camera, "camera");
}

TEST(RigFrame, RejectsMalformedBytesNamingTheProblem) {
  const TestPipeline p = MakePipeline(ProceduralHeadShared(), 16, 10);
  const int e = 4;
  auto part = DecodeRigStatic(StaticOf(p, e));
  ASSERT_TRUE(part.ok());
  std::unique_ptr<Avatar> avatar = p.NewAvatar();
  SplitMix64 rng(13);
  FlameParams frame = RandomFrame(rng, *p.rig->head);
  frame.expr.resize(p.rig->head->n_expr, 0.0f);
  std::fill(frame.expr.begin() + e, frame.expr.end(), 0.0f);
  avatar->Animate(frame);
  RigFrameEncoder encoder;
  std::string good;
  encoder.Encode(frame, e, avatar->canonical(), p.identity->lifted, LayoutOf(*p.rig), 5, good);
  FlameParams params;
  LiftedAttributes lifted = (*part)->identity;
  ASSERT_TRUE(ApplyRigFrame(good, **part, params, lifted).ok());
  auto expect = [&](std::string bytes, const char* what) {
    LiftedAttributes before = lifted;
    auto s = ApplyRigFrame(bytes, **part, params, lifted);
    ASSERT_FALSE(s.ok()) << what;
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(s.status().message().find(what), std::string::npos) << s.status();
    EXPECT_EQ(lifted.sh, before.sh) << "a bad frame changes nothing";
  };
  expect(good.substr(0, 30), "truncated header");
  expect("GAIARD09" + good.substr(8), "magic");
  std::string other_n = good;
  other_n[12] ^= 1;
  expect(other_n, "do not match the static part");
  std::string nan = good;
  const float not_a_number = std::nanf("");
  std::memcpy(nan.data() + 32, &not_a_number, 4);
  expect(nan, "non-finite parameter");
  std::string negative = good;
  const float minus = -1;
  std::memcpy(negative.data() + 32 + 4 * (e + 20), &minus, 4);
  expect(negative, "step");
  expect(good.substr(0, good.size() - 3), "zstd");
}

}  // namespace
}  // namespace gaia
