// File: avatar_client.h
//
// The client end of gaia.v1.AvatarService: one channel to the server and the unary calls as
// absl::StatusOr (the gRPC status code kept, the message prefixed with the method). Calls on an
// identity carry the `x-avatar-id` metadata a proxy hashes on, so each identity sticks to the
// server that caches it.
//
//   AvatarClient client("127.0.0.1:50051");
//   ASSIGN_OR_RETURN(gaia::v1::ModelInfo info, client.GetModelInfo());
//   ASSIGN_OR_RETURN(gaia::v1::Identity identity, client.CreateIdentity(spec));
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "gaia/v1/avatar.grpc.pb.h"

namespace gaia::client {

inline constexpr char kAvatarIdMetadata[] = "x-avatar-id";

// `method: CODE: message` as an absl::Status with the same code (OK stays OK).
absl::Status FromGrpcStatus(const std::string& method, const grpc::Status& status);

// Sets the routing metadata of a call on `identity_id`.
void AddAvatarId(grpc::ClientContext& context, const std::string& identity_id);

class AvatarClient {
 public:
  // Connects lazily to `server` ("host:port") over an insecure channel.
  explicit AvatarClient(const std::string& server);

  absl::StatusOr<gaia::v1::ModelInfo> GetModelInfo();
  absl::StatusOr<gaia::v1::Identity> CreateIdentity(const gaia::v1::IdentitySpec& spec);
  // Every page of ListIdentities, in id order.
  absl::StatusOr<std::vector<gaia::v1::Identity>> ListAllIdentities();
  absl::StatusOr<gaia::v1::RenderResponse> Render(const gaia::v1::RenderRequest& request);

  // For the streaming call (see animate_stream.h).
  gaia::v1::AvatarService::Stub& stub() { return *stub_; }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<gaia::v1::AvatarService::Stub> stub_;
};

}  // namespace gaia::client
