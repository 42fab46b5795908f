#include "core/head/procedural/procedural_mesh.h"

namespace gaia::procedural {

Eigen::Vector4d IslandRect(Island island) {
  switch (island) {
    // The scalp's map leaves the face's longitudes free below the hairline (local u in [1/3,
    // 2/3], v < 0.8445): the ears and eyeballs are packed into that hole.
    case Island::kFace: return {0.004, 0.300, 0.600, 0.996};
    case Island::kScalp: return {0.604, 0.004, 0.996, 0.996};
    case Island::kNeck: return {0.304, 0.004, 0.600, 0.296};
    case Island::kLeftEar: return {0.738, 0.007, 0.862, 0.207};
    case Island::kRightEar: return {0.738, 0.211, 0.862, 0.411};
    case Island::kLeftEyeball: return {0.738, 0.415, 0.862, 0.625};
    case Island::kRightEyeball: return {0.738, 0.629, 0.862, 0.836};
    case Island::kMouthCavity: return {0.004, 0.152, 0.300, 0.296};
    case Island::kUpperTeeth: return {0.004, 0.078, 0.300, 0.148};
    case Island::kLowerTeeth: return {0.004, 0.004, 0.300, 0.074};
    case Island::kCount: break;
  }
  return {0, 0, 0, 0};
}

int Mesh::AddUv(Island island, Vec2d local) {
  const Eigen::Vector4d r = IslandRect(island);
  uv.emplace_back(r[0] + (r[2] - r[0]) * Clamp(local.x(), 0.0, 1.0),
                  r[1] + (r[3] - r[1]) * Clamp(local.y(), 0.0, 1.0));
  return static_cast<int>(uv.size()) - 1;
}

}  // namespace gaia::procedural
