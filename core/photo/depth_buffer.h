// File: depth_buffer.h
//
// DepthBuffer: the nearest camera-space depth z of a triangle mesh at every pixel of a camera's
// image (a z-buffer), for visibility tests of surface points seen in a photo. Triangles are
// rasterized at pixel centres (camera.h's convention: pixel (i, j) centred at (i + 0.5, j + 0.5));
// depth is interpolated perspective-correctly (1/z linear in the image). Triangles with a corner
// at z ≤ camera.znear are skipped. The buffer may be coarser than the image (`scale` < 1: a pixel
// of the buffer covers 1/scale image pixels), which is enough for visibility with a tolerance.
//
//   DepthBuffer depth = RasterizeDepth(camera_space_vertices, head.faces, camera, 0.5);
//   bool visible = z <= depth.At(u, v) + 0.004;
#pragma once

#include <limits>
#include <vector>

#include "core/render/camera.h"
#include "core/util/math.h"

namespace gaia {

struct DepthBuffer {
  int width = 0, height = 0;
  double scale = 1;         // buffer pixels per image pixel
  std::vector<float> z;     // [height·width], +inf where nothing was drawn

  // The depth at image coordinates (u, v) (nearest buffer pixel); +inf outside.
  float At(double u, double v) const {
    const int x = static_cast<int>(u * scale), y = static_cast<int>(v * scale);
    if (u < 0 || v < 0 || x >= width || y >= height) return std::numeric_limits<float>::infinity();
    return z[static_cast<size_t>(y) * width + x];
  }
};

// `camera_points`: [V] vertices already in camera space (x right, y down, z forward).
DepthBuffer RasterizeDepth(const std::vector<Vec3d>& camera_points, const Faces3i& faces, const Camera& camera,
                           double scale);

}  // namespace gaia
