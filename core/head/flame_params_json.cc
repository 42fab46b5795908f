#include "core/head/flame_params_json.h"

#include <cmath>
#include <span>

#include "absl/strings/str_format.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

using nlohmann::json;

absl::StatusOr<std::vector<float>> NumberArray(const std::string& key, const json& value) {
  const json* array = &value;
  if (array->is_array() && array->size() == 1 && (*array)[0].is_array()) array = &(*array)[0];
  if (!array->is_array()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: expected an array of numbers", key));
  }
  std::vector<float> out;
  out.reserve(array->size());
  for (size_t i = 0; i < array->size(); ++i) {
    const json& x = (*array)[i];
    if (!x.is_number()) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: not a number", key, i));
    }
    const float f = static_cast<float>(x.get<double>());
    if (!std::isfinite(f)) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: not a finite float", key, i));
    }
    out.push_back(f);
  }
  return out;
}

absl::Status CopyFixed(const std::string& key, const std::vector<float>& values,
                       std::span<float> dst) {
  if (values.size() != dst.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: expected %d numbers, got %d", key,
                                                      dst.size(), values.size()));
  }
  std::copy(values.begin(), values.end(), dst.begin());
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<FlameParams> ParseFlameParamsJson(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrFormat("params: malformed JSON: %s", e.what()));
  }
  if (!doc.is_object()) return absl::InvalidArgumentError("params: expected a JSON object");
  FlameParams p;
  const std::pair<const char*, std::span<float>> fixed[] = {
      {"eyelids", p.eyelids},     {"rotation", p.rotation}, {"neck_pose", p.neck_pose},
      {"jaw_pose", p.jaw_pose},   {"eyes_pose", p.eyes_pose}, {"translation", p.translation}};
  for (const auto& [key, value] : doc.items()) {
    ASSIGN_OR_RETURN(std::vector<float> numbers, NumberArray(key, value));
    if (key == "shape") {
      p.shape = std::move(numbers);
      continue;
    }
    if (key == "expr") {
      p.expr = std::move(numbers);
      continue;
    }
    bool known = false;
    for (const auto& [name, dst] : fixed) {
      if (key != name) continue;
      RETURN_IF_ERROR(CopyFixed(key, numbers, dst));
      known = true;
    }
    if (!known) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "params: unknown key '%s' (expected shape, expr, eyelids, rotation, neck_pose, "
          "jaw_pose, eyes_pose, translation)", key));
    }
  }
  return p;
}

absl::StatusOr<FlameParams> ReadFlameParamsJson(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string text, ReadFileBytes(path, "params"));
  return ParseFlameParamsJson(text);
}

}  // namespace gaia
