// TLS and bearer-token auth on the real gaia-server: a self-signed certificate made in the test
// (openssl), tokens from a file; a missing or wrong token is UNAUTHENTICATED, the right one
// works — over TLS and over local credentials on loopback; the health service stays open to
// token-less probes; gaia-client and gaia-healthcheck take GAIA_TLS_CA / GAIA_AUTH_TOKEN.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

grpc::StatusCode ModelInfoCall(const std::string& address, std::shared_ptr<grpc::ChannelCredentials> credentials) {
  auto stub = v1::AvatarService::NewStub(grpc::CreateChannel(address, credentials));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::GetModelInfoRequest request;
  v1::ModelInfo info;
  return stub->GetModelInfo(&ctx, request, &info).error_code();
}

TEST(AuthIntegration, TokensOverLocalCredentialsOnLoopback) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "tokens") << "# accepted\nsecret-one\n\nsecret-two\n";
  auto server = ServerProcess::Start({"--uv-resolution", "32", "--auth-tokens", (dir / "tokens").string()});
  ASSERT_NE(server, nullptr);
  auto local = grpc::experimental::LocalCredentials(LOCAL_TCP);
  auto with = [&](const std::string& token) {
    return grpc::CompositeChannelCredentials(local, grpc::AccessTokenCredentials(token));
  };
  EXPECT_EQ(ModelInfoCall(server->address(), with("secret-two")), grpc::OK);
  EXPECT_EQ(ModelInfoCall(server->address(), with("secret-three")), grpc::UNAUTHENTICATED);
  EXPECT_EQ(ModelInfoCall(server->address(), local), grpc::UNAUTHENTICATED);
  const CommandResult client = RunCommand("GAIA_AUTH_TOKEN=secret-one " + std::string(GAIA_CLIENT_BINARY),
                                          "--server " + server->address() + " create-identity --seed 3", false);
  EXPECT_EQ(client.exit_code, 0);
  EXPECT_EQ(client.output.size(), 65u);
  EXPECT_NE(RunCommand(GAIA_CLIENT_BINARY, "--server " + server->address() + " create-identity", false).exit_code, 0);
  EXPECT_EQ(RunCommand("GAIA_AUTH_TOKEN=x " + std::string(GAIA_HEALTHCHECK_BINARY), "--addr " + server->address())
                .exit_code,
            0)
      << "the health service needs no valid token";
}

TEST(AuthIntegration, TlsWithASelfSignedCertificate) {
  const auto dir = ScratchDir();
  const std::string key = (dir / "key.pem").string(), cert = (dir / "cert.pem").string();
  ASSERT_EQ(RunCommand("openssl", "req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
                                  "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " + key + " -out " + cert)
                .exit_code,
            0);
  std::ofstream(dir / "tokens") << "tls-secret\n";
  auto server = ServerProcess::Start({"--uv-resolution", "32", "--tls-cert", cert, "--tls-key", key, "--auth-tokens",
                                      (dir / "tokens").string()});
  ASSERT_NE(server, nullptr);
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadText(cert);
  auto tls = grpc::SslCredentials(ssl);
  EXPECT_EQ(ModelInfoCall(server->address(), grpc::CompositeChannelCredentials(tls, grpc::AccessTokenCredentials("tls-secret"))),
            grpc::OK);
  EXPECT_EQ(ModelInfoCall(server->address(), tls), grpc::UNAUTHENTICATED);
  EXPECT_EQ(ModelInfoCall(server->address(), grpc::InsecureChannelCredentials()), grpc::UNAVAILABLE)
      << "plaintext cannot talk to a TLS port";
  const std::string env = "GAIA_TLS_CA=" + cert + " ";
  EXPECT_EQ(RunCommand(env + "GAIA_AUTH_TOKEN=tls-secret " + GAIA_CLIENT_BINARY,
                       "--server " + server->address() + " create-identity --seed 1", false)
                .exit_code,
            0);
  EXPECT_EQ(RunCommand(env + GAIA_HEALTHCHECK_BINARY, "--addr " + server->address()).exit_code, 0);
  EXPECT_EQ(RunCommand(GAIA_HEALTHCHECK_BINARY, "--timeout-ms 1000 --addr " + server->address()).exit_code, 2)
      << "plaintext probe cannot connect";
}

TEST(AuthIntegration, BadTlsAndTokenFlagsAreRefused) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "empty") << "# nothing\n";
  for (const auto& [args, flag] :
       {std::pair<std::string, std::string>{"--tls-cert /nonexistent.pem", "--tls-cert"},
        {"--auth-tokens " + (dir / "empty").string(), "--auth-tokens"},
        {"--auth-tokens /nonexistent", "--auth-tokens"}}) {
    const CommandResult r = RunCommand(GAIA_SERVER_BINARY, "--port 0 --uv-resolution 32 " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, ::testing::HasSubstr(flag));
  }
}

}  // namespace
}  // namespace gaia

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(AuthIntegration, PerClientStreamLimitCountsByToken) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "tokens") << "alice\nbob\n";
  auto server = ServerProcess::Start({"--uv-resolution", "32", "--auth-tokens", (dir / "tokens").string(),
                                      "--max-streams-per-client", "1"});
  ASSERT_NE(server, nullptr);
  auto stub_for = [&](const std::string& token) {
    return v1::AvatarService::NewStub(grpc::CreateChannel(
        server->address(), grpc::CompositeChannelCredentials(grpc::experimental::LocalCredentials(LOCAL_TCP),
                                                             grpc::AccessTokenCredentials(token))));
  };
  auto alice = stub_for("alice");
  std::string id;
  {
    grpc::ClientContext ctx;
    v1::CreateIdentityRequest request;
    v1::Identity identity;
    ASSERT_TRUE(alice->CreateIdentity(&ctx, request, &identity).ok());
    id = identity.id();
  }
  v1::AnimateRequest config;
  config.mutable_config()->set_identity_id(id);
  config.mutable_config()->mutable_output()->set_width(32);
  grpc::ClientContext first_ctx;
  auto first = alice->Animate(&first_ctx);
  ASSERT_TRUE(first->Write(config));
  v1::AnimateResponse echo;
  ASSERT_TRUE(first->Read(&echo));  // alice's first stream is open
  auto status_of_second_stream = [&](v1::AvatarService::Stub& stub) {
    grpc::ClientContext ctx;
    auto stream = stub.Animate(&ctx);
    stream->Write(config);
    stream->WritesDone();
    v1::AnimateResponse r;
    while (stream->Read(&r)) {
    }
    return stream->Finish();
  };
  const grpc::Status again = status_of_second_stream(*stub_for("alice"));
  EXPECT_EQ(again.error_code(), grpc::RESOURCE_EXHAUSTED);
  EXPECT_THAT(again.error_message(), ::testing::HasSubstr("--max-streams-per-client"));
  EXPECT_TRUE(status_of_second_stream(*stub_for("bob")).ok()) << "another client has its own budget";
  first->WritesDone();
  while (first->Read(&echo)) {
  }
  EXPECT_TRUE(first->Finish().ok());
}

}  // namespace
}  // namespace gaia
