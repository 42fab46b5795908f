#include "common/channel_credentials.h"

#include <cstdlib>
#include <string>

#include "core/io/file_bytes.h"

namespace gaia {

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFromEnvironment() {
  const char* ca = std::getenv("GAIA_TLS_CA");
  const char* token = std::getenv("GAIA_AUTH_TOKEN");
  std::shared_ptr<grpc::ChannelCredentials> channel;
  if (ca != nullptr && *ca != '\0') {
    const absl::StatusOr<std::string> pem = ReadFileBytes(ca, "GAIA_TLS_CA");
    if (!pem.ok() || pem->empty()) return absl::InvalidArgumentError(std::string("GAIA_TLS_CA: cannot read ") + ca);
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = *pem;
    channel = grpc::SslCredentials(ssl);
  } else if (token != nullptr && *token != '\0') {
    channel = grpc::experimental::LocalCredentials(LOCAL_TCP);
  } else {
    return grpc::InsecureChannelCredentials();
  }
  if (token != nullptr && *token != '\0') {
    channel = grpc::CompositeChannelCredentials(channel, grpc::AccessTokenCredentials(token));
  }
  return channel;
}

}  // namespace gaia
