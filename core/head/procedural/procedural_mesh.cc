#include "core/head/procedural/procedural_mesh.h"

namespace gaia::procedural {

Eigen::Vector4d IslandRect(Island island) {
  switch (island) {
    case Island::kFace: return {0.004, 0.404, 0.588, 0.996};
    case Island::kHairShell: return {0.592, 0.404, 0.996, 0.996};
    case Island::kScalp: return {0.004, 0.004, 0.620, 0.400};
    case Island::kNeck: return {0.624, 0.004, 0.996, 0.400};
    case Island::kLeftEar: return {0.725, 0.41, 0.79, 0.47};
    case Island::kRightEar: return {0.795, 0.41, 0.86, 0.47};
    case Island::kLeftEyeball: return {0.725, 0.48, 0.79, 0.55};
    case Island::kRightEyeball: return {0.795, 0.48, 0.86, 0.55};
    case Island::kMouthCavity: return {0.21, 0.01, 0.41, 0.08};
    case Island::kUpperTeeth: return {0.21, 0.09, 0.41, 0.12};
    case Island::kLowerTeeth: return {0.21, 0.13, 0.41, 0.16};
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
