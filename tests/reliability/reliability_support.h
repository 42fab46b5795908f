// File: reliability_support.h — what the load and fault tests observe of a running gaia-server:
// its resident memory, its Prometheus metrics, gaia-client runs, and LOSSLESS JPEG streams.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.grpc.pb.h"
#include "gtest/gtest.h"

namespace gaia {

// VmRSS of process `pid` in KiB (−1 if it is gone).
inline int64_t RssKib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6));
  }
  return -1;
}

// VmRSS of `pid` once it has stopped changing (the same for 3 samples 100 ms apart, at most 3 s):
// work that ends just after its response (a request's buffers freed) is not caught halfway.
inline int64_t SettledRssKib(pid_t pid) {
  int64_t last = RssKib(pid);
  for (int same = 0, tries = 0; same < 3 && tries < 30; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const int64_t now = RssKib(pid);
    same = now == last ? same + 1 : 0;
    last = now;
  }
  return last;
}

// Whether process `pid` runs with AddressSanitizer's or ThreadSanitizer's runtime (the asan and
// tsan checks of tests/reliability/run.sh): their shadow memory and ASan's quarantine of freed
// blocks make resident memory no measure of what the program keeps.
inline bool RunsUnderSanitizer(pid_t pid) {
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find("/libasan.so") != std::string::npos || line.find("/libtsan.so") != std::string::npos) return true;
  }
  return false;
}

// The body of GET http://127.0.0.1:port/path (HTTP/1.0: the server closes after the response).
inline std::string HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buf[4096];
      for (ssize_t n; (n = read(fd, buf, sizeof(buf))) > 0;) response.append(buf, static_cast<size_t>(n));
    }
  }
  close(fd);
  const size_t body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

// The value of the unlabelled sample `name` in a Prometheus text exposition (NaN if absent).
inline double MetricValue(const std::string& exposition, const std::string& name) {
  std::istringstream lines(exposition);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
  }
  return NAN;
}

// Polls the metric until `done(value)` holds; false if it does not within `patience` (a liveness
// bound for a stuck server, not a speed requirement).
inline bool AwaitMetric(int metrics_port, const std::string& name, const std::function<bool(double)>& done,
                        std::chrono::seconds patience = std::chrono::seconds(120)) {
  const auto give_up = std::chrono::steady_clock::now() + patience;
  while (std::chrono::steady_clock::now() < give_up) {
    if (done(MetricValue(HttpGet(metrics_port, "/metrics"), name))) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// A gaia-client run (stdout and stderr to `log`), killed with SIGKILL unless it has been reaped.
// posix_spawn, not fork: gRPC's fork handlers would reset the polling of this process's channels.
class ClientProcess {
 public:
  ClientProcess(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), GAIA_CLIENT_BINARY);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ClientProcess() { Kill(); }
  // The pid, no longer killed by the destructor (the caller reaps it).
  pid_t Release() { return std::exchange(pid_, -1); }
  bool Running() const { return waitpid(pid_, nullptr, WNOHANG) == 0; }
  void Kill() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

// Exit status of `pid` once it ends (−1 if it did not exit normally).
inline int ExitStatus(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string CreateIdentity(v1::AvatarService::Stub& stub, uint64_t seed) {
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest request;
  request.mutable_spec()->set_seed(seed);
  v1::Identity identity;
  const grpc::Status status = stub.CreateIdentity(&ctx, request, &identity);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return identity.id();
}

struct StreamOutcome {
  grpc::Status status;
  int64_t written = 0;  // frames sent
  int64_t frames = 0;   // frames received
  v1::StreamStats stats;
  std::vector<v1::InBandStatus> statuses;
  double seconds = 0;   // first to last frame received
  double fps() const { return frames > 1 ? (frames - 1) / seconds : 0; }
};

// One LOSSLESS JPEG stream of identity `id` (size² pixels): frames with a changing expression
// while `keep_writing(frames written)` holds, then EndOfStream if `send_end`; reads to the end.
// `on_frame(frames received)` runs after each frame.
inline StreamOutcome StreamWhile(v1::AvatarService::Stub& stub, const std::string& id, int size,
                                 const std::function<bool(int64_t)>& keep_writing, bool send_end = true,
                                 const std::function<void(int64_t)>& on_frame = nullptr) {
  StreamOutcome out;
  grpc::ClientContext ctx;
  auto stream = stub.Animate(&ctx);
  std::thread writer([&] {
    v1::AnimateRequest r;
    r.mutable_config()->set_identity_id(id);
    r.mutable_config()->mutable_output()->set_width(size);
    r.mutable_config()->set_policy(v1::LOSSLESS);
    if (!stream->Write(r)) return;
    for (int64_t i = 0; keep_writing(i); ++i) {
      v1::FlameFrame* f = r.mutable_frame();
      f->Clear();
      f->set_sequence(static_cast<uint64_t>(i));
      f->add_expr(0);
      f->add_expr(std::sin(0.1f * static_cast<float>(i)));
      if (!stream->Write(r)) return;
      out.written = i + 1;
    }
    if (send_end) {
      r.mutable_end();
      stream->Write(r);
      stream->WritesDone();
    }
  });
  v1::AnimateResponse response;
  std::chrono::steady_clock::time_point first, last;
  while (stream->Read(&response)) {
    if (response.has_frame()) {
      last = std::chrono::steady_clock::now();
      if (out.frames++ == 0) first = last;
      if (on_frame) on_frame(out.frames);
    }
    if (response.has_stats()) out.stats = response.stats();
    if (response.has_status()) out.statuses.push_back(response.status());
  }
  writer.join();
  out.status = stream->Finish();
  out.seconds = std::chrono::duration<double>(last - first).count();
  return out;
}

}  // namespace gaia
