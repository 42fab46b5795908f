#include "core/uv/skinning_bindings.h"

namespace gaia {

void BindSkinning(const HeadModel& head, AvatarRig& rig) {
  const UvBindings& b = *rig.bindings;
  rig.blend_weights.resize(b.size());
  rig.single_joint.assign(b.size(), -1);
  rig.nearest_vertex.resize(b.size());
  for (int g = 0; g < b.size(); ++g) {
    Eigen::Matrix<float, kNumJoints, 1> w = Eigen::Matrix<float, kNumJoints, 1>::Zero();
    int nearest = 0;
    for (int k = 0; k < 3; ++k) {
      w += b.bary[g][k] * head.weights.row(b.vertices[g][k]).transpose();
      if (b.bary[g][k] > b.bary[g][nearest]) nearest = k;
    }
    rig.blend_weights[g] = w;
    rig.nearest_vertex[g] = b.vertices[g][nearest];
    int j;
    if (w.maxCoeff(&j) >= 1.0f - 1e-6f) rig.single_joint[g] = j;
  }
  if (!head.has_eyelids()) return;
  for (int g = 0; g < b.size(); ++g) {
    const Vec3f l = InterpolateVertices(b, g, head.l_eyelid);
    const Vec3f r = InterpolateVertices(b, g, head.r_eyelid);
    if (l.squaredNorm() > 0.0f || r.squaredNorm() > 0.0f) rig.eyelids.push_back({g, l, r});
  }
}

}  // namespace gaia
