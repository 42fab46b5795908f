// The API from Node.js: the official @grpc/grpc-js with @grpc/proto-loader reading
// proto/gaia/v1/avatar.proto (tests/clients/node/client.js, versions pinned by its
// package-lock.json, installed by `npm ci` into the test's scratch directory) creates an identity
// and streams JPEG frames from the real gaia-server. Needs node and npm (deploy/install-deps.sh)
// and the npm registry; without them the test fails.
#include <filesystem>
#include <regex>

#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ForeignClients, NodeGrpcJsCreatesAnIdentityAndStreams) {
  auto server = ServerProcess::Start({"--uv-resolution", "32"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::filesystem::path source = GAIA_SOURCE_DIR;
  for (const char* file : {"package.json", "package-lock.json", "client.js"}) {
    std::filesystem::copy_file(source / "tests/clients/node" / file, dir / file);
  }
  const CommandResult install = RunCommand("npm", "ci --prefix " + dir.string() + " --no-audit --no-fund --ignore-scripts");
  ASSERT_EQ(install.exit_code, 0) << install.output;
  const CommandResult r =
      RunCommand("node", (dir / "client.js").string() + " " + (source / "proto").string() + " " + server->address());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("^[0-9a-f]{64} 4 True\n$"))) << r.output;
}

}  // namespace
}  // namespace gaia
