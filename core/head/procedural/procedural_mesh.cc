#include "core/head/procedural/procedural_mesh.h"

namespace gaia::procedural {

Eigen::Vector4d IslandRect(Island island) {
  switch (island) {
    case Island::kFace: return {0.01, 0.39, 0.49, 0.99};
    case Island::kScalp: return {0.51, 0.39, 0.99, 0.99};
    case Island::kNeck: return {0.51, 0.26, 0.99, 0.37};
    case Island::kLeftEar: return {0.01, 0.20, 0.12, 0.37};
    case Island::kRightEar: return {0.13, 0.20, 0.24, 0.37};
    case Island::kLeftEyeball: return {0.26, 0.26, 0.37, 0.37};
    case Island::kRightEyeball: return {0.38, 0.26, 0.49, 0.37};
    case Island::kMouthCavity: return {0.01, 0.01, 0.49, 0.18};
    case Island::kUpperTeeth: return {0.51, 0.13, 0.99, 0.24};
    case Island::kLowerTeeth: return {0.51, 0.01, 0.99, 0.12};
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
