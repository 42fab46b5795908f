// The fast Avatar (LBS → expression branch → Eq. 6 → lift Eq. 7–9 → skin Eq. 10) against the plain
// reference path (avatar_reference.h), and the properties GAIA's rig must have — on the
// procedural head and on a synthetic FLAME-format npz.
#include "core/avatar/avatar.h"

#include <cstring>

#include "core/avatar/avatar_reference.h"
#include "core/avatar/polar_rotation.h"
#include "core/generator/procedural/shaped_vertices.h"
#include "core/head/kinematics.h"
#include "core/head/lbs.h"
#include "core/render/gaussian_cloud.h"
#include "gtest/gtest.h"
#include "tests/avatar/avatar_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

enum class Head { kProcedural, kSyntheticFlame };

std::shared_ptr<const HeadModel> HeadOf(Head h) {
  return h == Head::kProcedural ? ProceduralHeadShared() : SyntheticFlameHead();
}

class AvatarTest : public ::testing::TestWithParam<Head> {
 protected:
  void SetUp() override {
    head_ = HeadOf(GetParam());
    ASSERT_NE(head_, nullptr);
  }
  // The head without pose correctives: B_p f(θ) moves every vertex by design (Eq. 3), so tests of
  // which joint moves what use this.
  std::shared_ptr<const HeadModel> RigidHead() const {
    auto copy = std::make_shared<HeadModel>(*head_);
    copy->posedirs.setZero();
    return copy;
  }
  std::shared_ptr<const HeadModel> head_;
};

Vec3f PositionOf(const GaussianCloud& c, int g) { return Eigen::Map<const Vec3f>(c.positions.data() + 3 * g); }

// |q·q'| (quaternions are equal up to sign).
float QuatAgreement(const GaussianCloud& a, const GaussianCloud& b, int g) {
  float d = 0;
  for (int i = 0; i < 4; ++i) d += a.rotations[4 * g + i] * b.rotations[4 * g + i];
  return std::abs(d);
}

// The reference pipeline for one frame of `p`'s identity.
GaussianCloud ReferenceFrame(const TestPipeline& p, const Avatar& avatar, const FlameParams& frame,
                             const SkinningOptions& options) {
  FlameParams params = frame;
  params.shape = p.identity->generated->beta;
  const PosedHead posed = PoseHeadReference(*p.rig->head, params);
  // δA as the branch produced it for this frame (the branch itself is tested separately).
  const AttributeMaps delta = RunExpressionBranch(p, params, avatar.posed());
  const AttributeMaps maps = ComposeMapsReference(p.identity->generated->maps, delta, p.rig->masks);
  const GaussianCloud templ = LiftReference(maps, *p.rig->bindings, posed.v_posed, p.generator->activation());
  return SkinReference(templ, *p.rig->head, *p.rig->bindings, posed, params, options);
}

void ExpectCloudsAgree(const GaussianCloud& fast, const GaussianCloud& ref, double position_tol) {
  ASSERT_EQ(fast.size(), ref.size());
  double worst_p = 0, worst_s = 0, worst_o = 0, worst_sh = 0;
  float worst_q = 1;
  for (int g = 0; g < fast.size(); ++g) {
    worst_p = std::max(worst_p, static_cast<double>((PositionOf(fast, g) - PositionOf(ref, g)).cwiseAbs().maxCoeff()));
    for (int i = 0; i < 3; ++i) {
      worst_s = std::max(worst_s, std::abs(fast.scales[3 * g + i] - ref.scales[3 * g + i]) / double(ref.scales[3 * g + i]));
    }
    worst_o = std::max(worst_o, double(std::abs(fast.opacities[g] - ref.opacities[g])));
    for (int i = 0; i < 12; ++i) worst_sh = std::max(worst_sh, double(std::abs(fast.sh[12 * g + i] - ref.sh[12 * g + i])));
    worst_q = std::min(worst_q, QuatAgreement(fast, ref, g));
  }
  EXPECT_LT(worst_p, position_tol) << "positions";
  EXPECT_LT(worst_s, 2e-5) << "scales (relative)";
  EXPECT_LT(worst_o, 2e-6) << "opacities";
  EXPECT_LT(worst_sh, 2e-5) << "SH";
  EXPECT_GT(worst_q, 1.0f - 2e-6f) << "rotations";
  std::printf("fast vs reference: |Δμ| %.2e, scale %.2e, opacity %.2e, SH %.2e, 1−|q·q'| %.2e\n", worst_p,
              worst_s, worst_o, worst_sh, 1.0 - worst_q);
}

TEST_P(AvatarTest, FastPathMatchesReferencePipeline) {
  const TestPipeline p = MakePipeline(head_, 64, 7);
  SplitMix64 rng(21);
  for (SkinningOptions options : {SkinningOptions{}, SkinningOptions{.nearest_blendweight = true},
                                  SkinningOptions{.rotate_sh = false}}) {
    auto avatar = p.NewAvatar(options);
    for (int f = 0; f < 3; ++f) {
      const FlameParams frame = RandomFrame(rng, *head_);
      const GaussianCloud& fast = avatar->Animate(frame);
      ExpectCloudsAgree(fast, ReferenceFrame(p, *avatar, frame, options), 2e-6);
    }
  }
}

TEST_P(AvatarTest, NeutralFrameEqualsTheTemplateLift) {
  const TestPipeline p = MakePipeline(head_, 64, 3);
  auto avatar = p.NewAvatar();
  const GaussianCloud& cloud = avatar->Animate(FlameParams{});
  const Points3f v_t = ShapedVertices(*head_, p.identity->generated->beta);
  const GaussianCloud templ = LiftReference(p.identity->generated->maps, *p.rig->bindings, v_t,
                                            p.generator->activation());
  ExpectCloudsAgree(cloud, templ, 1e-6);
}

TEST_P(AvatarTest, JawRotationMovesOnlyJawWeightedGaussians) {
  const TestPipeline p = MakePipeline(RigidHead(), 64, 4);
  auto avatar = p.NewAvatar();
  const GaussianCloud neutral = avatar->Animate(FlameParams{});
  FlameParams open;
  open.jaw_pose = {0.3f, 0, 0};
  const GaussianCloud& moved = avatar->Animate(open);
  int still = 0, jaw = 0;
  for (int g = 0; g < moved.size(); ++g) {
    const float w = p.rig->blend_weights[g][kJawJoint];
    const float d = (PositionOf(moved, g) - PositionOf(neutral, g)).norm();
    if (w == 0.0f) {
      ASSERT_EQ(d, 0.0f) << "Gaussian " << g << " has no jaw weight but moved";
      ++still;
    } else if (w > 0.5f) {
      EXPECT_GT(d, 1e-4f) << g;
      ++jaw;
    }
  }
  EXPECT_GT(still, 0);
  EXPECT_GT(jaw, 0);
}

TEST_P(AvatarTest, EyeRotationTurnsEyeballGaussiansAboutTheEyeCentre) {
  const TestPipeline p = MakePipeline(RigidHead(), 64, 5);
  auto avatar = p.NewAvatar();
  const GaussianCloud neutral = avatar->Animate(FlameParams{});
  const Vec3f centre = avatar->posed().joints.row(kLeftEyeJoint).transpose();
  FlameParams gaze;
  gaze.eyes_pose = {0.1f, 0.35f, 0, 0, 0, 0};
  const GaussianCloud& turned = avatar->Animate(gaze);
  const Mat3f r = RodriguesSmplx(Vec3d(0.1, 0.35, 0)).cast<float>();
  int eyeball = 0;
  for (int g = 0; g < turned.size(); ++g) {
    if (p.rig->single_joint[g] != kLeftEyeJoint) continue;
    ++eyeball;
    const Vec3f expected = r * (PositionOf(neutral, g) - centre) + centre;
    ASSERT_LT((PositionOf(turned, g) - expected).norm(), 1e-6f) << g;
    const Eigen::Quaternionf q0(neutral.rotations[4 * g], neutral.rotations[4 * g + 1], neutral.rotations[4 * g + 2],
                                neutral.rotations[4 * g + 3]);
    const Eigen::Quaternionf q1(turned.rotations[4 * g], turned.rotations[4 * g + 1], turned.rotations[4 * g + 2],
                                turned.rotations[4 * g + 3]);
    ASSERT_LT((q1.toRotationMatrix() - r * q0.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-5f) << g;
  }
  EXPECT_GE(eyeball, 5);  // the synthetic npz's random UVs bind few texels to eyeball-only faces
}

TEST_P(AvatarTest, GaussianBoundAtAVertexSkinsLikeThatVertex) {
  const TestPipeline base = MakePipeline(head_, 48, 6);
  // Same texels, every binding moved onto its triangle's first vertex; no position offsets.
  UvBindings at_vertex = *base.rig->bindings;
  for (Vec3f& b : at_vertex.bary) b = Vec3f(1, 0, 0);
  TestPipeline p;
  p.rig = AssembleAvatarRig(head_, std::make_shared<const UvBindings>(at_vertex), base.rig->map_bindings);
  p.generator = std::make_unique<ProceduralGenerator>(p.rig);
  p.pool = std::make_unique<ThreadPool>(2);
  auto generated = std::make_shared<GeneratedIdentity>(*base.identity->generated);
  for (int t = 0; t < generated->maps.resolution * generated->maps.resolution; ++t) {
    for (int c = kAttrPosition; c < kAttrPosition + 3; ++c) generated->maps.texel(t)[c] = 0.0f;
  }
  p.identity = LiftIdentity(*p.rig, p.generator->activation(), generated, p.pool.get());
  auto avatar = p.NewAvatar();
  SplitMix64 rng(8);
  for (int f = 0; f < 3; ++f) {
    const GaussianCloud& cloud = avatar->Animate(RandomFrame(rng, *head_));
    for (int g = 0; g < cloud.size(); ++g) {
      const Vec3f vertex = avatar->posed().vertices.row(at_vertex.vertices[g][0]).transpose();
      ASSERT_LT((PositionOf(cloud, g) - vertex).norm(), 2e-6f) << g;
    }
  }
}

TEST_P(AvatarTest, OrientationsStayUnitQuaternionsAndTheCloudIsValid) {
  const TestPipeline p = MakePipeline(head_, 64, 9);
  auto avatar = p.NewAvatar();
  SplitMix64 rng(10);
  for (int f = 0; f < 4; ++f) {
    const GaussianCloud& cloud = avatar->Animate(RandomFrame(rng, *head_));
    for (int g = 0; g < cloud.size(); ++g) {
      const float n = Eigen::Map<const Eigen::Vector4f>(cloud.rotations.data() + 4 * g).norm();
      ASSERT_NEAR(n, 1.0f, 1e-5f) << g;
    }
    EXPECT_TRUE(ValidateGaussianCloud(cloud).ok());
  }
}

TEST_P(AvatarTest, BitIdenticalAcrossRunsAndThreadCounts) {
  const TestPipeline one = MakePipeline(head_, 64, 11, 1);
  const TestPipeline two = MakePipeline(head_, 64, 11, 2);
  const std::vector<float>& m1 = one.identity->generated->maps.values;
  const std::vector<float>& m2 = two.identity->generated->maps.values;
  ASSERT_EQ(std::memcmp(m1.data(), m2.data(), m1.size() * sizeof(float)), 0) << "identity maps";
  auto a1 = one.NewAvatar();
  auto a2 = two.NewAvatar();
  SplitMix64 rng1(12), rng2(12);
  for (int f = 0; f < 3; ++f) {
    const GaussianCloud& c1 = a1->Animate(RandomFrame(rng1, *head_));
    const GaussianCloud& c2 = a2->Animate(RandomFrame(rng2, *head_));
    for (auto [x, y] : {std::pair{&c1.positions, &c2.positions}, {&c1.rotations, &c2.rotations},
                        {&c1.scales, &c2.scales}, {&c1.opacities, &c2.opacities}, {&c1.sh, &c2.sh}}) {
      ASSERT_EQ(x->size(), y->size());
      ASSERT_EQ(std::memcmp(x->data(), y->data(), x->size() * sizeof(float)), 0) << "frame " << f;
    }
  }
}

TEST_P(AvatarTest, OutsideTheFaceMaskAttributesAreBitIdenticalAcrossExpressions) {
  const TestPipeline p = MakePipeline(head_, 64, 13);
  auto avatar = p.NewAvatar(SkinningOptions{.rotate_sh = false});
  FlameParams a, b;
  a.expr = {0, 1.2f, 0, 1.0f};  // smile, brows up
  b.expr = {0.8f, 0, 1.0f, 0, 1.2f, 0.6f};
  b.jaw_pose = {0.3f, 0, 0};
  b.eyelids = {0.7f, 0.2f};
  const GaussianCloud ca = avatar->Animate(a);
  const GaussianCloud& cb = avatar->Animate(b);
  std::vector<bool> reads_mask(ca.size(), false);
  for (int g : p.rig->expression_gaussians) reads_mask[g] = true;
  int outside = 0, changed_inside = 0;
  for (int g = 0; g < ca.size(); ++g) {
    const bool same = std::memcmp(&ca.scales[3 * g], &cb.scales[3 * g], 3 * sizeof(float)) == 0 &&
                      ca.opacities[g] == cb.opacities[g] &&
                      std::memcmp(&ca.sh[12 * g], &cb.sh[12 * g], 12 * sizeof(float)) == 0;
    if (!reads_mask[g]) {
      ASSERT_TRUE(same) << "Gaussian " << g << " outside M changed with the expression";
      ++outside;
    } else if (!same) {
      ++changed_inside;
    }
  }
  EXPECT_GT(outside, 0);
  if (!p.rig->expression_gaussians.empty()) {
    EXPECT_GT(changed_inside, 0) << "the expression branch did nothing";
  }
  // Composed maps: identical to Ā outside M, and position/scale identical outside the mouth.
  const AttributeMaps delta = RunExpressionBranch(p, b, avatar->posed());
  const AttributeMaps composed = ComposeMapsReference(p.identity->generated->maps, delta, p.rig->masks);
  const AttributeMaps& mean = p.identity->generated->maps;
  int moved = 0;
  for (int t = 0; t < mean.resolution * mean.resolution; ++t) {
    for (int c = 0; c < kAttrChannels; ++c) {
      const bool allowed = p.rig->masks.face[t] && (c >= kAttrRotation || p.rig->masks.mouth[t]);
      if (!allowed) {
        ASSERT_EQ(composed.texel(t)[c], mean.texel(t)[c]) << "texel " << t << " channel " << c;
      }
      moved += allowed && composed.texel(t)[c] != mean.texel(t)[c];
    }
  }
  if (!p.rig->expression_gaussians.empty()) {
    EXPECT_GT(moved, 0);
  }
}

TEST_P(AvatarTest, NearestBlendweightAblationChangesOnlyBlendedGaussians) {
  const TestPipeline p = MakePipeline(head_, 64, 14);
  auto barycentric = p.NewAvatar();
  auto nearest = p.NewAvatar(SkinningOptions{.nearest_blendweight = true});
  FlameParams f;
  f.rotation = {0.1f, 0.5f, 0};
  f.neck_pose = {0.3f, 0.2f, 0};
  f.jaw_pose = {0.25f, 0, 0};
  const GaussianCloud& a = barycentric->Animate(f);
  const GaussianCloud& b = nearest->Animate(f);
  int differ = 0;
  for (int g = 0; g < a.size(); ++g) {
    const Eigen::Vector3i& v = p.rig->bindings->vertices[g];
    const bool uniform = head_->weights.row(v[0]) == head_->weights.row(v[1]) &&
                         head_->weights.row(v[0]) == head_->weights.row(v[2]);
    const float d = (PositionOf(a, g) - PositionOf(b, g)).norm();
    if (uniform) {
      ASSERT_LT(d, 1e-6f) << g;
    } else if (d > 1e-5f) {
      ++differ;
    }
  }
  EXPECT_GT(differ, 0);
}

INSTANTIATE_TEST_SUITE_P(Heads, AvatarTest, ::testing::Values(Head::kProcedural, Head::kSyntheticFlame),
                         [](const ::testing::TestParamInfo<Head>& info) {
                           return info.param == Head::kProcedural ? "Procedural" : "SyntheticFlameNpz";
                         });

TEST(AvatarRig, PolarRotationMatchesSvd) {
  SplitMix64 rng(2);
  for (int i = 0; i < 200; ++i) {
    // Blends of two rotations, as LBS makes them.
    auto random_rotation = [&]() {
      return RodriguesSmplx(Vec3d(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5)));
    };
    const double w = rng.Uniform();
    const Mat3d m = w * random_rotation() + (1 - w) * random_rotation();
    const Mat3f fast = PolarRotation(m.cast<float>(), Mat3f::Identity());
    const Mat3d ref = PolarRotationReference(m);
    if (std::abs(m.determinant()) < 1e-3) continue;
    ASSERT_LT((fast.cast<double>() - ref).cwiseAbs().maxCoeff(), 1e-5) << i;
  }
}

}  // namespace
}  // namespace gaia
