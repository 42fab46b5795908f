// File: agora_composition_test.cc
//
// AGORA's composition rules (core/attributes/composition.h; ComposeAgora, core/avatar/compose.h):
//
//   GaussianRulesMatchTorch        ComposeAgoraGaussian on 1000 random raw (Ā, δA) pairs against
//                                  the torch reference tests/reference/agora_composition_reference.py
//                                  (offset, log-scale sum, q_main ⊗ q_deform with cap π, raw opacity
//                                  sum, main colour), ≤1e-5 relative per attribute
//   AvatarComposesByTheWeightsRules  converted AGORA weights (golden DGGHEAD, T=32) select kAgora;
//                                  on the procedural head every Gaussian of a posed frame (jaw,
//                                  global turn, eyelids, ψ) lies at I'(V_posed) + R₀·offset with
//                                  q = q(R₀) ⊗ q and the rule's scale, opacity and SH, δA read at
//                                  every texel
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/attributes/composition.h"
#include "core/avatar/avatar.h"
#include "core/avatar/compose.h"
#include "core/avatar/identity.h"
#include "core/generator/neural/neural_generator.h"
#include "core/head/head_model_source.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

std::string RunGolden(const std::filesystem::path& dir) {
  const CommandResult r = RunCommand(std::string("OMP_NUM_THREADS=2 ") + GAIA_PYTHON,
                                     std::string(GAIA_SOURCE_DIR) + "/tests/reference/stylegan2_golden.py agora --out " +
                                         dir.string());
  return r.exit_code == 0 ? "" : "reference failed (python3 with torch is required): " + r.output;
}

std::vector<float> Read(const Safetensors& st, const std::string& name) {
  auto t = st.Get(name);
  EXPECT_TRUE(t.ok()) << name;
  if (!t.ok()) return {};
  auto v = st.ReadFloats(name, (*t)->shape);
  EXPECT_TRUE(v.ok()) << v.status();
  return v.ok() ? *v : std::vector<float>{};
}

double MaxRelError(const std::vector<float>& got, const std::vector<float>& want) {
  double diff = 0, ref = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    diff = std::max(diff, std::abs(static_cast<double>(got[i]) - want[i]));
    ref = std::max(ref, std::abs(static_cast<double>(want[i])));
  }
  return diff / std::max(ref, 1e-30);
}

ActivationConstants AgoraConstants() {
  ActivationConstants k;
  k.scale_init = 3.5f;
  k.rotation_range = static_cast<float>(kPi);
  k.gghead_quaternion_permutation = false;
  return k;
}

TEST(AgoraComposition, GaussianRulesMatchTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunGolden(dir), "");
  auto io = LoadSafetensors((dir / "agora_composition.io.safetensors").string());
  ASSERT_TRUE(io.ok()) << io.status();
  const std::vector<float> a = Read(*io, "a"), d = Read(*io, "d");
  const int n = static_cast<int>(a.size() / kAttrChannels);
  ASSERT_EQ(n, 1000);
  LiftedAttributes out;
  out.Resize(n);
  for (int g = 0; g < n; ++g) ComposeAgoraGaussian(&a[kAttrChannels * g], &d[kAttrChannels * g], AgoraConstants(), g, out);
  for (const auto& [name, got] : std::vector<std::pair<std::string, const std::vector<float>*>>{
           {"offset", &out.offsets}, {"scale", &out.scales}, {"rotation", &out.rotations},
           {"opacity", &out.opacities}, {"sh", &out.sh}}) {
    const double e = MaxRelError(*got, Read(*io, name));
    std::printf("  agora composition %-10s max rel err %.3g\n", name.c_str(), e);
    EXPECT_LE(e, 1e-5) << name;
  }
}

TEST(AgoraComposition, AvatarComposesByTheWeightsRules) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunGolden(dir), "");
  const std::string w = (dir / "agora.safetensors").string();
  const CommandResult convert = RunCommand(GAIA_PYTHON, std::string(GAIA_SOURCE_DIR) + "/tools/convert_stylegan_checkpoint.py " +
                                                            (dir / "agora.pt").string() + " " + w + " --layout agora");
  ASSERT_EQ(convert.exit_code, 0) << convert.output;
  auto head = LoadHeadModel("procedural");
  ASSERT_TRUE(head.ok()) << head.status();
  auto gen = LoadNeuralGenerator(w, {.n_shape = (*head)->n_shape, .backend = nullptr, .uv_displacement = nullptr,
                                     .head = head->get()});
  ASSERT_TRUE(gen.ok()) << gen.status();
  ASSERT_EQ((*gen)->composition(), Composition::kAgora);
  EXPECT_FLOAT_EQ((*gen)->activation().rotation_range, static_cast<float>(kPi));
  EXPECT_FLOAT_EQ((*gen)->activation().scale_init, 3.5f);
  auto rig = BuildAvatarRig(*head, 32, 32);
  ASSERT_TRUE(rig.ok()) << rig.status();
  IdentitySpec spec;
  spec.seed = 5;
  spec.beta = {0.6f, -0.4f};
  auto identity = CreateIdentity(**rig, **gen, spec, nullptr);
  ASSERT_TRUE(identity.ok()) << identity.status();
  // SH unrotated (plain 3DGS semantics, as AGORA renders): the SH check below is then direct.
  Avatar avatar(*rig, *identity, **gen, nullptr, SkinningOptions{.nearest_blendweight = false, .rotate_sh = false});
  FlameParams frame;
  frame.expr = {0.8f, -0.5f, 0.3f};
  frame.jaw_pose = {0.25f, 0.0f, 0.02f};
  frame.rotation = {0.1f, 0.5f, -0.05f};
  frame.eyelids = {0.6f, 0.2f};
  frame.translation = {0.01f, -0.02f, 0.03f};
  const GaussianCloud& cloud = avatar.Animate(frame);

  // δA of the same frame from a fresh branch (deterministic), and the rule at every Gaussian.
  AttributeMaps delta;
  auto branch = (*gen)->NewExpressionBranch((*identity)->generated);
  ExpressionInput input;
  input.expr = frame.expr;
  input.jaw_pose = frame.jaw_pose;
  input.eyelids = frame.eyelids;
  branch->Generate(input, delta);
  const UvBindings& b = *(*rig)->bindings;
  LiftedAttributes want;
  want.Resize(b.size());
  const Mat3f r0 = avatar.posed().joint_world[0].topLeftCorner<3, 3>();
  const Eigen::Quaternionf q0(r0);
  double max_position = 0, max_rotation = 0, max_other = 0;
  int outside_mask_offsets = 0;
  for (int g = 0; g < b.size(); ++g) {
    float a[kAttrChannels], d[kAttrChannels];
    SampleTaps((*identity)->generated->maps, (*rig)->taps[g], a);
    SampleTaps(delta, (*rig)->taps[g], d);
    ComposeAgoraGaussian(a, d, (*gen)->activation(), g, want);
    const Vec3f mu = InterpolateVertices(b, g, avatar.posed().vertices) +
                     r0 * Eigen::Map<const Vec3f>(want.offsets.data() + 3 * g);
    const float* qt = want.rotations.data() + 4 * g;
    const Eigen::Quaternionf q = (q0 * Eigen::Quaternionf(qt[0], qt[1], qt[2], qt[3])).normalized();
    for (int i = 0; i < 3; ++i) max_position = std::max(max_position, std::abs(double(cloud.positions[3 * g + i]) - mu[i]));
    const float qw[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int i = 0; i < 4; ++i) max_rotation = std::max(max_rotation, std::abs(double(cloud.rotations[4 * g + i]) - qw[i]));
    for (int i = 0; i < 3; ++i) max_other = std::max(max_other, std::abs(double(cloud.scales[3 * g + i]) - want.scales[3 * g + i]));
    max_other = std::max(max_other, std::abs(double(cloud.opacities[g]) - want.opacities[g]));
    for (int i = 0; i < kShDegree1Floats; ++i) {
      max_other = std::max(max_other, std::abs(double(cloud.sh[12 * g + i]) - want.sh[12 * g + i]));
    }
    if (d[kAttrPosition] != 0.0f && (*rig)->masks.face[b.texel[g]] == 0) ++outside_mask_offsets;
  }
  std::printf("  agora avatar: max |Δμ| %.3g, |Δq| %.3g, scale/opacity/SH %.3g; %d Gaussians outside GAIA's M with δA_p ≠ 0\n",
              max_position, max_rotation, max_other, outside_mask_offsets);
  EXPECT_LE(max_position, 1e-6);
  EXPECT_LE(max_rotation, 1e-6);
  EXPECT_LE(max_other, 1e-6);
  EXPECT_GT(outside_mask_offsets, 0);  // Z_p's bias reaches Gaussians GAIA's Eq. 6 would never read
}

}  // namespace
}  // namespace gaia
