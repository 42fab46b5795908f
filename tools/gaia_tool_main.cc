// gaia-tool: offline commands over core/.
//
//   gaia-tool mesh --head-model procedural|FILE.npz --params PARAMS.json --out mesh.obj
//   gaia-tool contact-sheet --head-model procedural|FILE.npz [--size 384] --out sheet.png
//   gaia-tool export-head --head-model procedural --out head.npz
//   gaia-tool render-ply SCENE.ply|SCENE.splat --camera CAM.json [--background r,g,b]
//                        [--sh-degree D] [--repeat N] [--threads T] --out OUT.png
//   gaia-tool render --head-model procedural|FILE.npz --seed S [--params PARAMS.json]
//                    [--camera CAM.json | --yaw --pitch --radius] [--resolution R] --out x.png
//   gaia-tool export-ply --head-model procedural|FILE.npz --seed S [--params PARAMS.json] --out x.ply
//   gaia-tool avatar-sheet --kind grid|turn [--seed S] [--resolution R] --out sheet.png
//   gaia-tool render-set SET.json [--resolution R] --out DIR
//   gaia-tool fit-photo PHOTO --out fit.json [--preview fit.png] [--avatar DIR] [--face-models DIR]
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "core/face/face_analysis.h"
#include "core/head/flame_params_json.h"
#include "core/head/head_model_npz.h"
#include "core/head/head_model_source.h"
#include "core/head/lbs.h"
#include "core/io/obj.h"
#include "core/util/status_macros.h"
#include "tools/avatar_command.h"
#include "common/dashed_flags.h"
#include "tools/fit_photo_command.h"
#include "tools/head_preview.h"
#include "tools/render_ply_command.h"
#include "tools/render_set_command.h"

ABSL_FLAG(std::string, head_model, "procedural", "'procedural' or a converted FLAME .npz");
ABSL_FLAG(std::string, generator, "procedural", "procedural or neural (render, export-ply, avatar-sheet, render-set)");
ABSL_FLAG(std::string, weights, "", "neural generator weights, GAIA safetensors (docs/neural.md)");
ABSL_FLAG(std::string, expression_approx, "none",
          "neural: none, or lowrank:K[:N] (per-identity low-rank expression branch; docs/neural.md)");
ABSL_FLAG(std::string, expression, "none", "random-weights: expression branch none, full or fork");
ABSL_FLAG(std::string, params, "", "FLAME parameters JSON (mesh)");
ABSL_FLAG(std::string, out, "", "output file");
ABSL_FLAG(int, size, 384, "tile size in pixels (contact-sheet), 32..4096");
ABSL_FLAG(std::string, camera, "", "camera JSON (render-ply)");
ABSL_FLAG(std::string, background, "1,1,1", "background colour r,g,b (render-ply)");
ABSL_FLAG(int, sh_degree, -1, "SH degree to render, 0..3; default the scene's (render-ply)");
ABSL_FLAG(int, repeat, 1, "render N times and report the median time, 1..10000 (render-ply)");
ABSL_FLAG(int, threads, 0, "render threads, 0 = all hardware threads (render-ply)");
ABSL_FLAG(uint64_t, seed, 0, "identity seed (render, export-ply; first identity of avatar-sheet)");
ABSL_FLAG(double, yaw, 0.0, "orbit camera yaw, radians (render)");
ABSL_FLAG(double, pitch, 0.0, "orbit camera pitch, radians (render)");
ABSL_FLAG(double, radius, 1.0, "orbit distance as a multiple of the default framing (render)");
ABSL_FLAG(int, resolution, 512, "image size of the orbit camera, 16..4096 (render, avatar-sheet)");
ABSL_FLAG(int, uv_resolution, 256, "UV map resolution T (render, export-ply, avatar-sheet)");
ABSL_FLAG(bool, nearest_blendweight, false, "skin with the nearest vertex's weights (Table 2 ablation)");
ABSL_FLAG(std::string, preview, "", "fit-photo: preview PNG (landmarks and the fitted mesh over the photo)");
ABSL_FLAG(std::string, avatar, "", "fit-photo: folder for renders of the photo's avatar (4 expressions, a turn)");
ABSL_FLAG(std::string, face_models, gaia::kDefaultFaceModelsDir, "fit-photo: face-api weights folder");
ABSL_FLAG(std::string, kind, "grid", "avatar-sheet: grid (8 identities x 4 expressions) or turn");

namespace gaia {
namespace {

absl::Status RequireOut() {
  if (absl::GetFlag(FLAGS_out).empty()) return absl::InvalidArgumentError("--out is required");
  return absl::OkStatus();
}

absl::Status RunMesh() {
  RETURN_IF_ERROR(RequireOut());
  if (absl::GetFlag(FLAGS_params).empty()) return absl::InvalidArgumentError("--params is required");
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(absl::GetFlag(FLAGS_head_model)));
  ASSIGN_OR_RETURN(FlameParams params, ReadFlameParamsJson(absl::GetFlag(FLAGS_params)));
  RETURN_IF_ERROR(ValidateFlameParams(params, *head));
  LbsEngine lbs(*head);
  PosedHead posed;
  lbs.Pose(params, posed);
  return WriteObj(absl::GetFlag(FLAGS_out), posed.vertices, head->faces, head->uv, head->uv_faces);
}

absl::Status RunContactSheet() {
  RETURN_IF_ERROR(RequireOut());
  const int size = absl::GetFlag(FLAGS_size);
  if (size < 32 || size > 4096) return absl::InvalidArgumentError("--size: must be in [32, 4096]");
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(absl::GetFlag(FLAGS_head_model)));
  return WritePng(absl::GetFlag(FLAGS_out), RenderHeadContactSheet(*head, size));
}

absl::Status RunExportHead() {
  RETURN_IF_ERROR(RequireOut());
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(absl::GetFlag(FLAGS_head_model)));
  return SaveHeadModelNpz(*head, absl::GetFlag(FLAGS_out));
}

absl::Status RunRenderPlyCommand(const std::vector<char*>& args) {
  if (args.size() != 3) {
    return absl::InvalidArgumentError(
        "render-ply: expected exactly one SCENE.ply or SCENE.splat argument");
  }
  RenderPlyOptions options;
  options.scene_path = args[2];
  options.camera_path = absl::GetFlag(FLAGS_camera);
  options.out_path = absl::GetFlag(FLAGS_out);
  options.background = absl::GetFlag(FLAGS_background);
  options.sh_degree = absl::GetFlag(FLAGS_sh_degree);
  options.repeat = absl::GetFlag(FLAGS_repeat);
  options.threads = absl::GetFlag(FLAGS_threads);
  ASSIGN_OR_RETURN(const RenderPlyResult result, RunRenderPly(options));
  std::printf("median_ms_per_frame=%.3f\n", result.median_ms_per_frame);
  std::printf("frames=%d gaussians=%d size=%dx%d kernel=%s\n", result.frames, result.gaussians,
              result.width, result.height, result.kernel.c_str());
  return absl::OkStatus();
}

AvatarCommandOptions AvatarOptionsFromFlags() {
  AvatarCommandOptions o;
  o.head_model = absl::GetFlag(FLAGS_head_model);
  o.generator = absl::GetFlag(FLAGS_generator);
  o.weights = absl::GetFlag(FLAGS_weights);
  o.expression_approx = absl::GetFlag(FLAGS_expression_approx);
  o.seed = absl::GetFlag(FLAGS_seed);
  o.params_path = absl::GetFlag(FLAGS_params);
  o.camera_path = absl::GetFlag(FLAGS_camera);
  o.yaw = absl::GetFlag(FLAGS_yaw);
  o.pitch = absl::GetFlag(FLAGS_pitch);
  o.radius = absl::GetFlag(FLAGS_radius);
  o.resolution = absl::GetFlag(FLAGS_resolution);
  o.uv_resolution = absl::GetFlag(FLAGS_uv_resolution);
  o.nearest_blendweight = absl::GetFlag(FLAGS_nearest_blendweight);
  o.background = absl::GetFlag(FLAGS_background);
  o.kind = absl::GetFlag(FLAGS_kind);
  o.out_path = absl::GetFlag(FLAGS_out);
  return o;
}

absl::Status RunRenderSetCommand(const std::vector<char*>& args) {
  if (args.size() != 3) return absl::InvalidArgumentError("render-set: expected exactly one SET.json argument");
  return RunRenderSet(args[2], AvatarOptionsFromFlags());
}

absl::Status RunFitPhotoCommand(const std::vector<char*>& args) {
  if (args.size() != 3) return absl::InvalidArgumentError("fit-photo: expected exactly one PHOTO argument");
  return RunFitPhoto({.photo_path = args[2],
                      .out_path = absl::GetFlag(FLAGS_out),
                      .preview_path = absl::GetFlag(FLAGS_preview),
                      .face_models = absl::GetFlag(FLAGS_face_models),
                      .head_model = absl::GetFlag(FLAGS_head_model),
                      .avatar_dir = absl::GetFlag(FLAGS_avatar),
                      .seed = absl::GetFlag(FLAGS_seed)});
}

absl::Status Run(const std::vector<char*>& args) {
  if (args.size() >= 2 && std::string(args[1]) == "render-ply") return RunRenderPlyCommand(args);
  if (args.size() >= 2 && std::string(args[1]) == "render-set") return RunRenderSetCommand(args);
  if (args.size() >= 2 && std::string(args[1]) == "fit-photo") return RunFitPhotoCommand(args);
  if (args.size() != 2) {
    return absl::InvalidArgumentError(
        "expected one command: mesh, contact-sheet, export-head, render-ply, render, export-ply, "
        "avatar-sheet, render-set, fit-photo or random-weights");
  }
  const std::string command = args[1];
  if (command == "mesh") return RunMesh();
  if (command == "contact-sheet") return RunContactSheet();
  if (command == "export-head") return RunExportHead();
  if (command == "render") return RunAvatarRender(AvatarOptionsFromFlags());
  if (command == "export-ply") return RunAvatarExportPly(AvatarOptionsFromFlags());
  if (command == "avatar-sheet") return RunAvatarSheet(AvatarOptionsFromFlags());
  if (command == "random-weights") return RunRandomWeights(AvatarOptionsFromFlags(), absl::GetFlag(FLAGS_expression));
  return absl::InvalidArgumentError("unknown command '" + command +
                                    "' (expected mesh, contact-sheet, export-head, render-ply, "
                                    "render, export-ply, avatar-sheet, render-set, fit-photo or random-weights)");
}

}  // namespace
}  // namespace gaia

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "gaia-tool mesh --head-model procedural|FILE.npz --params PARAMS.json --out mesh.obj\n"
      "gaia-tool contact-sheet --head-model procedural|FILE.npz [--size 384] --out sheet.png\n"
      "gaia-tool export-head --head-model procedural --out head.npz\n"
      "gaia-tool render-ply SCENE.ply|SCENE.splat --camera CAM.json [--background r,g,b] "
      "[--sh-degree D] [--repeat N] [--threads T] --out OUT.png\n"
      "gaia-tool render --head-model procedural|FILE.npz --seed S [--params PARAMS.json] "
      "[--camera CAM.json | --yaw Y --pitch P --radius R] [--resolution R] [--uv-resolution T] "
      "[--nearest-blendweight] [--background r,g,b] --out x.png\n"
      "gaia-tool export-ply --head-model procedural|FILE.npz --seed S [--params PARAMS.json] "
      "[--uv-resolution T] --out x.ply\n"
      "gaia-tool avatar-sheet --kind grid|turn [--seed S] [--resolution R] --out sheet.png\n"
      "gaia-tool render-set SET.json [--resolution R] [--uv-resolution T] [--background r,g,b] --out DIR\n"
      "  (render, export-ply, avatar-sheet, render-set: [--generator neural --weights W.safetensors])\n"
      "gaia-tool fit-photo PHOTO --out fit.json [--preview fit.png] [--avatar DIR [--seed S]] [--face-models DIR] "
      "[--head-model M]\n"
      "gaia-tool random-weights [--uv-resolution T] [--expression none|full|fork] [--seed S] --out W.safetensors");
  std::vector<std::string> normalized = gaia::DashesToUnderscores(argc, argv);
  std::vector<char*> pointers;
  for (std::string& a : normalized) pointers.push_back(a.data());
  const std::vector<char*> args =
      absl::ParseCommandLine(static_cast<int>(pointers.size()), pointers.data());
  const absl::Status status = gaia::Run(args);
  if (!status.ok()) {
    std::fprintf(stderr, "gaia-tool: %s\n", std::string(status.message()).c_str());
    return 2;
  }
  return 0;
}
