// The API from a client this project did not write: Python's official gRPC with protoc's
// generated message classes (tests/clients/python_client.py) creates an identity and streams
// JPEG frames from the real gaia-server.
#include <regex>

#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ForeignClients, PythonGrpcCreatesAnIdentityAndStreams) {
  auto server = ServerProcess::Start({"--uv-resolution", "32"});
  ASSERT_NE(server, nullptr);
  const auto dir = ScratchDir();
  const std::string source = GAIA_SOURCE_DIR;
  ASSERT_EQ(RunCommand("protoc", "--proto_path=" + source + "/proto --python_out=" + dir.string() + " " + source +
                                     "/proto/gaia/v1/avatar.proto")
                .exit_code,
            0);
  const CommandResult r = RunCommand(GAIA_PYTHON, source + "/tests/clients/python_client.py " + dir.string() + " " +
                                                      server->address());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("^[0-9a-f]{64} 4 True\n$"))) << r.output;
}

}  // namespace
}  // namespace gaia
