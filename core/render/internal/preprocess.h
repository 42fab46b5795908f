// File: preprocess.h (internal to the fast renderer)
//
// Per-Gaussian preprocess of the 3DGS forward pass (splatting.md §1.2): near cull, 3D and 2D
// covariance (Jacobian clamp 1.3·tan(fov), +0.3 dilation), conic, radius ceil(3·sqrt(λmax)) and
// the reference tile rectangle, narrowed to the bounding box of the α ≥ 1/255 ellipse (tiles it
// removes hold no pixel with α ≥ 1/255, so no pixel changes), and the SH colour.
#pragma once

#include "core/render/camera.h"
#include "core/render/gaussian_cloud.h"
#include "core/render/internal/splats.h"
#include "core/render/render_types.h"

namespace gaia::render_internal {

// Fills out[begin, end). `out` must be sized to the cloud.
void PreprocessRange(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
                     int begin, int end, ProjectedSplats& out);

// The SH degree used for a render: options.sh_degree < 0 → the cloud's, else the smaller.
int EffectiveShDegree(const GaussianCloud& cloud, const RenderOptions& options);

}  // namespace gaia::render_internal
