#include "client/avatar_client.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_format.h"
#include "common/channel_credentials.h"

namespace gaia::client {
namespace {

// Unary calls include generating an identity on first use (seconds), so the deadline is generous.
constexpr std::chrono::seconds kUnaryDeadline(120);
constexpr int kListPageSize = 1000;

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& server) {
  grpc::ChannelArguments arguments;
  // The server bounds its messages (ModelInfo.max_message_bytes, chunked payloads); a unary
  // Render of raw Gaussians can exceed gRPC's default 4 MiB receive limit.
  arguments.SetMaxReceiveMessageSize(-1);
  auto credentials = ChannelCredentialsFromEnvironment();
  if (!credentials.ok()) {  // never fall back to plaintext silently
    std::fprintf(stderr, "gaia-client: %s\n", std::string(credentials.status().message()).c_str());
    std::exit(1);
  }
  return grpc::CreateCustomChannel(server, *credentials, arguments);
}

void SetUnaryDeadline(grpc::ClientContext& context) {
  context.set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
}

}  // namespace

absl::Status FromGrpcStatus(const std::string& method, const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  // gRPC's status codes are google.rpc.Code values, as absl's are.
  const auto code = static_cast<absl::StatusCode>(status.error_code());
  return absl::Status(code, absl::StrFormat("%s: %s: %s", method, absl::StatusCodeToString(code),
                                            status.error_message()));
}

void AddAvatarId(grpc::ClientContext& context, const std::string& identity_id) {
  context.AddMetadata(kAvatarIdMetadata, identity_id);
}

AvatarClient::AvatarClient(const std::string& server)
    : channel_(MakeChannel(server)), stub_(gaia::v1::AvatarService::NewStub(channel_)) {}

absl::StatusOr<gaia::v1::ModelInfo> AvatarClient::GetModelInfo() {
  grpc::ClientContext context;
  SetUnaryDeadline(context);
  gaia::v1::ModelInfo info;
  const grpc::Status status = stub_->GetModelInfo(&context, gaia::v1::GetModelInfoRequest(), &info);
  if (!status.ok()) return FromGrpcStatus("GetModelInfo", status);
  return info;
}

absl::StatusOr<gaia::v1::Identity> AvatarClient::CreateIdentity(
    const gaia::v1::IdentitySpec& spec) {
  grpc::ClientContext context;
  SetUnaryDeadline(context);
  gaia::v1::CreateIdentityRequest request;
  *request.mutable_spec() = spec;
  gaia::v1::Identity identity;
  const grpc::Status status = stub_->CreateIdentity(&context, request, &identity);
  if (!status.ok()) return FromGrpcStatus("CreateIdentity", status);
  return identity;
}

absl::StatusOr<std::vector<gaia::v1::Identity>> AvatarClient::ListAllIdentities() {
  std::vector<gaia::v1::Identity> identities;
  gaia::v1::ListIdentitiesRequest request;
  request.set_page_size(kListPageSize);
  do {
    grpc::ClientContext context;
    SetUnaryDeadline(context);
    gaia::v1::ListIdentitiesResponse page;
    const grpc::Status status = stub_->ListIdentities(&context, request, &page);
    if (!status.ok()) return FromGrpcStatus("ListIdentities", status);
    identities.insert(identities.end(), page.identities().begin(), page.identities().end());
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty());
  return identities;
}

absl::StatusOr<gaia::v1::RenderResponse> AvatarClient::Render(
    const gaia::v1::RenderRequest& request) {
  grpc::ClientContext context;
  SetUnaryDeadline(context);
  AddAvatarId(context, request.identity_id());
  gaia::v1::RenderResponse response;
  const grpc::Status status = stub_->Render(&context, request, &response);
  if (!status.ok()) return FromGrpcStatus("Render", status);
  return response;
}

}  // namespace gaia::client
