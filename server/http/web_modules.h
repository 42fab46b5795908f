// File: web_modules.h
//
// WebModules: the npm JavaScript the viewer page loads beside its own embedded files (web/), read
// at start from gaia-server's --web-modules folder (deploy/fetch-web-modules.sh puts it at
// kDefaultWebModulesDir, server_options.h, pinned by web/modules/package-lock.json) and served
// at /modules/NAME. Today one file: fzstd.js (fzstd, MIT), the zstd decoder of the page's client-side GAUSSIANS_Q
// rendering. Third-party code is fetched, never committed or embedded.
//
//   ASSIGN_OR_RETURN(WebModules modules, LoadWebModules(options.web_modules));
//   if (const std::string* js = modules.Find("/modules/fzstd.js")) Send(*js);
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace gaia {

struct WebModules {
  std::map<std::string, std::string, std::less<>> files;  // "/modules/fzstd.js" → its bytes

  const std::string* Find(std::string_view path) const;
};

// Reads every module the page needs from `dir`. NOT_FOUND naming --web-modules, the missing file
// and deploy/fetch-web-modules.sh.
absl::StatusOr<WebModules> LoadWebModules(const std::string& dir);

}  // namespace gaia
