#include "core/avatar/skin.h"

#include <array>

#include "core/avatar/gaussian_chunk.h"
#include "core/avatar/polar_rotation.h"
#include "core/render/sh_rotation.h"

namespace gaia {
namespace {

void StoreRotation(const Eigen::Quaternionf& q, int g, GaussianCloud& cloud) {
  float* out = cloud.rotations.data() + 4 * static_cast<size_t>(g);
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

}  // namespace

void Skin(const AvatarRig& rig, const TemplateGaussians& templ, const PosedHead& posed, const FlameParams& frame,
          const SkinningOptions& options, ThreadPool* pool, GaussianCloud& cloud) {
  const UvBindings& b = *rig.bindings;
  const LiftedAttributes& lifted = templ.lifted;
  std::array<Mat3f, kNumJoints> joint_rotation;
  std::array<Eigen::Quaternionf, kNumJoints> joint_quaternion;
  for (int j = 0; j < kNumJoints; ++j) {
    joint_rotation[j] = posed.joint_transforms[j].topLeftCorner<3, 3>();
    joint_quaternion[j] = Eigen::Quaternionf(joint_rotation[j]);
  }
  const Vec3f translation(frame.translation[0], frame.translation[1], frame.translation[2]);
  ForChunks(pool, b.size(), kGaussianChunk, [&](int begin, int end) {
    for (int g = begin; g < end; ++g) {
      const Eigen::Vector3i& v = b.vertices[g];
      const Vec3f& w = b.bary[g];
      Mat34f t;
      if (options.nearest_blendweight) {
        t = posed.vertex_transforms[rig.nearest_vertex[g]];
      } else {
        t = w[0] * posed.vertex_transforms[v[0]] + w[1] * posed.vertex_transforms[v[1]] +
            w[2] * posed.vertex_transforms[v[2]];
      }
      const Vec3f mu_t = Eigen::Map<const Vec3f>(templ.positions.data() + 3 * g);
      const Vec3f mu = t.leftCols<3>() * mu_t + t.col(3) + translation;
      for (int i = 0; i < 3; ++i) cloud.positions[3 * g + i] = mu[i];

      const int joint = options.nearest_blendweight ? -1 : rig.single_joint[g];
      int dominant;
      rig.blend_weights[g].maxCoeff(&dominant);
      const Mat3f r = joint >= 0 ? joint_rotation[joint] : PolarRotation(t.leftCols<3>(), joint_rotation[dominant]);
      const Eigen::Quaternionf q_r = joint >= 0 ? joint_quaternion[joint] : Eigen::Quaternionf(r);
      const float* qt = lifted.rotations.data() + 4 * g;
      StoreRotation((q_r * Eigen::Quaternionf(qt[0], qt[1], qt[2], qt[3])).normalized(), g, cloud);
      if (options.rotate_sh) {
        const float* sh_t = lifted.sh.data() + kShDegree1Floats * g;
        float* sh = cloud.sh.data() + kShDegree1Floats * g;
        for (int c = 0; c < 3; ++c) sh[c] = sh_t[c];
        RotateShBand1(r, sh_t, sh);
      }
    }
  });
  if (frame.eyelids[0] != 0.0f || frame.eyelids[1] != 0.0f) {
    for (const EyelidBinding& e : rig.eyelids) {
      const Vec3f d = frame.eyelids[0] * e.left + frame.eyelids[1] * e.right;
      for (int i = 0; i < 3; ++i) cloud.positions[3 * e.gaussian + i] += d[i];
    }
  }
}

void SkinAgora(const AvatarRig& rig, const LiftedAttributes& lifted, const PosedHead& posed,
               const SkinningOptions& options, ThreadPool* pool, GaussianCloud& cloud) {
  const UvBindings& b = *rig.bindings;
  const Points3f& v = posed.vertices;  // skinned, eyelids and translation included
  const Mat3f r0 = posed.joint_world[0].topLeftCorner<3, 3>();
  const Eigen::Quaternionf q0(r0);
  ForChunks(pool, b.size(), kGaussianChunk, [&](int begin, int end) {
    for (int g = begin; g < end; ++g) {
      const Vec3f mu = InterpolateVertices(b, g, v) + r0 * Eigen::Map<const Vec3f>(lifted.offsets.data() + 3 * g);
      const float* qt = lifted.rotations.data() + 4 * g;
      StoreRotation((q0 * Eigen::Quaternionf(qt[0], qt[1], qt[2], qt[3])).normalized(), g, cloud);
      for (int i = 0; i < 3; ++i) {
        cloud.positions[3 * g + i] = mu[i];
        cloud.scales[3 * g + i] = lifted.scales[3 * g + i];
      }
      cloud.opacities[g] = lifted.opacities[g];
      const float* sh_t = lifted.sh.data() + kShDegree1Floats * g;
      float* sh = cloud.sh.data() + kShDegree1Floats * g;
      for (int i = 0; i < kShDegree1Floats; ++i) sh[i] = sh_t[i];
      if (options.rotate_sh) RotateShBand1(r0, sh_t, sh);
    }
  });
}

}  // namespace gaia
