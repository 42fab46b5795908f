// File: renderer.h
//
// The 3D Gaussian splatting forward pass with Inria's semantics (splatting.md §1): EWA
// projection with the 1.3·tan(fov) Jacobian clamp, +0.3 dilation, radius ceil(3·sqrt(λmax)),
// near cull z ≤ 0.2, 16×16 tiles, front-to-back per tile, α = min(0.99, o·e^power), skip
// α < 1/255, stop before the Gaussian that would take T below 1e-4, SH colour max(c + 0.5, 0),
// out = C + T·background. Pixel centres are at (i + 0.5, j + 0.5) (camera.h).
//
// Two implementations: RenderReference() (render_reference.h: scalar, plain, for tests) and
// Renderer (binned with one radix sort by depth, SIMD across pixels — AVX2, or AVX-512 when the
// CPU has it —, exact per-row culling, multithreaded over tiles, buffers reused across frames).
//
//   Renderer renderer(&pool);       // one per thread that renders; owns its scratch buffers
//   RenderOutput out;
//   renderer.Render(cloud, camera, RenderOptions{}, out);
//
// The parallel stages run on a ThreadPool handed to the renderer, so one pool serves the whole
// frame (avatar and render) of a service or tool; a renderer made with a thread count owns one.
#pragma once

#include <cstdint>
#include <memory>

#include "core/render/camera.h"
#include "core/render/gaussian_cloud.h"
#include "core/render/render_types.h"
#include "core/util/parallel.h"

namespace gaia {

// Wall-clock split of the last frame, milliseconds, and the work it did.
struct RenderStats {
  double preprocess_ms = 0, sort_ms = 0, raster_ms = 0;
  int64_t visible = 0;     // Gaussians that survived the preprocess culls
  int64_t instances = 0;   // (Gaussian, tile) pairs
};

// Which raster kernel to run: kAuto picks AVX-512 when the CPU has it, else AVX2; kAvx512 on a
// CPU without it falls back to AVX2 (kernel_name() tells).
enum class RasterKernel { kAuto, kAvx2, kAvx512 };

class Renderer {
 public:
  // Runs on `pool` (borrowed: it must outlive the renderer and not run other work during Render).
  explicit Renderer(ThreadPool* pool, RasterKernel kernel = RasterKernel::kAuto);
  // On a pool of its own of num_threads (0: all hardware threads).
  explicit Renderer(int num_threads = 0, RasterKernel kernel = RasterKernel::kAuto);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // `cloud` must pass ValidateGaussianCloud and `camera` ValidateCamera (checked by callers at
  // the edge). Allocates only when the scene or image grows.
  void Render(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
              RenderOutput& out);

  const RenderStats& last_stats() const { return stats_; }
  // "avx512" or "avx2": the raster kernel this CPU dispatched to.
  const char* kernel_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderStats stats_;
};

}  // namespace gaia
