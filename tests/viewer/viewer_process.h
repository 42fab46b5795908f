// File: viewer_process.h — the real gaia-server started with its viewer on ephemeral loopback
// ports (`--port 0 --http-port 0`), as tests/server/server_process.h does for the gRPC port:
// it waits for "listening on 127.0.0.1:P" and then "viewer on http://127.0.0.1:H".
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace gaia {

class ViewerProcess {
 public:
  static std::unique_ptr<ViewerProcess> Start(const std::vector<std::string>& args = {}) {
    int out[2];
    if (pipe(out) != 0) return nullptr;
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      std::vector<std::string> argv = {GAIA_SERVER_BINARY, "--host", "127.0.0.1", "--port", "0", "--http-port", "0"};
      argv.insert(argv.end(), args.begin(), args.end());
      std::vector<char*> c;
      for (std::string& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      execv(c[0], c.data());
      _exit(127);
    }
    close(out[1]);
    auto p = std::unique_ptr<ViewerProcess>(new ViewerProcess());
    p->pid_ = pid;
    p->out_ = fdopen(out[0], "r");
    p->grpc_port_ = p->PortFromLine("listening on 127\\.0\\.0\\.1:(\\d+)");
    p->http_port_ = p->PortFromLine("viewer on http://127\\.0\\.0\\.1:(\\d+)");
    if (p->grpc_port_ == 0 || p->http_port_ == 0) return nullptr;
    return p;
  }

  ~ViewerProcess() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    if (out_) fclose(out_);
  }

  int http_port() const { return http_port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(http_port_) + "/"; }

 private:
  ViewerProcess() = default;

  // The port in the next stdout line, which must match `pattern`; 0 (and a test failure) if not.
  int PortFromLine(const std::string& pattern) {
    char line[512];
    if (!fgets(line, sizeof(line), out_)) {
      ADD_FAILURE() << "gaia-server exited before printing /" << pattern << "/";
      return 0;
    }
    std::smatch m;
    const std::string text(line);
    if (!std::regex_search(text, m, std::regex(pattern))) {
      ADD_FAILURE() << "expected /" << pattern << "/, got: " << text;
      return 0;
    }
    return std::stoi(m[1]);
  }

  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int grpc_port_ = 0, http_port_ = 0;
};

}  // namespace gaia
