// File: grpc_status.h
//
// ToGrpc: an absl::Status as the grpc::Status a reactor finishes with. The codes map 1:1 (both are
// google.rpc.Code numbers), the message stays as core/ or the edge wrote it.
#pragma once

#include <string>

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace gaia {

inline grpc::Status ToGrpc(const absl::Status& s) {
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

}  // namespace gaia
