// File: server_process.h — the real gaia-server binary for integration tests, started on
// ephemeral loopback ports: `--host 127.0.0.1 --port 0` and, with its browser viewer,
// `--http-port 0`. Start waits for the "listening on 127.0.0.1:P" line (and then "viewer on
// http://127.0.0.1:H"), so the ports are known before the test talks to them.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.grpc.pb.h"
#include "gtest/gtest.h"

namespace gaia {

class ServerProcess {
 public:
  // `gaia-server --host 127.0.0.1 --port 0 <args>`.
  static std::unique_ptr<ServerProcess> Start(const std::vector<std::string>& args) { return Launch(args, false); }
  // The same with the viewer: `--http-port 0` added.
  static std::unique_ptr<ServerProcess> StartWithViewer(const std::vector<std::string>& args = {}) {
    return Launch(args, true);
  }

  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_) fclose(out_);
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int metrics_port() const { return metrics_port_; }  // −1 when off
  int http_port() const { return http_port_; }        // −1 without the viewer
  std::string url() const { return "http://127.0.0.1:" + std::to_string(http_port_) + "/"; }
  pid_t pid() const { return pid_; }
  std::unique_ptr<v1::AvatarService::Stub> Stub() const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(64 << 20);
    return v1::AvatarService::NewStub(
        grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args));
  }
  // Sends `sig` and waits for the exit status (−1 if it did not exit normally).
  int SignalAndWait(int sig) {
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  ServerProcess() = default;

  static std::unique_ptr<ServerProcess> Launch(const std::vector<std::string>& args, bool viewer) {
    int out[2];
    if (pipe(out) != 0) return nullptr;
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      // GAIA_SERVER_BINARY in the environment runs another build (the TSan one: tests/reliability/run.sh).
      const char* binary = getenv("GAIA_SERVER_BINARY");
      std::vector<std::string> argv = {binary ? binary : GAIA_SERVER_BINARY, "--host", "127.0.0.1", "--port", "0"};
      if (viewer) argv.insert(argv.end(), {"--http-port", "0"});
      argv.insert(argv.end(), args.begin(), args.end());
      std::vector<char*> c;
      for (std::string& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      execv(c[0], c.data());
      _exit(127);
    }
    close(out[1]);
    auto p = std::unique_ptr<ServerProcess>(new ServerProcess());
    p->pid_ = pid;
    p->out_ = fdopen(out[0], "r");
    std::smatch m;
    const std::string listening = p->NextLine();
    if (!std::regex_search(listening, m, std::regex("listening on 127\\.0\\.0\\.1:(\\d+)"))) {
      ADD_FAILURE() << "expected the listening line, got: " << listening;
      return nullptr;
    }
    p->port_ = std::stoi(m[1]);
    if (std::regex_search(listening, m, std::regex("metrics on 127\\.0\\.0\\.1:(\\d+)"))) {
      p->metrics_port_ = std::stoi(m[1]);
    }
    if (!viewer) return p;
    const std::string viewer_line = p->NextLine();
    if (!std::regex_search(viewer_line, m, std::regex("viewer on http://127\\.0\\.0\\.1:(\\d+)"))) {
      ADD_FAILURE() << "expected the viewer line, got: " << viewer_line;
      return nullptr;
    }
    p->http_port_ = std::stoi(m[1]);
    return p;
  }

  // The next line of the server's stdout ("" once it exited).
  std::string NextLine() {
    char line[512];
    if (!fgets(line, sizeof(line), out_)) {
      ADD_FAILURE() << "gaia-server exited before printing its ports";
      return "";
    }
    return line;
  }

  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0;
  int metrics_port_ = -1;
  int http_port_ = -1;
};

}  // namespace gaia
