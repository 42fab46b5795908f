#include "server/token_auth.h"

#include <fstream>

#include "absl/strings/ascii.h"

namespace gaia {
namespace {

constexpr std::string_view kBearer = "Bearer ";

// Equal strings in time independent of where they differ.
bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

absl::StatusOr<std::set<std::string>> ReadTokenFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::InvalidArgumentError("--auth-tokens: cannot read " + path);
  std::set<std::string> tokens;
  for (std::string line; std::getline(in, line);) {
    const std::string token(absl::StripAsciiWhitespace(line));
    if (token.empty() || token[0] == '#') continue;
    tokens.insert(token);
  }
  if (tokens.empty()) return absl::InvalidArgumentError("--auth-tokens: " + path + " holds no token");
  return tokens;
}

bool TokenAuthProcessor::Accepts(std::string_view presented) const {
  bool ok = false;
  for (const std::string& token : tokens_) ok |= ConstantTimeEquals(presented, token);
  return ok;
}

grpc::Status TokenAuthProcessor::Process(const InputMetadata& auth_metadata, grpc::AuthContext*,
                                         OutputMetadata* consumed_auth_metadata, OutputMetadata*) {
  const auto path = auth_metadata.find(":path");
  if (path != auth_metadata.end() && std::string_view(path->second.data(), path->second.size()).rfind(
                                         "/grpc.health.v1.Health/", 0) == 0) {
    return grpc::Status::OK;
  }
  const auto header = auth_metadata.find("authorization");
  if (header == auth_metadata.end()) {
    return grpc::Status(grpc::UNAUTHENTICATED, "authorization: a bearer token is required");
  }
  const std::string_view value(header->second.data(), header->second.size());
  if (value.rfind(kBearer, 0) != 0 || !Accepts(value.substr(kBearer.size()))) {
    return grpc::Status(grpc::UNAUTHENTICATED, "authorization: the bearer token is not valid");
  }
  consumed_auth_metadata->insert({"authorization", std::string(value)});
  return grpc::Status::OK;
}

}  // namespace gaia
