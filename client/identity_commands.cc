// create-identity, list and info: the identity and model calls of gaia-client.
#include <cstdio>
#include <string>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/avatar_client.h"
#include "client/commands.h"
#include "client/output_format.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

const char* YesNo(bool value) { return value ? "yes" : "no"; }

std::string IdentityLine(const gaia::v1::Identity& identity) {
  return absl::StrFormat("%s seed=%d gaussians=%d cached=%s", identity.id(), identity.spec().seed(),
                         identity.gaussians(), YesNo(identity.cached()));
}

std::string FormatNames(const google::protobuf::RepeatedField<int>& formats) {
  std::vector<std::string> names;
  for (const int f : formats)
    names.push_back(OutputFormatName(static_cast<gaia::v1::OutputFormat>(f)));
  return absl::StrJoin(names, ", ");
}

std::string ModelInfoText(const gaia::v1::ModelInfo& info) {
  return absl::StrFormat(
      "head_model: %s\nmodel_fingerprint: %s\nshape_dim: %d\nexpr_dim: %d\nnum_joints: %d\n"
      "has_eyelids: %s\ngenerators: %s\nz_dim: %d\nuv_resolution: %d\ngaussians: %d\n"
      "max_resolution: %d\nmax_streams: %d\nmax_message_bytes: %d\noutput_formats: %s\n",
      info.head_model(), info.model_fingerprint(), info.shape_dim(), info.expr_dim(),
      info.num_joints(), YesNo(info.has_eyelids()), absl::StrJoin(info.generators(), ", "),
      info.z_dim(), info.uv_resolution(), info.gaussians(), info.max_resolution(),
      info.max_streams(), info.max_message_bytes(), FormatNames(info.output_formats()));
}

}  // namespace

absl::StatusOr<CommandAction> PrepareCreateIdentity(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"server", "seed", "shape", "photo"}));
  RETURN_IF_ERROR(line.ExpectPositionals(0, "no arguments"));
  const std::string server = line.String("server", kDefaultServer);
  gaia::v1::IdentitySpec spec;
  ASSIGN_OR_RETURN(const uint64_t seed, line.Uint64("seed", 0));
  ASSIGN_OR_RETURN(const std::vector<float> shape, line.FloatList("shape"));
  spec.set_seed(seed);
  spec.mutable_shape()->Assign(shape.begin(), shape.end());
  if (const std::string photo = line.String("photo", ""); !photo.empty()) {
    if (!shape.empty()) return absl::InvalidArgumentError("create-identity: --photo and --shape exclude each other (the photo gives the shape)");
    ASSIGN_OR_RETURN(*spec.mutable_photo(), ReadFileBytes(photo, "--photo"));
  }
  return [server, spec]() -> absl::Status {
    AvatarClient client(server);
    ASSIGN_OR_RETURN(const gaia::v1::Identity identity, client.CreateIdentity(spec));
    std::printf("%s\n", identity.id().c_str());
    return absl::OkStatus();
  };
}

absl::StatusOr<CommandAction> PrepareList(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"server"}));
  RETURN_IF_ERROR(line.ExpectPositionals(0, "no arguments"));
  const std::string server = line.String("server", kDefaultServer);
  return [server]() -> absl::Status {
    AvatarClient client(server);
    ASSIGN_OR_RETURN(const std::vector<gaia::v1::Identity> identities, client.ListAllIdentities());
    for (const gaia::v1::Identity& identity : identities) {
      std::printf("%s\n", IdentityLine(identity).c_str());
    }
    return absl::OkStatus();
  };
}

absl::StatusOr<CommandAction> PrepareInfo(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"server"}));
  RETURN_IF_ERROR(line.ExpectPositionals(0, "no arguments"));
  const std::string server = line.String("server", kDefaultServer);
  return [server]() -> absl::Status {
    AvatarClient client(server);
    ASSIGN_OR_RETURN(const gaia::v1::ModelInfo info, client.GetModelInfo());
    std::fputs(ModelInfoText(info).c_str(), stdout);
    return absl::OkStatus();
  };
}

}  // namespace gaia::client
