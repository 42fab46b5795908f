// deploy/: Docker and Kubernetes cannot run on these machines, so the configs are checked here —
// yamllint on every YAML file, the settings long-lived gRPC streams need (Envoy route timeout 0s,
// RING_HASH on x-avatar-id, HTTP/2 upstream, gRPC health checks; native gRPC probes, preStop,
// grace period; non-root, exec-form entrypoint, STOPSIGNAL, HEALTHCHECK through
// gaia-healthcheck), and that the runtime image installs the package of every shared library
// the shipped binaries load directly (readelf NEEDED → dpkg -S).
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string Deploy(const std::string& file) {
  std::ifstream in(std::string(GAIA_SOURCE_DIR) + "/deploy/" + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DeployConfig, YamlIsLintClean) {
  const std::string dir = std::string(GAIA_SOURCE_DIR) + "/deploy";
  const CommandResult r = RunCommand("yamllint", "-s -c " + dir + "/.yamllint " + dir + "/docker-compose.yml " + dir +
                                                     "/prometheus.yml " + dir + "/k8s " + dir + "/envoy");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(DeployConfig, EnvoyKeepsStreamsAndIdentityAffinity) {
  const std::string envoy = Deploy("envoy/envoy.yaml");
  for (const char* needle : {"timeout: 0s", "lb_policy: RING_HASH", "header_name: x-avatar-id",
                             "http2_protocol_options", "grpc_health_check", "stream_idle_timeout"}) {
    EXPECT_THAT(envoy, HasSubstr(needle));
  }
}

TEST(DeployConfig, KubernetesUsesGrpcProbesAndDrains) {
  const std::string k8s = Deploy("k8s/gaia-server.yaml");
  for (const char* needle : {"grpc: {port: 50051, service: gaia.v1.AvatarService}", "preStop",
                             "terminationGracePeriodSeconds", "clusterIP: None", "kind: PodDisruptionBudget",
                             "runAsNonRoot: true", "kind: HorizontalPodAutoscaler", "name: gaia_streams_active",
                             "--metrics-port"}) {
    EXPECT_THAT(k8s, HasSubstr(needle));
  }
}

TEST(DeployConfig, DockerfileRuntimeStageIsSlimNonRootAndComplete) {
  const std::string docker = Deploy("Dockerfile");
  for (const char* needle : {"FROM debian:bookworm AS build", "bash deploy/install-deps.sh", "ctest --preset release",
                             "FROM debian:bookworm-slim AS runtime", "USER 10001", "STOPSIGNAL SIGTERM",
                             "ENTRYPOINT [\"/usr/local/bin/gaia-server\"", "HEALTHCHECK",
                             "/usr/local/bin/gaia-healthcheck"}) {
    EXPECT_THAT(docker, HasSubstr(needle));
  }
  const std::set<std::string> base = {"libc6", "libc6-i386", "libstdc++6", "libgcc-s1"};
  for (const char* binary : {GAIA_SERVER_BINARY, GAIA_CLIENT_BINARY, GAIA_HEALTHCHECK_BINARY}) {
    const CommandResult needed = RunCommand(
        "readelf", std::string("-d ") + binary + " | sed -n 's/.*(NEEDED).*\\[\\(.*\\)\\]/\\1/p'", false);
    ASSERT_EQ(needed.exit_code, 0);
    std::istringstream libs(needed.output);
    for (std::string lib; std::getline(libs, lib);) {
      const CommandResult owner = RunCommand("dpkg", "-S '*/" + lib + "' | head -n 1 | cut -d: -f1", false);
      std::string package = owner.output.substr(0, owner.output.find('\n'));
      ASSERT_FALSE(package.empty()) << lib;
      if (base.count(package)) continue;
      EXPECT_THAT(docker, HasSubstr(" " + package + " ")) << binary << " needs " << lib << " from " << package;
    }
  }
}

}  // namespace
}  // namespace gaia
