#include "core/avatar/avatar.h"

#include <chrono>

#include "core/attributes/composition.h"
#include "core/avatar/polar_rotation.h"
#include "core/util/timing.h"

namespace gaia {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kChunk = 2048;

// Band 1 of degree-1 SH rotated by R: colour = C1·d·v with v = (−k3, −k1, k2) per channel.
void RotateShBand1(const Mat3f& r, const float* in, float* out) {
  for (int c = 0; c < 3; ++c) {
    const Vec3f rv = r * Vec3f(-in[9 + c], -in[3 + c], in[6 + c]);
    out[3 + c] = -rv.y();
    out[6 + c] = rv.z();
    out[9 + c] = -rv.x();
  }
}

}  // namespace

Avatar::Avatar(std::shared_ptr<const AvatarRig> rig, std::shared_ptr<const Identity> identity,
               const Generator& generator, ThreadPool* pool, SkinningOptions options)
    : rig_(std::move(rig)),
      identity_(std::move(identity)),
      activation_(generator.activation()),
      composition_(generator.composition()),
      options_(options),
      pool_(pool),
      branch_(generator.NewExpressionBranch(identity_->generated)),
      lbs_(*rig_->head),
      delta_(rig_->map_resolution()),
      lifted_(identity_->lifted) {
  params_.shape = identity_->generated->beta;
  cloud_.Resize(rig_->size(), 1);
  cloud_.scales = lifted_.scales;
  cloud_.opacities = lifted_.opacities;
  cloud_.sh = lifted_.sh;
}

const GaussianCloud& Avatar::Animate(const FlameParams& frame) {
  auto start = Clock::now();
  params_.expr = frame.expr;
  params_.eyelids = frame.eyelids;
  params_.rotation = frame.rotation;
  params_.neck_pose = frame.neck_pose;
  params_.jaw_pose = frame.jaw_pose;
  params_.eyes_pose = frame.eyes_pose;
  params_.translation = frame.translation;
  lbs_.Pose(params_, posed_);
  timings_.lbs_ms = MsSince(start);

  start = Clock::now();
  ExpressionInput input;
  input.expr = params_.expr;
  input.jaw_pose = params_.jaw_pose;
  input.eyelids = params_.eyelids;
  input.posed = &posed_;
  input.pool = pool_;
  branch_->Generate(input, delta_);
  timings_.expression_ms = MsSince(start);

  start = Clock::now();
  if (composition_ == Composition::kAgora) {
    ComposeAgora();
    timings_.lift_ms = MsSince(start);
    return cloud_;
  }
  LiftExpressionGaussians();
  timings_.lift_ms = MsSince(start);

  start = Clock::now();
  Skin(params_);
  timings_.skin_ms = MsSince(start);
  return cloud_;
}

void Avatar::ComposeAgora() {
  const AttributeMaps& mean = identity_->generated->maps;
  const UvBindings& b = *rig_->bindings;
  const Points3f& v = posed_.vertices;  // skinned, eyelids and translation included
  const Mat3f r0 = posed_.joint_world[0].topLeftCorner<3, 3>();
  const Eigen::Quaternionf q0(r0);
  ForChunks(pool_, b.size(), kChunk, [&](int begin, int end) {
    float a[kAttrChannels], d[kAttrChannels];
    for (int g = begin; g < end; ++g) {
      SampleTaps(mean, rig_->taps[g], a);
      SampleTaps(delta_, rig_->taps[g], d);
      ComposeAgoraGaussian(a, d, activation_, g, lifted_);
      const Vec3f mu = InterpolateVertices(b, g, v) + r0 * Eigen::Map<const Vec3f>(lifted_.offsets.data() + 3 * g);
      const float* qt = lifted_.rotations.data() + 4 * g;
      const Eigen::Quaternionf q = (q0 * Eigen::Quaternionf(qt[0], qt[1], qt[2], qt[3])).normalized();
      float* out_q = cloud_.rotations.data() + 4 * g;
      out_q[0] = q.w();
      out_q[1] = q.x();
      out_q[2] = q.y();
      out_q[3] = q.z();
      for (int i = 0; i < 3; ++i) {
        cloud_.positions[3 * g + i] = mu[i];
        cloud_.scales[3 * g + i] = lifted_.scales[3 * g + i];
      }
      cloud_.opacities[g] = lifted_.opacities[g];
      const float* sh_t = lifted_.sh.data() + kShDegree1Floats * g;
      float* sh = cloud_.sh.data() + kShDegree1Floats * g;
      for (int i = 0; i < kShDegree1Floats; ++i) sh[i] = sh_t[i];
      if (options_.rotate_sh) RotateShBand1(r0, sh_t, sh);
    }
  });
}

void Avatar::LiftExpressionGaussians() {
  const AttributeMaps& mean = identity_->generated->maps;
  const UvMasks& masks = rig_->masks;
  const std::vector<int>& list = rig_->expression_gaussians;
  ForChunks(pool_, static_cast<int>(list.size()), kChunk, [&](int begin, int end) {
    float a[kAttrChannels];
    for (int n = begin; n < end; ++n) {
      const int g = list[n];
      const BilinearTaps& taps = rig_->taps[g];
      for (int c = 0; c < kAttrChannels; ++c) a[c] = 0.0f;
      unsigned changed = 0;
      for (int t = 0; t < 4; ++t) {
        const float w = taps.weight[t];
        if (w == 0.0f) continue;
        const int texel = taps.texel[t];
        const float* base = mean.texel(texel);
        const float* d = delta_.texel(texel);
        // Eq. 6 with Sec. 3.4.1–3.4.2: δA inside M only; position and scale only in the mouth.
        const int first = !masks.face[texel] ? kAttrChannels : (masks.mouth[texel] ? 0 : kAttrRotation);
        for (int c = 0; c < first; ++c) a[c] += w * base[c];
        for (int c = first; c < kAttrChannels; ++c) {
          a[c] += w * (base[c] + d[c]);
          if (d[c] != 0.0f) changed |= GroupOfChannel(c);
        }
      }
      // Groups δA left untouched keep the identity's activation (the same function of the same
      // raw values, so the same bits).
      ActivateGroups(a, activation_, changed, g, lifted_);
      CopyGroups(identity_->lifted, kAllGroups & ~changed, g, lifted_);
      for (int i = 0; i < 3; ++i) cloud_.scales[3 * g + i] = lifted_.scales[3 * g + i];
      cloud_.opacities[g] = lifted_.opacities[g];
      if (!options_.rotate_sh) {
        for (int i = 0; i < kShDegree1Floats; ++i) cloud_.sh[12 * g + i] = lifted_.sh[12 * g + i];
      }
    }
  });
}

void Avatar::Skin(const FlameParams& frame) {
  const UvBindings& b = *rig_->bindings;
  const Points3f& v_t = posed_.v_posed;
  std::array<Mat3f, kNumJoints> joint_rotation;
  std::array<Eigen::Quaternionf, kNumJoints> joint_quaternion;
  for (int j = 0; j < kNumJoints; ++j) {
    joint_rotation[j] = posed_.joint_transforms[j].topLeftCorner<3, 3>();
    joint_quaternion[j] = Eigen::Quaternionf(joint_rotation[j]);
  }
  const Vec3f translation(frame.translation[0], frame.translation[1], frame.translation[2]);
  ForChunks(pool_, b.size(), kChunk, [&](int begin, int end) {
    for (int g = begin; g < end; ++g) {
      const Eigen::Vector3i& v = b.vertices[g];
      const Vec3f& w = b.bary[g];
      Mat34f t;
      if (options_.nearest_blendweight) {
        t = posed_.vertex_transforms[rig_->nearest_vertex[g]];
      } else {
        t = w[0] * posed_.vertex_transforms[v[0]] + w[1] * posed_.vertex_transforms[v[1]] +
            w[2] * posed_.vertex_transforms[v[2]];
      }
      const Vec3f mu_t = w[0] * v_t.row(v[0]).transpose() + w[1] * v_t.row(v[1]).transpose() +
                         w[2] * v_t.row(v[2]).transpose() +
                         Eigen::Map<const Vec3f>(lifted_.offsets.data() + 3 * g);
      const Vec3f mu = t.leftCols<3>() * mu_t + t.col(3) + translation;
      for (int i = 0; i < 3; ++i) cloud_.positions[3 * g + i] = mu[i];

      const int joint = options_.nearest_blendweight ? -1 : rig_->single_joint[g];
      int dominant;
      rig_->blend_weights[g].maxCoeff(&dominant);
      const Mat3f r = joint >= 0 ? joint_rotation[joint]
                                 : PolarRotation(t.leftCols<3>(), joint_rotation[dominant]);
      const Eigen::Quaternionf q_r = joint >= 0 ? joint_quaternion[joint] : Eigen::Quaternionf(r);
      const float* qt = lifted_.rotations.data() + 4 * g;
      const Eigen::Quaternionf q = (q_r * Eigen::Quaternionf(qt[0], qt[1], qt[2], qt[3])).normalized();
      float* out_q = cloud_.rotations.data() + 4 * g;
      out_q[0] = q.w();
      out_q[1] = q.x();
      out_q[2] = q.y();
      out_q[3] = q.z();
      if (options_.rotate_sh) {
        const float* sh_t = lifted_.sh.data() + kShDegree1Floats * g;
        float* sh = cloud_.sh.data() + kShDegree1Floats * g;
        for (int c = 0; c < 3; ++c) sh[c] = sh_t[c];
        RotateShBand1(r, sh_t, sh);
      }
    }
  });
  if (frame.eyelids[0] != 0.0f || frame.eyelids[1] != 0.0f) {
    for (const EyelidBinding& e : rig_->eyelids) {
      const Vec3f d = frame.eyelids[0] * e.left + frame.eyelids[1] * e.right;
      for (int i = 0; i < 3; ++i) cloud_.positions[3 * e.gaussian + i] += d[i];
    }
  }
}

}  // namespace gaia
