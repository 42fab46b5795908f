// gaia-healthcheck: grpc.health.v1 probe with grpc_health_probe's exit codes
// (0 serving, 2 connect failure, 3 RPC failure, 4 not serving).
//
//   gaia-healthcheck [--addr 127.0.0.1:50051] [--service gaia.v1.AvatarService] [--timeout-ms 2000]
#include <cstdio>
#include <cstring>
#include <string>

#include "server/health_probe.h"

int main(int argc, char** argv) {
  std::string address = "127.0.0.1:50051", service;
  long timeout_ms = 2000;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      const size_t n = std::strlen(name);
      if (arg.compare(0, n, name) == 0 && arg.size() > n && arg[n] == '=') return argv[i] + n + 1;
      if (arg == name && i + 1 < argc) return argv[++i];
      return nullptr;
    };
    if (const char* v = value("--addr")) {
      address = v;
    } else if (const char* v = value("--service")) {
      service = v;
    } else if (const char* v = value("--timeout-ms")) {
      char* end = nullptr;
      timeout_ms = std::strtol(v, &end, 10);
      if (*end != '\0' || timeout_ms < 1 || timeout_ms > 600000) {
        std::fprintf(stderr, "gaia-healthcheck: --timeout-ms: '%s', must be in [1, 600000]\n", v);
        return 1;
      }
    } else {
      std::fprintf(stderr, "gaia-healthcheck: unknown argument '%s' (--addr, --service, --timeout-ms)\n", arg.c_str());
      return 1;
    }
  }
  const gaia::HealthResult r = gaia::ProbeHealth(address, service, std::chrono::milliseconds(timeout_ms));
  std::fprintf(r.outcome == gaia::HealthOutcome::kServing ? stdout : stderr, "%s: %s\n", address.c_str(),
               r.detail.c_str());
  return static_cast<int>(r.outcome);
}
