// File: web_assets.h
//
// The viewer page's files (web/), embedded into gaia-server at build time by
// embed_web_assets.cmake, so the binary serves them with no files beside it.
//
//   if (const WebAsset* asset = FindWebAsset("/viewer.js")) Send(asset->content_type, asset->bytes);
#pragma once

#include <cstddef>
#include <string_view>

namespace gaia {

struct WebAsset {
  std::string_view path;          // "/index.html", "/viewer.js", ...
  std::string_view content_type;
  std::string_view bytes;
};

// The asset served at `path` ("/" is "/index.html"); null if there is none.
const WebAsset* FindWebAsset(std::string_view path);

// Generated (web_assets_data.cc).
extern const WebAsset kWebAssets[];
extern const size_t kNumWebAssets;

}  // namespace gaia
