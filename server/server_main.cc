// gaia-server: the avatar streaming service (gaia.v1.AvatarService over gRPC).
//
//   gaia-server [--port 50051] [--threads N] [--cache-mb MB] [--head-model procedural|FILE.npz]
//               [--generator procedural|neural] [--weights FILE.safetensors] [--expression-approx none|lowrank:K[:N]] [--max-streams N] [--max-resolution R]
//               [--data-dir DIR] [--uv-resolution T] [--host ADDR] [--metrics-port P]
//               [--tls-cert FILE --tls-key FILE] [--auth-tokens FILE] [--http-port P]
//
// Prints "gaia-server listening on HOST:PORT" once serving (--port 0 picks a free port), then,
// with --http-port, "gaia-server viewer on http://HOST:P" (docs/viewer.md).
// SIGTERM/SIGINT: health NOT_SERVING, refuse new work, let open streams finish with an in-band
// status, shut down, exit 0.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <string>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_format.h"
#include "core/face/face_analysis.h"
#include "core/io/file_bytes.h"
#include "server/avatar_service.h"
#include "server/http/viewer_server.h"
#include "server/proto_convert.h"
#include "server/token_auth.h"
#include "common/dashed_flags.h"

ABSL_FLAG(std::string, host, "0.0.0.0", "address to listen on");
ABSL_FLAG(int, port, 50051, "port to listen on (0 = any free port)");
ABSL_FLAG(int, threads, 0, "render threads (0 = all hardware threads)");
ABSL_FLAG(int64_t, cache_mb, 1024, "identity cache budget in MiB");
ABSL_FLAG(std::string, head_model, "procedural", "'procedural' or a converted FLAME .npz");
ABSL_FLAG(std::string, generator, "procedural", "identity generator: procedural or neural (needs --weights)");
ABSL_FLAG(std::string, weights, "", "neural generator weights, GAIA safetensors (docs/neural.md)");
ABSL_FLAG(std::string, expression_approx, "none",
          "neural: none, or lowrank:K[:N] (per-identity low-rank expression branch; docs/neural.md)");
ABSL_FLAG(int, max_streams, 16, "open Animate streams at most");
ABSL_FLAG(int, max_resolution, 2048, "largest image side");
ABSL_FLAG(int, max_streams_per_client, 0, "open streams per client (its token, else its address); 0 = no limit");
ABSL_FLAG(std::string, data_dir, "", "directory of the identity registry (empty = in memory)");
ABSL_FLAG(std::string, face_models, gaia::kDefaultFaceModelsDir,
          "face-api weights folder for identities from photos (deploy/fetch-face-models.sh)");
ABSL_FLAG(int, metrics_port, -1, "Prometheus /metrics port on --host (0 = any free port, -1 = off)");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain: serve TLS (with --tls-key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls-cert");
ABSL_FLAG(std::string, auth_tokens, "", "file of accepted bearer tokens, one per line (needs TLS or a loopback --host)");
ABSL_FLAG(int, http_port, -1, "browser viewer port on --host (0 = any free port, -1 = off; docs/viewer.md)");
ABSL_FLAG(std::string, web_modules, gaia::kDefaultWebModulesDir,
          "the viewer page's npm JavaScript, fzstd.js (deploy/fetch-web-modules.sh; docs/viewer.md)");
ABSL_FLAG(int, uv_resolution, 256, "UV map resolution T (Gaussians per identity ≈ 0.93·T²)");

namespace gaia {
namespace {

absl::StatusOr<ServerOptions> OptionsFromFlags() {
  ServerOptions o;
  o.host = absl::GetFlag(FLAGS_host);
  o.port = absl::GetFlag(FLAGS_port);
  o.threads = absl::GetFlag(FLAGS_threads);
  const int64_t cache_mb = absl::GetFlag(FLAGS_cache_mb);
  o.head_model = absl::GetFlag(FLAGS_head_model);
  o.generator = absl::GetFlag(FLAGS_generator);
  o.weights = absl::GetFlag(FLAGS_weights);
  o.expression_approx = absl::GetFlag(FLAGS_expression_approx);
  o.max_streams = absl::GetFlag(FLAGS_max_streams);
  o.max_resolution = absl::GetFlag(FLAGS_max_resolution);
  o.max_streams_per_client = absl::GetFlag(FLAGS_max_streams_per_client);
  o.data_dir = absl::GetFlag(FLAGS_data_dir);
  o.face_models = absl::GetFlag(FLAGS_face_models);
  o.face_models_set = o.face_models != gaia::kDefaultFaceModelsDir;
  o.uv_resolution = absl::GetFlag(FLAGS_uv_resolution);
  o.metrics_port = absl::GetFlag(FLAGS_metrics_port);
  o.http_port = absl::GetFlag(FLAGS_http_port);
  o.web_modules = absl::GetFlag(FLAGS_web_modules);
  o.web_modules_set = o.web_modules != gaia::kDefaultWebModulesDir;
  o.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  o.tls_key = absl::GetFlag(FLAGS_tls_key);
  o.auth_tokens = absl::GetFlag(FLAGS_auth_tokens);
  auto bad = [](const std::string& m) { return absl::InvalidArgumentError(m); };
  if (o.port < 0 || o.port > 65535) return bad(absl::StrFormat("--port: %d, must be in [0, 65535]", o.port));
  if (o.tls_cert.empty() != o.tls_key.empty()) return bad("--tls-cert and --tls-key: give both or neither");
  if (o.metrics_port < -1 || o.metrics_port > 65535) {
    return bad(absl::StrFormat("--metrics-port: %d, must be in [-1, 65535]", o.metrics_port));
  }
  if (o.http_port < -1 || o.http_port > 65535) {
    return bad(absl::StrFormat("--http-port: %d, must be in [-1, 65535]", o.http_port));
  }
  if (o.http_port >= 0 && !o.auth_tokens.empty()) {
    return bad("--http-port: the viewer has no authentication; it cannot be combined with --auth-tokens");
  }
  if (o.threads < 0 || o.threads > 256) return bad(absl::StrFormat("--threads: %d, must be in [0, 256]", o.threads));
  if (cache_mb < 0 || cache_mb > (1 << 20)) return bad(absl::StrFormat("--cache-mb: %d, must be in [0, 1048576]", cache_mb));
  o.cache_mb = static_cast<size_t>(cache_mb);
  if (o.max_streams < 1 || o.max_streams > 10000) {
    return bad(absl::StrFormat("--max-streams: %d, must be in [1, 10000]", o.max_streams));
  }
  if (o.max_streams_per_client < 0 || o.max_streams_per_client > 10000) {
    return bad(absl::StrFormat("--max-streams-per-client: %d, must be in [0, 10000]", o.max_streams_per_client));
  }
  if (o.max_resolution < 16 || o.max_resolution > 8192) {
    return bad(absl::StrFormat("--max-resolution: %d, must be in [16, 8192]", o.max_resolution));
  }
  if (o.uv_resolution < 16 || o.uv_resolution > 1024) {
    return bad(absl::StrFormat("--uv-resolution: %d, must be in [16, 1024]", o.uv_resolution));
  }
  return o;
}

// A PEM file given by `flag`; INVALID_ARGUMENT naming the flag when unreadable or empty.
absl::StatusOr<std::string> ReadPem(const std::string& flag, const std::string& path) {
  absl::StatusOr<std::string> pem = ReadFileBytes(path, "PEM");
  if (!pem.ok() || pem->empty()) return absl::InvalidArgumentError(flag + ": cannot read " + path);
  return pem;
}

// TLS when a certificate is given; else, with tokens, local (loopback-only) credentials, since
// gRPC carries call credentials only on secure channels; else plaintext.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFor(const ServerOptions& o) {
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (!o.tls_cert.empty()) {
    grpc::SslServerCredentialsOptions ssl;
    absl::StatusOr<std::string> cert = ReadPem("--tls-cert", o.tls_cert);
    if (!cert.ok()) return cert.status();
    absl::StatusOr<std::string> key = ReadPem("--tls-key", o.tls_key);
    if (!key.ok()) return key.status();
    ssl.pem_key_cert_pairs.push_back({*key, *cert});
    credentials = grpc::SslServerCredentials(ssl);
  } else if (!o.auth_tokens.empty()) {
    credentials = grpc::experimental::LocalServerCredentials(LOCAL_TCP);
  } else {
    return grpc::InsecureServerCredentials();
  }
  if (!o.auth_tokens.empty()) {
    auto tokens = ReadTokenFile(o.auth_tokens);
    if (!tokens.ok()) return tokens.status();
    credentials->SetAuthMetadataProcessor(std::make_shared<TokenAuthProcessor>(*std::move(tokens)));
  }
  return credentials;
}

int Serve(const ServerOptions& options) {
  // Signals go to the waiting thread below, not to gRPC's threads (blocked before they start).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto runtime = AvatarRuntime::Create(options);
  if (!runtime.ok()) {
    std::fprintf(stderr, "gaia-server: %s\n", std::string(runtime.status().message()).c_str());
    return 2;
  }
  AvatarServiceImpl service(**runtime);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  auto credentials = ServerCredentialsFor(options);
  if (!credentials.ok()) {
    std::fprintf(stderr, "gaia-server: %s\n", std::string(credentials.status().message()).c_str());
    return 2;
  }
  builder.AddListeningPort(absl::StrFormat("%s:%d", options.host, options.port), *credentials, &port);
  builder.RegisterService(&service);
  // A CreateIdentity request may carry a photo of up to kMaxPhotoBytes.
  builder.SetMaxReceiveMessageSize(std::max<int>(options.max_message_bytes, kMaxPhotoBytes + (64 << 10)));
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::fprintf(stderr, "gaia-server: cannot listen on %s:%d\n", options.host.c_str(), options.port);
    return 2;
  }
  int metrics_port = -1;
  if (options.metrics_port >= 0) {
    metrics_port = (*runtime)->metrics().Serve(absl::StrFormat("%s:%d", options.host, options.metrics_port));
  }
  server->GetHealthCheckService()->SetServingStatus("gaia.v1.AvatarService", true);
  std::printf("gaia-server listening on %s:%d (metrics on %s:%d, %d Gaussians per identity, %zu identities registered)\n",
              options.host.c_str(), port, options.host.c_str(), metrics_port, (*runtime)->rig().size(),
              (*runtime)->registry().size());
  std::fflush(stdout);
  std::unique_ptr<ViewerServer> viewer;
  if (options.http_port >= 0) {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(options.max_message_bytes);
    absl::StatusOr<WebModules> modules = LoadWebModules(options.web_modules);
    if (!modules.ok()) {
      std::fprintf(stderr, "gaia-server: %s%s\n", std::string(modules.status().message()).c_str(),
                   options.web_modules_set ? "" : "; the viewer's client-side rendering is off");
      if (options.web_modules_set) return 2;
    }
    auto started = ViewerServer::Start(**runtime, server->InProcessChannel(args), options.host, options.http_port,
                                       modules.ok() ? *std::move(modules) : WebModules{});
    if (!started.ok()) {
      std::fprintf(stderr, "gaia-server: %s\n", std::string(started.status().message()).c_str());
      return 2;
    }
    viewer = *std::move(started);
    std::printf("gaia-server viewer on http://%s:%d\n", options.host.c_str(), viewer->port());
    std::fflush(stdout);
  }

  int signal = 0;
  sigwait(&signals, &signal);
  std::fprintf(stderr, "gaia-server: %s, draining\n", signal == SIGTERM ? "SIGTERM" : "SIGINT");
  server->GetHealthCheckService()->SetServingStatus("gaia.v1.AvatarService", false);
  server->GetHealthCheckService()->SetServingStatus("", false);
  const int told = service.BeginDrain();
  const auto deadline = std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(options.drain_seconds * 1000));
  while (service.active_streams() > 0 && std::chrono::system_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Our streams are done (or out of time); gRPC otherwise holds Shutdown until the deadline for
  // calls it still tracks after they finished.
  server->Shutdown(service.active_streams() == 0 ? std::chrono::system_clock::now() : deadline);
  std::fprintf(stderr, "gaia-server: drained %d stream(s), exiting\n", told);
  return 0;
}

}  // namespace
}  // namespace gaia

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("gaia-server [--port 50051] [--threads N] [--cache-mb MB] [--head-model procedural|FILE.npz] ...");
  std::vector<std::string> args = gaia::DashesToUnderscores(argc, argv);
  std::vector<char*> pointers;
  for (std::string& a : args) pointers.push_back(a.data());
  absl::ParseCommandLine(static_cast<int>(pointers.size()), pointers.data());
  auto options = gaia::OptionsFromFlags();
  if (!options.ok()) {
    std::fprintf(stderr, "gaia-server: %s\n", std::string(options.status().message()).c_str());
    return 2;
  }
  const int rc = gaia::Serve(*options);
  // Everything is persisted and every RPC finished; skip gRPC's library teardown at exit (it
  // waits ~1.5 s for its timer threads).
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(rc);
}
