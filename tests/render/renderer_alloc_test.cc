// A steady-state frame allocates nothing: operator new is counted (tests/allocation_counter.h),
// and a second identical frame must not call it.
#include "core/render/renderer.h"
#include "gtest/gtest.h"
#include "tests/allocation_counter.h"
#include "tests/render/test_scenes.h"

namespace gaia {
namespace GAIA_TEST_FILE {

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
  const long before = AllocationCount();
  for (int i = 0; i < 4; ++i) renderer.Render(cloud, camera, options, out);
  EXPECT_EQ(AllocationCount() - before, 0);
  // The counter is live: a first frame at a new size does allocate.
  renderer.Render(cloud, HeadShellCamera(320, 256), options, out);
  EXPECT_GT(AllocationCount() - before, 0);
  EXPECT_GT(renderer.last_stats().instances, 0);
}

}  // namespace
}  // namespace gaia
