// File: test_scenes.h
//
// Synthetic Gaussian scenes for tests and benchmarks (seeded, deterministic):
//  - RandomCloudScene: splatting.md Appendix A — a box of semi-transparent splats in front of an
//    identity camera with a 60° vertical field of view.
//  - HeadShellScene: splats on a closed head-sized ellipsoid (0.16 × 0.22 × 0.2 m), flattened
//    along the normal, scales from the avatar's activation exp(−3 − softplus(3.2 − a)) (≤ 0.05;
//    about 2 mm at 65K splats, about the spacing, shrunk with it for denser clouds), mostly
//    opaque, SH degree 1,
//    seen by an orbit camera at radius 1.2 (normalized focal 4.2647).
#pragma once

#include <cstdint>

#include "core/render/camera.h"
#include "core/render/gaussian_cloud.h"

namespace gaia {

GaussianCloud RandomCloudScene(int n, uint64_t seed = 12345);
Camera RandomCloudCamera(int width, int height);

GaussianCloud HeadShellScene(int n, uint64_t seed = 7);
Camera HeadShellCamera(int width, int height, double yaw = 0.4);

}  // namespace gaia
