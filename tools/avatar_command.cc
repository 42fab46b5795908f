#include "tools/avatar_command.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/generator/neural/random_weights.h"
#include "core/head/flame_params_json.h"
#include "core/io/camera_json.h"
#include "core/io/file_bytes.h"
#include "core/io/ply.h"
#include "core/util/status_macros.h"
#include "core/uv/uv_bindings.h"
#include "tools/avatar_scene.h"
#include "tools/render_ply_command.h"

namespace gaia {
namespace {

absl::StatusOr<FlameParams> FrameParams(const AvatarCommandOptions& options, const HeadModel& head) {
  FlameParams params;
  if (!options.params_path.empty()) {
    ASSIGN_OR_RETURN(params, ReadFlameParamsJson(options.params_path));
  }
  RETURN_IF_ERROR(ValidateFlameParams(params, head));
  return params;
}

absl::StatusOr<Camera> CommandCamera(const AvatarCommandOptions& options, const AvatarScene& scene) {
  if (!options.camera_path.empty()) return ReadCameraJson(options.camera_path);
  return OrbitCamera(scene.DefaultOrbit(options.yaw, options.pitch, options.radius), options.resolution,
                     options.resolution);
}

// β of a FLAME parameter file shapes the identity; the frame itself keeps the rest.
IdentitySpec SpecOf(const AvatarCommandOptions& options, const FlameParams& params) {
  IdentitySpec spec;
  spec.seed = options.seed;
  spec.beta = params.shape;
  return spec;
}

struct SheetExpression {
  const char* name;
  FlameParams params;
};

std::vector<SheetExpression> SheetExpressions() {
  std::vector<SheetExpression> e(4);
  e[0].name = "neutral";
  e[1].name = "smile";
  e[1].params.expr = {0, 1.1f};
  e[2].name = "jaw open, brows raised";
  e[2].params.expr = {0.6f, 0, 0, 1.2f};
  e[2].params.jaw_pose = {0.28f, 0, 0};
  e[3].name = "blink, frown, gaze";
  e[3].params.expr = {0, 0, 0.8f, 0, 1.0f};
  e[3].params.eyelids = {0.9f, 0.9f};
  return e;
}

void Paste(const RgbImage& tile, int x0, int y0, RgbImage& sheet) {
  for (int y = 0; y < tile.height; ++y) {
    for (int x = 0; x < tile.width; ++x) SetPixel(sheet, x0 + x, y0 + y, PixelAt(tile, x, y));
  }
}

}  // namespace

absl::Status ValidateAvatarCommandOptions(const AvatarCommandOptions& o) {
  if (o.out_path.empty()) return absl::InvalidArgumentError("--out is required");
  if (o.resolution < 16 || o.resolution > kMaxImageResolution) {
    return absl::InvalidArgumentError(absl::StrFormat("--resolution: %d, must be in [16, %d]", o.resolution, kMaxImageResolution));
  }
  if (o.uv_resolution < kMinUvResolution || o.uv_resolution > kMaxUvResolution) {
    return absl::InvalidArgumentError(absl::StrFormat("--uv-resolution: %d, must be in [%d, %d]", o.uv_resolution,
                                                      kMinUvResolution, kMaxUvResolution));
  }
  for (const auto& [name, value] : {std::pair<const char*, double>{"--yaw", o.yaw}, {"--pitch", o.pitch}}) {
    if (!std::isfinite(value) || std::abs(value) > 2 * kPi) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: %g, must be finite with |value| ≤ 2π", name, value));
    }
  }
  if (!std::isfinite(o.radius) || o.radius < 0.05 || o.radius > 100) {
    return absl::InvalidArgumentError(absl::StrFormat("--radius: %g, must be in [0.05, 100]", o.radius));
  }
  if (o.kind != "grid" && o.kind != "turn") {
    return absl::InvalidArgumentError("--kind: '" + o.kind + "', must be grid or turn");
  }
  return ParseBackground(o.background).status();
}

absl::Status RunAvatarRender(const AvatarCommandOptions& options) {
  RETURN_IF_ERROR(ValidateAvatarCommandOptions(options));
  ASSIGN_OR_RETURN(auto scene, AvatarScene::Create(options.head_model, options.uv_resolution, options.generator, options.weights,
                                                   options.expression_approx));
  ASSIGN_OR_RETURN(const FlameParams params, FrameParams(options, *scene->rig().head));
  ASSIGN_OR_RETURN(const Camera camera, CommandCamera(options, *scene));
  ASSIGN_OR_RETURN(const Vec3f background, ParseBackground(options.background));
  ASSIGN_OR_RETURN(auto identity, scene->NewIdentity(SpecOf(options, params)));
  SkinningOptions skinning;
  skinning.nearest_blendweight = options.nearest_blendweight;
  auto avatar = scene->NewAvatar(identity, skinning);
  return WritePngDisplay(options.out_path, scene->Render(avatar->Animate(params), camera, background));
}

absl::Status RunAvatarExportPly(const AvatarCommandOptions& options) {
  RETURN_IF_ERROR(ValidateAvatarCommandOptions(options));
  ASSIGN_OR_RETURN(auto scene, AvatarScene::Create(options.head_model, options.uv_resolution, options.generator, options.weights,
                                                   options.expression_approx));
  ASSIGN_OR_RETURN(const FlameParams params, FrameParams(options, *scene->rig().head));
  ASSIGN_OR_RETURN(auto identity, scene->NewIdentity(SpecOf(options, params)));
  SkinningOptions skinning;
  skinning.nearest_blendweight = options.nearest_blendweight;
  auto avatar = scene->NewAvatar(identity, skinning);
  return WriteGaussianPly(options.out_path, avatar->Animate(params));
}

absl::Status RunAvatarSheet(const AvatarCommandOptions& options) {
  RETURN_IF_ERROR(ValidateAvatarCommandOptions(options));
  ASSIGN_OR_RETURN(auto scene, AvatarScene::Create(options.head_model, options.uv_resolution, options.generator, options.weights,
                                                   options.expression_approx));
  ASSIGN_OR_RETURN(const Vec3f background, ParseBackground(options.background));
  const int r = options.resolution;
  if (options.kind == "grid") {
    const std::vector<SheetExpression> expressions = SheetExpressions();
    constexpr int kIdentities = 6;
    RgbImage sheet = MakeRgbImage(r * static_cast<int>(expressions.size()), r * kIdentities, background);
    for (int i = 0; i < kIdentities; ++i) {
      IdentitySpec spec;
      spec.seed = options.seed + static_cast<uint64_t>(i);
      spec.beta = {static_cast<float>(std::sin(1.7 * i)), static_cast<float>(std::cos(2.3 * i)),
                   0, 0, static_cast<float>(std::sin(0.9 * i + 1))};
      ASSIGN_OR_RETURN(auto identity, scene->NewIdentity(spec));
      auto avatar = scene->NewAvatar(identity);
      for (size_t e = 0; e < expressions.size(); ++e) {
        FlameParams params = expressions[e].params;
        if (e == 3) params.eyes_pose = {0, 0.25f, 0, 0, 0.25f, 0};
        const Camera camera = OrbitCamera(scene->DefaultOrbit(0.35 * std::sin(1.3 * i), 0.05, 1.0), r, r);
        Paste(scene->Render(avatar->Animate(params), camera, background), static_cast<int>(e) * r, i * r, sheet);
      }
    }
    return WritePngDisplay(options.out_path, sheet);
  }
  constexpr int kViews = 6;
  RgbImage strip = MakeRgbImage(r * kViews, r, background);
  IdentitySpec spec;
  spec.seed = options.seed;
  ASSIGN_OR_RETURN(auto identity, scene->NewIdentity(spec));
  auto avatar = scene->NewAvatar(identity);
  for (int v = 0; v < kViews; ++v) {
    FlameParams params;
    params.rotation = {0, static_cast<float>(-1.2 + 2.4 * v / (kViews - 1)), 0};
    params.expr = {0, 0.5f};
    const Camera camera = OrbitCamera(scene->DefaultOrbit(0, 0.05, 1.0), r, r);
    Paste(scene->Render(avatar->Animate(params), camera, background), v * r, 0, strip);
  }
  return WritePngDisplay(options.out_path, strip);
}

}  // namespace gaia

namespace gaia {

absl::Status RunRandomWeights(const AvatarCommandOptions& options, const std::string& expression) {
  if (options.out_path.empty()) return absl::InvalidArgumentError("--out is required");
  if (expression != "none" && expression != "full" && expression != "fork") {
    return absl::InvalidArgumentError("--expression: '" + expression + "', must be none, full or fork");
  }
  const int t = options.uv_resolution;
  if (t < 8 || t > 1024 || (t & (t - 1)) != 0) {
    return absl::InvalidArgumentError(absl::StrFormat("--uv-resolution: %d, must be a power of two in [8, 1024]", t));
  }
  const std::string bytes =
      RandomNeuralWeights({.resolution = t, .expression = expression, .fork_resolution = std::min(64, t / 2),
                           .seed = options.seed});
  return WriteFileAtomically(options.out_path, bytes, "--out");
}

}  // namespace gaia
