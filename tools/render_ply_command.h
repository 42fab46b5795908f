// File: render_ply_command.h
//
// `gaia-tool render-ply`: renders a Gaussian scene (3DGS .ply or antimatter15 .splat, chosen by
// extension) from a camera JSON (camera.h) with the fast Renderer and writes the image as an
// 8-bit PNG. The renderer's colours are display-referred (as in 3DGS), so they are written as
// they are (WritePngDisplay), clamped to [0, 1], with no sRGB transfer applied.
//
//   gaia-tool render-ply SCENE.ply --camera CAM.json [--background r,g,b] [--sh-degree D]
//                        [--repeat N] --out OUT.png
//
// With --repeat N the scene is rendered N times; the median wall time of the Render calls alone
// (no file I/O) is reported, and gaia-tool prints it as `median_ms_per_frame=<x>`.
//
//   RenderPlyOptions options{.scene_path = "scene.ply", .camera_path = "cam.json",
//                            .out_path = "out.png"};
//   ASSIGN_OR_RETURN(RenderPlyResult result, RunRenderPly(options));
#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/render/gaussian_cloud.h"
#include "core/util/math.h"

namespace gaia {

inline constexpr int kMaxRenderRepeat = 10000;
inline constexpr int kMaxRenderThreads = 256;

struct RenderPlyOptions {
  std::string scene_path;            // .ply or .splat (any case)
  std::string camera_path;           // camera JSON
  std::string out_path;              // .png
  std::string background = "1,1,1";  // "r,g,b", three finite numbers (clamped in the PNG)
  int sh_degree = -1;                // 0..3, or −1 for the scene's degree
  int repeat = 1;                    // 1..kMaxRenderRepeat
  int threads = 0;                   // render threads, 1..kMaxRenderThreads; 0 = all hardware threads
};

struct RenderPlyResult {
  int width = 0, height = 0;
  int gaussians = 0;
  int frames = 0;
  double median_ms_per_frame = 0;
  std::string kernel;  // Renderer::kernel_name()
};

// "r,g,b" → three finite floats. INVALID_ARGUMENT naming --background otherwise.
absl::StatusOr<Vec3f> ParseBackground(std::string_view text);

// Reads a .ply (ReadGaussianPly) or .splat (ReadSplat) file, by extension.
absl::StatusOr<GaussianCloud> ReadGaussianScene(const std::string& path);

// Checks every option (before touching any file), reads the scene and camera, renders
// `repeat` times and writes the PNG. INVALID_ARGUMENT names the flag.
absl::Status ValidateRenderPlyOptions(const RenderPlyOptions& options);
absl::StatusOr<RenderPlyResult> RunRenderPly(const RenderPlyOptions& options);

}  // namespace gaia
