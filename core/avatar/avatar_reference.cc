#include "core/avatar/avatar_reference.h"

#include <Eigen/SVD>

#include "core/uv/bilinear.h"

namespace gaia {

AttributeMaps ComposeMapsReference(const AttributeMaps& mean, const AttributeMaps& delta,
                                   const UvMasks& masks) {
  AttributeMaps out = mean;
  const int texels = mean.resolution * mean.resolution;
  for (int t = 0; t < texels; ++t) {
    if (!masks.face[t]) continue;
    for (int c = 0; c < kAttrChannels; ++c) {
      const bool geometric = c < kAttrRotation;  // position and scale offsets
      if (geometric && !masks.mouth[t]) continue;
      out.texel(t)[c] += delta.texel(t)[c];
    }
  }
  return out;
}

GaussianCloud LiftReference(const AttributeMaps& maps, const UvBindings& bindings,
                            const Points3f& v_t, const ActivationConstants& k) {
  GaussianCloud cloud(bindings.size(), 1);
  float a[kAttrChannels];
  for (int g = 0; g < bindings.size(); ++g) {
    const Vec2d uv = bindings.uv(g).cast<double>();
    for (int c = 0; c < kAttrChannels; ++c) {
      a[c] = SampleBilinearReference(maps.values, maps.resolution, kAttrChannels, c, uv);
    }
    Vec3d p = Vec3d::Zero();
    for (int i = 0; i < 3; ++i) {
      p += double(bindings.bary[g][i]) * v_t.row(bindings.vertices[g][i]).transpose().cast<double>();
    }
    cloud.SetPosition(g, (p + ActivatePositionOffset(a + kAttrPosition, k).cast<double>()).cast<float>());
    cloud.SetScale(g, ActivateScale(a + kAttrScale, k));
    cloud.SetRotation(g, ActivateRotation(a + kAttrRotation, k));
    cloud.opacities[g] = ActivateOpacity(a[kAttrOpacity], k);
    ActivateColor(a + kAttrColor, cloud.sh_of(g), k);
  }
  return cloud;
}

Mat3d PolarRotationReference(const Mat3d& m) {
  Eigen::JacobiSVD<Mat3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Mat3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    r = u * svd.matrixV().transpose();
  }
  return r;
}

GaussianCloud SkinReference(const GaussianCloud& templ, const HeadModel& head,
                            const UvBindings& bindings, const PosedHead& posed,
                            const FlameParams& params, const SkinningOptions& options) {
  GaussianCloud out = templ;
  for (int g = 0; g < templ.size(); ++g) {
    Eigen::Matrix<double, kNumJoints, 1> w = Eigen::Matrix<double, kNumJoints, 1>::Zero();
    int nearest = 0;
    for (int i = 0; i < 3; ++i) {
      if (bindings.bary[g][i] > bindings.bary[g][nearest]) nearest = i;
    }
    for (int i = 0; i < 3; ++i) {
      const double b = options.nearest_blendweight ? (i == nearest ? 1.0 : 0.0) : bindings.bary[g][i];
      w += b * head.weights.row(bindings.vertices[g][i]).transpose().cast<double>();
    }
    Mat4d t = Mat4d::Zero();
    for (int j = 0; j < kNumJoints; ++j) t += w[j] * posed.joint_transforms[j].cast<double>();
    const Vec3d mu(templ.positions[3 * g], templ.positions[3 * g + 1], templ.positions[3 * g + 2]);
    Vec3d p = t.topLeftCorner<3, 3>() * mu + t.topRightCorner<3, 1>();
    if (head.has_eyelids()) {
      for (int i = 0; i < 3; ++i) {
        const int v = bindings.vertices[g][i];
        p += double(bindings.bary[g][i]) *
             (params.eyelids[0] * head.l_eyelid.row(v).transpose().cast<double>() +
              params.eyelids[1] * head.r_eyelid.row(v).transpose().cast<double>());
      }
    }
    p += Vec3d(params.translation[0], params.translation[1], params.translation[2]);
    out.SetPosition(g, p.cast<float>());
    const Mat3d r = PolarRotationReference(t.topLeftCorner<3, 3>());
    const Eigen::Quaterniond q_t(templ.rotations[4 * g], templ.rotations[4 * g + 1],
                                 templ.rotations[4 * g + 2], templ.rotations[4 * g + 3]);
    const Eigen::Quaterniond q = Eigen::Quaterniond(r) * q_t;
    out.SetRotation(g, Eigen::Vector4f(q.w(), q.x(), q.y(), q.z()));
    if (options.rotate_sh) {
      float* sh = out.sh_of(g);
      const float* sh_t = templ.sh_of(g);
      for (int c = 0; c < 3; ++c) {
        // Band 1 as a vector: colour = C1·d·v with v = (−k3, −k1, k2).
        const Vec3d v(-sh_t[9 + c], -sh_t[3 + c], sh_t[6 + c]);
        const Vec3d rv = r * v;
        sh[3 + c] = static_cast<float>(-rv.y());
        sh[6 + c] = static_cast<float>(rv.z());
        sh[9 + c] = static_cast<float>(-rv.x());
      }
    }
  }
  return out;
}

}  // namespace gaia
