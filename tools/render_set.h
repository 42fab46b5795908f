// File: render_set.h
//
// The render list of `gaia-tool render-set` (render_set_command.h): a JSON array of
//   {"name": "s100_smile", "seed": 100, "params": {"expr": [0, 1.1]}, "yaw": 0.26, "pitch": 0}
// name: [A-Za-z0-9_.+-], 1–100 characters, not "." or "..", unique; seed: integer in
// [0, 2^64) (default 0); params: a FLAME parameter object (core/head/flame_params_json.h; default
// neutral); yaw, pitch: orbit angles in radians, finite with |value| ≤ 2π (default 0). Other keys
// are refused. Errors are INVALID_ARGUMENT naming the entry and the key:
// "render set[3].yaw: 9, must be finite with |value| ≤ 2π".
//
//   ASSIGN_OR_RETURN(std::vector<RenderSetEntry> set, ParseRenderSet(text));
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/head/flame_params.h"

namespace gaia {

inline constexpr size_t kMaxRenderSetEntries = 100000;
inline constexpr size_t kMaxRenderNameLength = 100;

struct RenderSetEntry {
  std::string name;
  uint64_t seed = 0;
  FlameParams params;
  double yaw = 0.0, pitch = 0.0;
};

// At most kMaxRenderSetEntries entries (RESOURCE_EXHAUSTED beyond). `params` is checked for
// syntax and finiteness here; its dimensions against a head model by the caller.
absl::StatusOr<std::vector<RenderSetEntry>> ParseRenderSet(std::string_view json);

}  // namespace gaia
