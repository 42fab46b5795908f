// A steady-state frame allocates nothing: global operator new is replaced (for this test binary)
// by a counting version, and a second identical frame must not call it.
#include <atomic>
#include <cstdlib>
#include <new>

#include "core/render/renderer.h"
#include "core/render/test_scenes.h"
#include "gtest/gtest.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (libgrpc calls it): otherwise its memory would come from the runtime's
// allocator (ASan's, in a sanitizer build) and be freed here with free().
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace gaia {
namespace {

TEST(RendererAllocations, SteadyStateFramesAllocateNothing) {
  const GaussianCloud cloud = HeadShellScene(20000);
  const Camera camera = HeadShellCamera(160, 128);
  RenderOptions options;
  options.depth = true;
  Renderer renderer(2);
  RenderOutput out;
  // Both frame-buffer sets (the renderer alternates two) get sized.
  renderer.Render(cloud, camera, options, out);
  renderer.Render(cloud, camera, options, out);
  const long before = g_allocations.load();
  for (int i = 0; i < 4; ++i) renderer.Render(cloud, camera, options, out);
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter is live: a first frame at a new size does allocate.
  renderer.Render(cloud, HeadShellCamera(320, 256), options, out);
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_GT(renderer.last_stats().instances, 0);
}

}  // namespace
}  // namespace gaia
