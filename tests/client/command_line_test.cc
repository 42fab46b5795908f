// gaia-client's command line: flag forms, typed reads with their limits, and the exit status 2
// with a message naming the flag for bad command lines (run in-process, no server needed).
#include "client/command_line.h"

#include "client/client_cli.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia::client {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

TEST(ClientCommandLine, ParsesFlagsAnywhereAndPositionals) {
  absl::StatusOr<CommandLine> line = ParseCommandLine(
      {"--server", "host:1", "replay", "track.npz", "--fps=12.5", "--shape", "-0.5,1,2e-1"});
  ASSERT_TRUE(line.ok()) << line.status();
  EXPECT_EQ(line->command(), "replay");
  EXPECT_EQ(line->positionals(), std::vector<std::string>{"track.npz"});
  EXPECT_EQ(line->String("server", ""), "host:1");
  EXPECT_EQ(*line->Double("fps", 0, 0, 1000), 12.5);
  EXPECT_EQ(*line->FloatList("shape"), (std::vector<float>{-0.5f, 1.0f, 0.2f}));
  EXPECT_EQ(*line->Int("resolution", 512, 16, 4096), 512);  // absent: the fallback
  EXPECT_TRUE(line->AllowOnly({"server", "fps", "shape"}).ok());
}

TEST(ClientCommandLine, SwitchesStandAlone) {
  absl::StatusOr<CommandLine> line =
      ParseCommandLine({"replay", "t.npz", "--render-local", "--out", "dir", "--neutral-appearance=false"});
  ASSERT_TRUE(line.ok()) << line.status();
  EXPECT_EQ(line->positionals(), std::vector<std::string>{"t.npz"});
  EXPECT_TRUE(*line->Bool("render-local"));
  EXPECT_EQ(line->String("out", ""), "dir");
  EXPECT_FALSE(*line->Bool("neutral-appearance"));
  EXPECT_FALSE(*line->Bool("absent"));
  absl::StatusOr<CommandLine> bad = ParseCommandLine({"replay", "--render-local=maybe"});
  ASSERT_TRUE(bad.ok());
  EXPECT_EQ(bad->Bool("render-local").status().message(), "--render-local: expected true or false, got 'maybe'");
}

TEST(ClientCommandLine, ErrorsNameTheFlagAndTheLimit) {
  EXPECT_EQ(ParseCommandLine({"info", "--server"}).status().message(), "--server: missing value");
  EXPECT_EQ(ParseCommandLine({"info", "--fps", "1", "--fps=2"}).status().message(),
            "--fps: given more than once");
  EXPECT_EQ(ParseCommandLine({"--server", "x:1"}).status().message(), "no command given");

  const CommandLine line = *ParseCommandLine({"replay", "--resolution", "8", "--fps", "nan",
                                              "--seed", "-1", "--shape", "1,x", "--gif", "a.gif"});
  EXPECT_EQ(line.Int("resolution", 512, 16, 4096).status().message(),
            "--resolution: expected an integer in [16, 4096], got '8'");
  EXPECT_EQ(line.Double("fps", 25, 0, 1000).status().message(),
            "--fps: expected a number in [0, 1000], got 'nan'");
  EXPECT_EQ(line.Uint64("seed", 0).status().message(),
            "--seed: expected an unsigned 64-bit integer, got '-1'");
  EXPECT_EQ(line.FloatList("shape").status().message(),
            "--shape: expected comma-separated finite numbers, got '1,x'");
  EXPECT_EQ(line.Choice("format", "gif", {"jpeg", "png"}).status().message(),
            "--format: expected one of jpeg, png, got 'gif'");
  EXPECT_EQ(line.Required("out").status().message(), "replay: --out is required");
  EXPECT_THAT(std::string(line.AllowOnly({"resolution", "fps", "seed", "shape"}).message()),
              HasSubstr("replay: unknown flag --gif"));
  EXPECT_EQ(line.ExpectPositionals(1, "one TRACK").message(),
            "replay: expected one TRACK, got 0 argument(s)");
}

// RunClient's exit status and stderr for a command line.
struct Outcome {
  int exit_code;
  std::string err;
};

Outcome RunCli(const std::vector<std::string>& args) {
  ::testing::internal::CaptureStderr();
  const int code = RunClient(args);
  return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(ClientCommandLine, BadCommandLinesExitTwoNamingTheFlag) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{}, "no command given"},
      {{"paint"}, "unknown command 'paint'"},
      {{"list", "--seed", "3"}, "list: unknown flag --seed"},
      {{"create-identity", "--seed", "x"}, "--seed: expected an unsigned 64-bit integer"},
      {{"create-identity", "--shape", "1,,2"}, "--shape: expected comma-separated"},
      {{"render", "--seed", "1"}, "render: --out is required"},
      {{"render", "--identity", "a", "--seed", "1", "--out", "x.jpg"},
       "--identity and --seed: give one or the other"},
      {{"render", "--format", "webp", "--out", "x"}, "--format: expected one of jpeg, png"},
      {{"replay"}, "replay: expected one TRACK"},
      {{"replay", "t.npz", "--policy", "fast"}, "--policy: expected one of latest, lossless"},
      {{"replay", "t.npz", "--fps", "-1"}, "--fps: expected a number in [0, 1000]"},
      {{"replay", "t.npz", "--resolution", "9"}, "--resolution: expected an integer in [16"},
      {{"replay", "t.npz", "--gif", "a.png"}, "--gif: expected a .gif file"},
      {{"replay", "t.npz", "--contact-sheet", "s.png", "--format", "gaussians-f16"},
       "--contact-sheet: needs an image --format"},
      {{"replay", "t.npz", "--streams", "4"}, "--streams: needs --duration"},
      {{"replay", "t.npz", "--render-local", "--format", "gaussians-q"}, "--render-local: needs --format rig"},
      {{"replay", "t.npz", "--format", "rig", "--render-local", "--streams", "2", "--duration", "1"},
       "--render-local: not available in load mode"},
      {{"replay", "t.npz", "--streams", "0", "--duration", "5"}, "--streams: expected an integer"},
      {{"replay", "t.npz", "--duration", "5", "--out", "dir"}, "--out: not available in load mode"},
      {{"make-demo-track", "demo.npz", "--fps", "0"}, "--fps: expected a number in [1, 240]"},
      {{"make-demo-track", "demo.json"}, "expected an OUT.npz path"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    const Outcome outcome = RunCli(c.args);
    EXPECT_EQ(outcome.exit_code, kExitUsage);
    EXPECT_THAT(outcome.err, HasSubstr(c.message));
  }
}

TEST(ClientCommandLine, HelpExitsZeroAndFailuresExitOne) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunClient({"--help"}), 0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("gaia-client [--server"));
  // A track that does not exist fails before any connection is made.
  const Outcome missing = RunCli({"replay", "/nonexistent/track.npz"});
  EXPECT_EQ(missing.exit_code, kExitFailure);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/track.npz"));
}

}  // namespace
}  // namespace gaia::client
