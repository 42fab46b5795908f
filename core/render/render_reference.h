// File: render_reference.h
//
// RenderReference: the splatting forward pass of renderer.h written plainly — per Gaussian,
// then per tile, then per pixel, scalar float math in the order of the specification, std::exp,
// a stable sort by (tile, depth). Slow on purpose; the fast Renderer is tested against it.
#pragma once

#include "core/render/camera.h"
#include "core/render/gaussian_cloud.h"
#include "core/render/render_types.h"

namespace gaia {

RenderOutput RenderReference(const GaussianCloud& cloud, const Camera& camera,
                             const RenderOptions& options);

}  // namespace gaia
