#include "client/client_cli.h"

#include <cstdio>

#include "client/command_line.h"
#include "client/commands.h"

namespace gaia::client {
namespace {

// `help` as the command, or --help / -h anywhere.
bool WantsHelp(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "help") return true;
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") return true;
  }
  return false;
}

int Fail(int exit_code, const absl::Status& status) {
  std::fprintf(stderr, "gaia-client: %s\n", std::string(status.message()).c_str());
  if (exit_code == kExitUsage) std::fprintf(stderr, "Run 'gaia-client --help' for usage.\n");
  return exit_code;
}

}  // namespace

int RunClient(const std::vector<std::string>& args) {
  if (WantsHelp(args)) {
    std::fputs(UsageText().c_str(), stdout);
    return 0;
  }
  const absl::StatusOr<CommandLine> line = ParseCommandLine(args);
  if (!line.ok()) return Fail(kExitUsage, line.status());
  const absl::StatusOr<CommandAction> action = PrepareCommand(*line);
  if (!action.ok()) return Fail(kExitUsage, action.status());
  const absl::Status status = (*action)();
  if (!status.ok()) return Fail(kExitFailure, status);
  return 0;
}

}  // namespace gaia::client
