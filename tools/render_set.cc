#include "tools/render_set.h"

#include <cmath>
#include <set>

#include "absl/strings/str_format.h"
#include "core/head/flame_params_json.h"
#include "core/util/math.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

using nlohmann::json;

absl::Status Invalid(size_t i, std::string_view key, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrFormat("render set[%d].%s: %s", i, key, what));
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.size() > kMaxRenderNameLength || name == "." || name == "..") return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == '+';
    if (!ok) return false;
  }
  return true;
}

absl::StatusOr<double> Angle(size_t i, const char* key, const json& v) {
  if (!v.is_number()) return Invalid(i, key, "expected a number (radians)");
  const double a = v.get<double>();
  if (!std::isfinite(a) || std::abs(a) > 2 * kPi) {
    return Invalid(i, key, absl::StrFormat("%g, must be finite with |value| ≤ 2π", a));
  }
  return a;
}

absl::StatusOr<RenderSetEntry> ParseEntry(size_t i, const json& item) {
  if (!item.is_object()) {
    return absl::InvalidArgumentError(absl::StrFormat("render set[%d]: expected an object", i));
  }
  RenderSetEntry e;
  bool has_name = false;
  for (const auto& [key, value] : item.items()) {
    if (key == "name") {
      if (!value.is_string() || !ValidName(value.get<std::string>())) {
        return Invalid(i, key, absl::StrFormat("expected 1-%d characters of [A-Za-z0-9_.+-]", kMaxRenderNameLength));
      }
      e.name = value.get<std::string>();
      has_name = true;
    } else if (key == "seed") {
      if (!value.is_number_unsigned()) return Invalid(i, key, "expected an integer in [0, 2^64)");
      e.seed = value.get<uint64_t>();
    } else if (key == "params") {
      absl::StatusOr<FlameParams> params = ParseFlameParamsJson(value.dump());
      if (!params.ok()) return Invalid(i, key, std::string(params.status().message()));
      e.params = *std::move(params);
    } else if (key == "yaw") {
      ASSIGN_OR_RETURN(e.yaw, Angle(i, "yaw", value));
    } else if (key == "pitch") {
      ASSIGN_OR_RETURN(e.pitch, Angle(i, "pitch", value));
    } else {
      return Invalid(i, key, "unknown key (expected name, seed, params, yaw, pitch)");
    }
  }
  if (!has_name) return Invalid(i, "name", "missing");
  return e;
}

}  // namespace

absl::StatusOr<std::vector<RenderSetEntry>> ParseRenderSet(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrFormat("render set: malformed JSON: %s", e.what()));
  }
  if (!doc.is_array()) return absl::InvalidArgumentError("render set: expected a JSON array of renders");
  if (doc.size() > kMaxRenderSetEntries) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("render set: %d entries, at most %d", doc.size(), kMaxRenderSetEntries));
  }
  std::vector<RenderSetEntry> set;
  std::set<std::string> names;
  for (size_t i = 0; i < doc.size(); ++i) {
    ASSIGN_OR_RETURN(RenderSetEntry e, ParseEntry(i, doc[i]));
    if (!names.insert(e.name).second) return Invalid(i, "name", "'" + e.name + "' is used twice");
    set.push_back(std::move(e));
  }
  return set;
}

}  // namespace gaia
