// File: client_cli.h
//
// gaia-client's main as a function (so tests can run it in-process): parses the arguments,
// runs the command and returns the exit status: 0 done, 1 the command failed (an RPC, the server's
// in-band ERROR, a file), 2 a usage error (bad or unknown flag, missing argument).
//
//   int main(int argc, char** argv) { return gaia::client::RunClient({argv + 1, argv + argc}); }
#pragma once

#include <string>
#include <vector>

namespace gaia::client {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// `args` are the arguments after the program name.
int RunClient(const std::vector<std::string>& args);

}  // namespace gaia::client
