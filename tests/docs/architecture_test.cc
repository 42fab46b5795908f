// docs/architecture.md kept true: its table of folders and what each may include, held against
// every `#include "…"` of the project's sources (core/, common/, server/, client/, tools/, bench/,
// fuzz/). A folder's own files are always allowed; `core/*` allows every core/ folder; generated
// gaia.v1 headers count as proto/.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;

const fs::path kRoot(GAIA_SOURCE_DIR);

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The folder a project path belongs to: core/X, server/http, or the top folder.
std::string FolderOf(const std::string& path) {
  const size_t first = path.find('/');
  const std::string top = path.substr(0, first);
  if (first == std::string::npos) return top;
  const size_t second = path.find('/', first + 1);
  if (top == "core" || (top == "server" && path.compare(first + 1, second - first - 1, "http") == 0)) {
    if (second != std::string::npos) return path.substr(0, second);
  }
  return top;
}

// folder → what it may include, from the table's rows "| `folder/` | what | `a`, `b/*` … |".
std::map<std::string, std::vector<std::string>> AllowedIncludes() {
  std::map<std::string, std::vector<std::string>> allowed;
  const std::regex row(R"(^\| `([a-z/]+)/` \|[^|]*\|(.*)\|\s*$)");
  const std::regex item("`([a-z/*]+)`");
  std::istringstream lines(Slurp(kRoot / "docs/architecture.md"));
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    std::vector<std::string>& list = allowed[m[1]];
    const std::string cell = m[2];
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), item); it != std::sregex_iterator(); ++it) {
      list.push_back((*it)[1]);
    }
  }
  return allowed;
}

bool Allows(const std::vector<std::string>& list, const std::string& folder) {
  for (const std::string& a : list) {
    if (a == folder) return true;
    if (a.size() > 2 && a.compare(a.size() - 2, 2, "/*") == 0 && folder.rfind(a.substr(0, a.size() - 1), 0) == 0) {
      return true;
    }
  }
  return false;
}

TEST(Architecture, EveryIncludeIsOneTheTableAllows) {
  const auto allowed = AllowedIncludes();
  ASSERT_GE(allowed.size(), 15u) << "the table of docs/architecture.md was not found";
  const std::set<std::string> project = {"core", "common", "server", "client", "tools", "bench", "tests", "fuzz"};
  const std::regex include(R"re(^#include "([^"]+)")re");
  int checked = 0;
  for (const char* top : {"core", "common", "server", "client", "tools", "bench", "fuzz"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / top)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc" && ext != ".in") continue;
      const std::string file = fs::relative(entry.path(), kRoot).string();
      const std::string from = FolderOf(file);
      const auto rules = allowed.find(from);
      ASSERT_NE(rules, allowed.end()) << "docs/architecture.md has no row for " << from << "/ (" << file << ")";
      std::istringstream lines(Slurp(entry.path()));
      for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string target = m[1];
        std::string to;
        if (target.rfind("gaia/v1/", 0) == 0) {
          to = "proto";
        } else if (project.count(target.substr(0, target.find('/')))) {
          to = FolderOf(target);
        } else {
          continue;  // a third-party header
        }
        ++checked;
        if (to != from) {
          EXPECT_TRUE(Allows(rules->second, to)) << file << " includes " << target;
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace gaia
