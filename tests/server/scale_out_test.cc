// Localhost scale-out: two gaia-server replicas sharing a registry directory behind Debian's
// nginx as a gRPC proxy hashing on x-avatar-id (`grpc_pass`, `hash $http_x_avatar_id
// consistent`). An identity's streams stick to one replica; killing that replica costs only a
// transparent regeneration on the other, which serves the same frames bit for bit.
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

int FreePort() {
  const std::string path = std::string(GAIA_TEST_TMPDIR) + "/port." + std::to_string(getpid()) + ".py";
  std::ofstream(path) << "import socket\ns = socket.socket()\ns.bind(('127.0.0.1', 0))\nprint(s.getsockname()[1])\n";
  return std::stoi(RunCommand(GAIA_PYTHON, path, false).output);
}

// The first frame's JPEG of a 3-frame LOSSLESS stream of `id` through `stub`.
std::string FirstFrame(v1::AvatarService::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-avatar-id", id);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto stream = stub.Animate(&ctx);
  v1::AnimateRequest r;
  r.mutable_config()->set_identity_id(id);
  r.mutable_config()->mutable_output()->set_width(64);
  r.mutable_config()->set_policy(v1::LOSSLESS);
  stream->Write(r);
  for (int i = 0; i < 3; ++i) {
    v1::AnimateRequest f;
    f.mutable_frame()->set_sequence(i);
    f.mutable_frame()->add_expr(0.2f * i);
    stream->Write(f);
  }
  v1::AnimateRequest end;
  end.mutable_end();
  stream->Write(end);
  stream->WritesDone();
  std::string first;
  v1::AnimateResponse response;
  while (stream->Read(&response)) {
    if (response.has_frame() && first.empty()) first = response.frame().payload();
  }
  const grpc::Status status = stream->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  return first;
}

// gaia_frames_rendered_total of a replica, from its /metrics.
double FramesRendered(const ServerProcess& server) {
  const std::string path = std::string(GAIA_TEST_TMPDIR) + "/scrape." + std::to_string(getpid()) + ".py";
  std::ofstream(path) << "import urllib.request\n"
                      << "for line in urllib.request.urlopen('http://127.0.0.1:" << server.metrics_port()
                      << "/metrics').read().decode().splitlines():\n"
                      << "    if line.startswith('gaia_frames_rendered_total '):\n"
                      << "        print(line.split()[1])\n";
  return std::stod(RunCommand(GAIA_PYTHON, path, false).output);
}

bool CachedOn(const ServerProcess& server, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetIdentityRequest request;
  request.set_id(id);
  v1::Identity identity;
  return server.Stub()->GetIdentity(&ctx, request, &identity).ok() && identity.cached();
}

TEST(ScaleOut, IdentityStickyBehindNginxAndRegeneratedAfterAReplicaDies) {
  const auto dir = ScratchDir();
  const std::vector<std::string> args = {"--uv-resolution", "32", "--data-dir", (dir / "registry").string(),
                                         "--metrics-port", "0"};
  auto a = ServerProcess::Start(args);
  auto b = ServerProcess::Start(args);
  ASSERT_TRUE(a && b);
  const int proxy_port = FreePort();
  std::filesystem::create_directories(dir / "nginx");
  std::ofstream(dir / "nginx" / "nginx.conf")
      << "daemon off;\nworker_processes 1;\npid " << (dir / "nginx" / "nginx.pid").string() << ";\n"
      << "error_log " << (dir / "nginx" / "error.log").string() << ";\nevents {}\nhttp {\n"
      << "  access_log off;\n  client_body_temp_path " << (dir / "nginx").string() << ";\n"
      << "  upstream gaia {\n    hash $http_x_avatar_id consistent;\n"
      << "    server " << a->address() << " max_fails=1 fail_timeout=30s;\n"
      << "    server " << b->address() << " max_fails=1 fail_timeout=30s;\n  }\n"
      << "  server {\n    listen 127.0.0.1:" << proxy_port << " http2;\n"
      << "    location / {\n      grpc_pass grpc://gaia;\n      grpc_read_timeout 3600s;\n"
      << "      grpc_send_timeout 3600s;\n      grpc_next_upstream error timeout;\n    }\n  }\n}\n";
  const pid_t nginx = fork();
  if (nginx == 0) {
    const std::string prefix = (dir / "nginx").string() + "/", conf = (dir / "nginx" / "nginx.conf").string();
    const std::string errors = (dir / "nginx" / "error.log").string();
    execl("/usr/sbin/nginx", "nginx", "-p", prefix.c_str(), "-c", conf.c_str(), "-e", errors.c_str(), nullptr);
    _exit(127);
  }
  struct StopOnExit {
    pid_t pid;
    ~StopOnExit() {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  } stop_nginx{nginx};
  const std::string proxy = "127.0.0.1:" + std::to_string(proxy_port);
  auto stub = v1::AvatarService::NewStub(grpc::CreateChannel(proxy, grpc::InsecureChannelCredentials()));
  ASSERT_TRUE(grpc::CreateChannel(proxy, grpc::InsecureChannelCredentials())
                  ->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(10)));
  // The identity is created on the replica the proxy picks for an empty header; its streams go
  // to the replica its id hashes to, which reads the spec from the shared registry.
  v1::Identity identity;
  {
    grpc::ClientContext ctx;
    v1::CreateIdentityRequest request;
    request.mutable_spec()->set_seed(21);
    ASSERT_TRUE(stub->CreateIdentity(&ctx, request, &identity).ok());
  }
  const std::string id = identity.id();
  const std::string frame = FirstFrame(*stub, id);
  ASSERT_FALSE(frame.empty());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(FirstFrame(*stub, id), frame);
  // All 4 streams × 3 frames ran on one replica.
  const double on_a = FramesRendered(*a), on_b = FramesRendered(*b);
  EXPECT_EQ(on_a + on_b, 12.0);
  ASSERT_TRUE(on_a == 0.0 || on_b == 0.0) << "a: " << on_a << ", b: " << on_b;
  std::unique_ptr<ServerProcess>& serving = on_a > 0 ? a : b;
  std::unique_ptr<ServerProcess>& survivor = on_a > 0 ? b : a;
  // Kill it: the proxy moves the identity to the survivor, which regenerates it from the shared
  // registry (or still caches it, if it created it) and serves the same frames.
  serving->SignalAndWait(SIGKILL);
  EXPECT_EQ(FirstFrame(*stub, id), frame) << "the same frame, regenerated on the other replica";
  EXPECT_EQ(FramesRendered(*survivor), 3.0);
  EXPECT_TRUE(CachedOn(*survivor, id));
}

}  // namespace
}  // namespace gaia
