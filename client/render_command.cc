// render: one frame through the unary Render call, written to --out (Gaussian formats: the
// static part to FILE.static and the dynamic part to FILE).
#include <algorithm>
#include <string>

#include "absl/strings/str_format.h"
#include "client/avatar_client.h"
#include "client/commands.h"
#include "client/console.h"
#include "client/identity_choice.h"
#include "client/output_format.h"
#include "common/flame_frame.h"
#include "core/encode/gaussian_buffer.h"
#include "core/head/flame_params_json.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

struct RenderOptions {
  std::string server;
  IdentityChoice identity;
  std::string params_path;  // empty: the neutral frame
  gaia::v1::OutputFormat format = gaia::v1::JPEG;
  int resolution = 512;
  std::string out_path;
};

// The static and dynamic parts must decode together; returns the number of Gaussians.
absl::StatusOr<int> CheckGaussianPayloads(const std::string& static_payload,
                                          const std::string& dynamic_payload) {
  absl::StatusOr<GaussianStaticPart> part = DecodeGaussianStatic(static_payload);
  if (!part.ok()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("gaussian_static: %s", part.status().message()));
  }
  const absl::Status applied =
      ApplyGaussianDynamic(dynamic_payload, part->dynamic_index, part->cloud).status();
  if (!applied.ok()) {
    return absl::InvalidArgumentError(absl::StrFormat("frame: %s", applied.message()));
  }
  return part->cloud.size();
}

absl::Status WriteRendered(const RenderOptions& options, const gaia::v1::RenderResponse& response) {
  const gaia::v1::Frame& frame = response.frame();
  std::string summary = absl::StrFormat("%dx%d", frame.width(), frame.height());
  if (!IsImageFormat(options.format)) {
    const std::string& static_payload = response.gaussian_static().payload();
    ASSIGN_OR_RETURN(const int gaussians, CheckGaussianPayloads(static_payload, frame.payload()));
    RETURN_IF_ERROR(WriteFileAtomically(options.out_path + ".static", static_payload, "--out"));
    summary = absl::StrFormat("%d Gaussians, %s.static", gaussians, options.out_path);
  }
  RETURN_IF_ERROR(WriteFileAtomically(options.out_path, frame.payload(), "--out"));
  PrintNotice(absl::StrFormat("gaia-client: wrote %s (%s %s, %d bytes)", options.out_path,
                              OutputFormatName(options.format), summary, frame.payload().size()));
  return absl::OkStatus();
}

absl::Status Render(const RenderOptions& options) {
  FlameParams params;
  if (!options.params_path.empty()) {
    ASSIGN_OR_RETURN(params, ReadFlameParamsJson(options.params_path));
  }
  AvatarClient client(options.server);
  ASSIGN_OR_RETURN(const std::string identity_id,
                   ResolveIdentity(client, options.identity, params.shape));
  gaia::v1::RenderRequest request;
  request.set_identity_id(identity_id);
  const bool eyelids_set =
      std::any_of(params.eyelids.begin(), params.eyelids.end(), [](float v) { return v != 0; });
  *request.mutable_frame() = ToFlameFrame(params, /*sequence=*/0, /*time_code=*/0, eyelids_set);
  *request.mutable_output() = MakeOutputConfig(options.format, options.resolution);
  ASSIGN_OR_RETURN(const gaia::v1::RenderResponse response, client.Render(request));
  return WriteRendered(options, response);
}

}  // namespace

absl::StatusOr<CommandAction> PrepareRender(const CommandLine& line) {
  RETURN_IF_ERROR(
      line.AllowOnly({"server", "identity", "seed", "params", "format", "resolution", "out"}));
  RETURN_IF_ERROR(line.ExpectPositionals(0, "no arguments"));
  RenderOptions options;
  options.server = line.String("server", kDefaultServer);
  ASSIGN_OR_RETURN(options.identity, ParseIdentityChoice(line));
  options.params_path = line.String("params", "");
  ASSIGN_OR_RETURN(options.format, ParseOutputFormat(line.String("format", "jpeg")));
  ASSIGN_OR_RETURN(const int64_t resolution, line.Int("resolution", 512, 16, 16384));
  options.resolution = static_cast<int>(resolution);
  ASSIGN_OR_RETURN(options.out_path, line.Required("out"));
  return [options] { return Render(options); };
}

}  // namespace gaia::client
