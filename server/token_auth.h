// File: token_auth.h
//
// Bearer-token authentication for gaia-server: an AuthMetadataProcessor that accepts a call
// whose `authorization` metadata is `Bearer <token>` for one of the configured tokens (compared
// in constant time) and answers UNAUTHENTICATED otherwise; the health service stays open so
// orchestrators' probes (which send no token) keep working. Tokens are read from a file, one per
// line (blank lines and #-comments ignored), and never logged. gRPC sends call credentials only
// over a secure channel: TLS (--tls-cert/--tls-key), or local credentials on loopback.
#pragma once

#include <mutex>
#include <set>
#include <string>

#include <grpcpp/security/auth_metadata_processor.h>

#include "absl/status/statusor.h"

namespace gaia {

// AuthContext property naming the authenticated client ("token:<digest>").
inline constexpr char kClientProperty[] = "gaia_client";
std::string ClientDigest(std::string_view token);

// Reads the token file; INVALID_ARGUMENT naming --auth-tokens when it is unreadable or empty.
absl::StatusOr<std::set<std::string>> ReadTokenFile(const std::string& path);

class TokenAuthProcessor : public grpc::AuthMetadataProcessor {
 public:
  explicit TokenAuthProcessor(std::set<std::string> tokens) : tokens_(std::move(tokens)) {
    std::lock_guard<std::mutex> publish(mu_);
  }
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata, OutputMetadata* response_metadata) override;

 private:
  bool Accepts(std::string_view presented) const;
  // gRPC calls Process on threads it may have started before the tokens were read, and hands
  // the processor to them through its own (uninstrumented) queues; releasing mu_ after the
  // tokens are built and taking it to read them makes that order one ThreadSanitizer sees.
  mutable std::mutex mu_;
  std::set<std::string> tokens_;
};

}  // namespace gaia
