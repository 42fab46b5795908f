#include "core/generator/generator.h"

namespace gaia {

std::array<float, 25> FrontalCameraLabel() {
  // cam2world: camera at +2.7 on the head's z axis looking at the origin, OpenCV axes (x right =
  // world +x, y down = world −y, z forward = world −z); intrinsics fx = fy = 4.2647, c = 0.5.
  return {1, 0, 0, 0,  0, -1, 0, 0,  0, 0, -1, 2.7f,  0, 0, 0, 1,
          4.2647f, 0, 0.5f,  0, 4.2647f, 0.5f,  0, 0, 1};
}

}  // namespace gaia
