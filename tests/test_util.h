// File: test_util.h — helpers shared by the test suites.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "gtest/gtest.h"

namespace gaia {

// A fresh, empty scratch directory for the running test, under GAIA_TEST_TMPDIR (ctest runs
// tests in parallel processes, so each test gets its own).
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct CommandResult {
  int exit_code;       // the command's exit status, −1 if it did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs `binary args` through the shell and collects its output (stderr too unless
// `with_stderr` is false).
inline CommandResult RunCommand(const std::string& binary, const std::string& args, bool with_stderr = true) {
  const std::string cmd = binary + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Runs `GAIA_TOOL_BINARY args`.
inline CommandResult RunTool(const std::string& args) { return RunCommand(GAIA_TOOL_BINARY, args); }

}  // namespace gaia
