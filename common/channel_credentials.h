// File: channel_credentials.h
//
// Client channel security from the environment (kept off command lines, where `ps` shows them):
//   GAIA_TLS_CA      PEM file of the CA that signed the server's certificate → TLS
//   GAIA_AUTH_TOKEN  bearer token → sent as `authorization: Bearer <token>` on every call; without
//                    GAIA_TLS_CA the channel uses local credentials (loopback only), since gRPC
//                    sends call credentials only on secure channels
// Neither set: plaintext. Used by gaia-client and gaia-healthcheck.
#pragma once

#include <memory>

#include <grpcpp/security/credentials.h>

#include "absl/status/statusor.h"

namespace gaia {

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFromEnvironment();

}  // namespace gaia
