#include "server/token_auth.h"

#include <cstdio>

#include "absl/strings/ascii.h"
#include "absl/strings/str_split.h"
#include "core/io/file_bytes.h"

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

std::string ClientDigest(std::string_view token) {
  uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a, 64-bit: a stable short name, not a secret
  for (unsigned char c : token) h = (h ^ c) * 0x100000001B3ull;
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

absl::StatusOr<std::set<std::string>> ReadTokenFile(const std::string& path) {
  const absl::StatusOr<std::string> text = ReadFileBytes(path, "--auth-tokens");
  if (!text.ok()) return absl::InvalidArgumentError(text.status().message());
  std::set<std::string> tokens;
  for (absl::string_view line : absl::StrSplit(*text, '\n')) {
    const std::string token(absl::StripAsciiWhitespace(line));
    if (token.empty() || token[0] == '#') continue;
    tokens.insert(token);
  }
  if (tokens.empty()) return absl::InvalidArgumentError("--auth-tokens: " + path + " holds no token");
  return tokens;
}

bool TokenAuthProcessor::Accepts(std::string_view presented) const {
  std::lock_guard<std::mutex> lock(mu_);
  bool ok = false;
  for (const std::string& token : tokens_) ok |= ConstantTimeEquals(presented, token);
  return ok;
}

grpc::Status TokenAuthProcessor::Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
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
  // The client, for per-client limits: a digest of its token (the token itself stays out of
  // every log and label).
  if (context->FindPropertyValues(kClientProperty).empty()) {
    context->AddProperty(kClientProperty, "token:" + ClientDigest(value.substr(kBearer.size())));
  }
  return grpc::Status::OK;
}

}  // namespace gaia
