// Renderer: preprocess (parallel over Gaussians) → bin (one radix sort by depth, scatter into
// tile lists) → raster (parallel over tiles, dynamic scheduling, SIMD kernel). Every buffer is
// owned here and reused: a steady-state frame allocates nothing.
#include "core/render/renderer.h"

#include <chrono>

#include "core/render/internal/bin.h"
#include "core/render/internal/preprocess.h"
#include "core/render/internal/raster.h"
#include "core/render/render_constants.h"
#include "core/util/timing.h"

namespace gaia {

struct Renderer::Impl {
  Impl(std::unique_ptr<ThreadPool> own, ThreadPool* borrowed, RasterKernel choice)
      : owned_pool(std::move(own)), pool(borrowed ? *borrowed : *owned_pool), scratch(pool.num_threads()) {
    const bool avx512 = choice != RasterKernel::kAvx2 && render_internal::CpuHasAvx512();
    kernel = avx512 ? render_internal::RasterTileAvx512() : render_internal::RasterTileAvx2();
    kernel_name = avx512 ? "avx512" : "avx2";
  }

  std::unique_ptr<ThreadPool> owned_pool;  // null when the pool is borrowed
  ThreadPool& pool;
  // Per-frame buffers, reused. (The preprocess writes the records with streaming stores, so
  // rewriting the lines the previous frame's raster read on both cores costs no ownership
  // transfers: two alternating sets, the earlier remedy, no longer paid.)
  render_internal::ProjectedSplats splats;
  render_internal::BinScratch bin;
  render_internal::TileLists lists;
  std::vector<render_internal::RasterScratch> scratch;  // one per worker
  render_internal::RasterTileFn kernel;
  const char* kernel_name;
};

Renderer::Renderer(ThreadPool* pool, RasterKernel kernel) : impl_(std::make_unique<Impl>(nullptr, pool, kernel)) {}
Renderer::Renderer(int num_threads, RasterKernel kernel)
    : impl_(std::make_unique<Impl>(std::make_unique<ThreadPool>(num_threads), nullptr, kernel)) {}
Renderer::~Renderer() = default;

const char* Renderer::kernel_name() const { return impl_->kernel_name; }

void Renderer::Render(const GaussianCloud& cloud, const Camera& camera, const RenderOptions& options,
                      RenderOutput& out) {
  Impl& m = *impl_;
  const int n = cloud.size();
  const int tiles_x = (camera.width + kTileSize - 1) / kTileSize;
  const int tiles_y = (camera.height + kTileSize - 1) / kTileSize;
  out.Resize(camera.width, camera.height, options.depth);

  render_internal::ProjectedSplats& splats = m.splats;
  auto start = std::chrono::steady_clock::now();
  splats.Resize(n);
  constexpr int kChunk = 4096;
  m.pool.ParallelFor((n + kChunk - 1) / kChunk, [&](int c, int) {
    render_internal::PreprocessRange(cloud, camera, options, c * kChunk, std::min(n, (c + 1) * kChunk),
                                     splats);
  });
  stats_.preprocess_ms = MsSince(start);

  start = std::chrono::steady_clock::now();
  render_internal::BinSplats(splats, n, tiles_x, tiles_y, m.pool, m.bin, m.lists);
  stats_.sort_ms = MsSince(start);
  stats_.visible = static_cast<int64_t>(m.bin.items.size());
  stats_.instances = static_cast<int64_t>(m.lists.entries.size());

  // Size every worker's scratch for the longest tile list now, so which worker draws which tile
  // (dynamic scheduling) never decides whether a frame allocates.
  int64_t longest = 0;
  for (size_t t = 0; t + 1 < m.lists.offsets.size(); ++t) {
    longest = std::max(longest, m.lists.offsets[t + 1] - m.lists.offsets[t]);
  }
  for (render_internal::RasterScratch& scratch : m.scratch) scratch.Reserve(static_cast<size_t>(longest));

  start = std::chrono::steady_clock::now();
  render_internal::RasterJob job;
  job.splats = &splats;
  job.lists = &m.lists;
  job.width = camera.width;
  job.height = camera.height;
  job.background = options.background;
  job.out = &out;
  m.pool.ParallelFor(tiles_x * tiles_y, [&](int tile, int worker) { m.kernel(job, tile, m.scratch[worker]); });
  stats_.raster_ms = MsSince(start);
}

}  // namespace gaia
