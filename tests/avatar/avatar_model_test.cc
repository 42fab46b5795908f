// AvatarModel (core/avatar/avatar_model.h), the one assembly of head, rig, generator and framing
// that the server, the tools and the benchmarks use: it gives bit for bit what the parts give
// assembled by hand, and a bad flag combination is an error naming the flag.
#include "core/avatar/avatar_model.h"

#include <cstring>
#include <string>
#include <utility>

#include "core/head/head_model_source.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// The options of these flags, the rest at their defaults.
AvatarModelOptions Options(int uv_resolution, std::string generator = "procedural", std::string weights = "",
                           std::string expression_approx = "none", std::string head_model = "procedural") {
  AvatarModelOptions o;
  o.head_model = std::move(head_model);
  o.uv_resolution = uv_resolution;
  o.generator = std::move(generator);
  o.weights = std::move(weights);
  o.expression_approx = std::move(expression_approx);
  return o;
}

TEST(AvatarModel, AssemblesWhatThePartsGive) {
  auto model = AvatarModel::Load(Options(64));
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ((*model)->generator().kind(), "procedural");
  EXPECT_FALSE((*model)->neural());
  EXPECT_EQ((*model)->z_dim(), kProceduralZDim);

  auto head = LoadHeadModel("procedural");
  ASSERT_TRUE(head.ok());
  auto rig = BuildAvatarRig(*head, 64, 64);
  ASSERT_TRUE(rig.ok());
  EXPECT_EQ((*model)->rig().size(), (*rig)->size());
  const FaceAnchors anchors = ComputeFaceAnchors(**head);
  EXPECT_EQ((*model)->anchors().origin, anchors.origin);
  const OrbitParams orbit = (*model)->DefaultOrbit(0.2, 0.1, 1.5), want = FramingOrbit(anchors, 0.2, 0.1, 1.5);
  EXPECT_EQ(orbit.radius, want.radius);
  EXPECT_EQ(orbit.target, want.target);

  ProceduralGenerator generator(*rig);
  ThreadPool pool(2);
  IdentitySpec spec;
  spec.seed = 9;
  spec.beta = {0.5f, -0.2f};
  auto identity = (*model)->NewIdentity(spec, &pool);
  auto by_hand = CreateIdentity(**rig, generator, spec, &pool);
  ASSERT_TRUE(identity.ok() && by_hand.ok());
  FlameParams frame;
  frame.expr = {0.4f, 0.9f, 0, 0.5f};
  frame.jaw_pose = {0.2f, 0, 0};
  frame.rotation = {0.1f, -0.3f, 0};
  const auto avatar = (*model)->NewAvatar(*identity, &pool);
  Avatar hand(*rig, *by_hand, generator, &pool);
  const GaussianCloud& a = avatar->Animate(frame);
  const GaussianCloud& b = hand.Animate(frame);
  for (auto [x, y] : {std::pair{&a.positions, &b.positions}, {&a.rotations, &b.rotations}, {&a.scales, &b.scales},
                      {&a.opacities, &b.opacities}, {&a.sh, &b.sh}}) {
    ASSERT_EQ(x->size(), y->size());
    EXPECT_EQ(std::memcmp(x->data(), y->data(), x->size() * sizeof(float)), 0);
  }
}

TEST(AvatarModel, BadFlagCombinationsNameTheFlag) {
  auto error = [](const AvatarModelOptions& o) { return std::string(AvatarModel::Load(o).status().message()); };
  EXPECT_EQ(error(Options(256, "gan")), "--generator: 'gan', must be procedural or neural");
  EXPECT_EQ(error(Options(256, "neural")), "--weights: the neural generator needs a weight file");
  EXPECT_EQ(error(Options(256, "procedural", "w.safetensors")), "--weights: the procedural generator takes no weights");
  EXPECT_EQ(error(Options(256, "procedural", "", "lowrank:8")),
            "--expression-approx: 'lowrank:8' needs --generator neural");
  EXPECT_THAT(error(Options(256, "neural", "/nonexistent/w.safetensors")),
              HasSubstr("--weights: cannot open '/nonexistent/w.safetensors'"));
  EXPECT_EQ(AvatarModel::Load(Options(256, "procedural", "", "none", "/nonexistent/flame.npz")).status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace gaia
