// File: render_ply_command.cc
//
// `gaia-tool render-ply` (see render_ply_command.h).
//
//   ASSIGN_OR_RETURN(RenderPlyResult r, RunRenderPly({.scene_path = "s.ply",
//                                                     .camera_path = "c.json",
//                                                     .out_path = "o.png", .repeat = 20}));
//   std::printf("median_ms_per_frame=%.3f\n", r.median_ms_per_frame);
#include "tools/render_ply_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/io/camera_json.h"
#include "core/io/ply.h"
#include "core/io/splat.h"
#include "core/render/renderer.h"
#include "core/util/status_macros.h"
#include "tools/image_io.h"

namespace gaia {
namespace {

bool EndsWithNoCase(std::string_view text, std::string_view suffix) {
  if (text.size() < suffix.size()) return false;
  const std::string_view tail = text.substr(text.size() - suffix.size());
  for (size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(tail[i])) != suffix[i]) return false;
  }
  return true;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

absl::StatusOr<Vec3f> ParseBackground(std::string_view input) {
  const absl::string_view text(input.data(), input.size());
  const std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  if (parts.size() != 3) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--background: '%s' must be three comma-separated numbers r,g,b", text));
  }
  Vec3f rgb;
  for (int c = 0; c < 3; ++c) {
    float value = 0;
    if (!absl::SimpleAtof(parts[c], &value) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("--background: component %d '%s' is not a finite number", c, parts[c]));
    }
    rgb[c] = value;
  }
  return rgb;
}

absl::StatusOr<GaussianCloud> ReadGaussianScene(const std::string& path) {
  if (EndsWithNoCase(path, ".ply")) return ReadGaussianPly(path);
  if (EndsWithNoCase(path, ".splat")) return ReadSplat(path);
  return absl::InvalidArgumentError(
      absl::StrFormat("scene '%s': expected a .ply or .splat file", path));
}

absl::Status ValidateRenderPlyOptions(const RenderPlyOptions& options) {
  if (options.scene_path.empty()) {
    return absl::InvalidArgumentError("render-ply: expected a SCENE.ply or SCENE.splat argument");
  }
  if (!EndsWithNoCase(options.scene_path, ".ply") &&
      !EndsWithNoCase(options.scene_path, ".splat")) {
    return absl::InvalidArgumentError(
        absl::StrFormat("render-ply: scene '%s' must end in .ply or .splat", options.scene_path));
  }
  if (options.camera_path.empty()) return absl::InvalidArgumentError("--camera is required");
  if (options.out_path.empty()) return absl::InvalidArgumentError("--out is required");
  if (!EndsWithNoCase(options.out_path, ".png")) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--out: '%s' must end in .png", options.out_path));
  }
  if (options.sh_degree < -1 || options.sh_degree > kMaxShDegree) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--sh-degree: %d must be in [0, %d]", options.sh_degree, kMaxShDegree));
  }
  if (options.threads < 0 || options.threads > kMaxRenderThreads) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "--threads: %d must be in [0, %d] (0 = all hardware threads)", options.threads, kMaxRenderThreads));
  }
  if (options.repeat < 1 || options.repeat > kMaxRenderRepeat) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--repeat: %d must be in [1, %d]", options.repeat, kMaxRenderRepeat));
  }
  return ParseBackground(options.background).status();
}

absl::StatusOr<RenderPlyResult> RunRenderPly(const RenderPlyOptions& options) {
  RETURN_IF_ERROR(ValidateRenderPlyOptions(options));
  ASSIGN_OR_RETURN(const Vec3f background, ParseBackground(options.background));
  ASSIGN_OR_RETURN(const GaussianCloud cloud, ReadGaussianScene(options.scene_path));
  ASSIGN_OR_RETURN(const Camera camera, ReadCameraJson(options.camera_path));

  RenderOptions render_options;
  render_options.background = background;
  render_options.sh_degree = options.sh_degree;
  Renderer renderer(options.threads);
  RenderOutput output;
  std::vector<double> ms;
  ms.reserve(options.repeat);
  for (int r = 0; r < options.repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    renderer.Render(cloud, camera, render_options, output);
    const auto end = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
  }

  RgbImage image;
  image.width = output.width;
  image.height = output.height;
  image.rgb = std::move(output.rgb);
  RETURN_IF_ERROR(WritePngDisplay(options.out_path, image));

  RenderPlyResult result;
  result.width = output.width;
  result.height = output.height;
  result.gaussians = cloud.size();
  result.frames = options.repeat;
  result.median_ms_per_frame = Median(std::move(ms));
  result.kernel = renderer.kernel_name();
  return result;
}

}  // namespace gaia
