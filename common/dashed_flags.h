// File: dashed_flags.h — the command lines spell flags with dashes (--head-model, --cache-mb);
// Abseil names them with underscores. Shared by gaia-tool and gaia-server.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace gaia {

inline std::vector<std::string> DashesToUnderscores(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  for (std::string& a : args) {
    if (a.rfind("--", 0) != 0) continue;
    const size_t end = std::min(a.find('='), a.size());
    std::replace(a.begin() + 2, a.begin() + static_cast<std::ptrdiff_t>(end), '-', '_');
  }
  return args;
}

}  // namespace gaia
