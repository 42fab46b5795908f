#include "server/http/web_modules.h"

#include <filesystem>

#include "core/io/file_bytes.h"

namespace gaia {
namespace {

// The files of web/modules/package-lock.json's packages that the page loads.
constexpr std::string_view kModuleFiles[] = {"fzstd.js"};

}  // namespace

const std::string* WebModules::Find(std::string_view path) const {
  const auto it = files.find(path);
  return it == files.end() ? nullptr : &it->second;
}

absl::StatusOr<WebModules> LoadWebModules(const std::string& dir) {
  WebModules modules;
  for (const std::string_view name : kModuleFiles) {
    const std::filesystem::path file = std::filesystem::path(dir) / name;
    absl::StatusOr<std::string> bytes = ReadFileBytes(file.string(), "--web-modules");
    if (!bytes.ok() || bytes->empty()) {
      return absl::NotFoundError("--web-modules: " + file.string() +
                                 " is missing or empty (deploy/fetch-web-modules.sh installs it)");
    }
    modules.files.emplace("/modules/" + std::string(name), *std::move(bytes));
  }
  return modules;
}

}  // namespace gaia
