#include "client/command_line.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace gaia::client {
namespace {

bool IsFlag(const std::string& arg) { return arg.size() > 2 && arg.rfind("--", 0) == 0; }

absl::Status NotANumber(const std::string& flag, const std::string& value,
                        const std::string& what) {
  return absl::InvalidArgumentError(
      absl::StrFormat("--%s: expected %s, got '%s'", flag, what, value));
}

}  // namespace

absl::StatusOr<CommandLine> ParseCommandLine(const std::vector<std::string>& args) {
  CommandLine line;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!IsFlag(arg)) {
      if (line.command_.empty()) {
        line.command_ = arg;
      } else {
        line.positionals_.push_back(arg);
      }
      continue;
    }
    std::string name = arg.substr(2);
    std::string value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name.resize(eq);
    } else if (std::find(kSwitches.begin(), kSwitches.end(), name) != kSwitches.end()) {
      value = "true";
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return absl::InvalidArgumentError(absl::StrFormat("--%s: missing value", name));
    }
    if (!line.flags_.emplace(name, value).second) {
      return absl::InvalidArgumentError(absl::StrFormat("--%s: given more than once", name));
    }
  }
  if (line.command_.empty()) return absl::InvalidArgumentError("no command given");
  return line;
}

absl::Status CommandLine::AllowOnly(const std::vector<std::string>& allowed) const {
  for (const auto& [name, value] : flags_) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: unknown flag --%s (known: --%s)", command_, name, absl::StrJoin(allowed, ", --")));
    }
  }
  return absl::OkStatus();
}

absl::Status CommandLine::ExpectPositionals(size_t count, const std::string& what) const {
  if (positionals_.size() == count) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: expected %s, got %d argument(s)", command_, what, positionals_.size()));
}

absl::StatusOr<bool> CommandLine::Bool(const std::string& flag) const {
  const std::optional<std::string> value = Value(flag);
  if (!value || *value == "false" || *value == "0") return false;
  if (*value == "true" || *value == "1") return true;
  return absl::InvalidArgumentError(absl::StrFormat("--%s: expected true or false, got '%s'", flag, *value));
}

std::optional<std::string> CommandLine::Value(const std::string& flag) const {
  const auto it = flags_.find(flag);
  if (it == flags_.end()) return std::nullopt;
  return it->second;
}

std::string CommandLine::String(const std::string& flag, const std::string& fallback) const {
  return Value(flag).value_or(fallback);
}

absl::StatusOr<std::string> CommandLine::Required(const std::string& flag) const {
  const std::optional<std::string> value = Value(flag);
  if (!value.has_value() || value->empty()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: --%s is required", command_, flag));
  }
  return *value;
}

absl::StatusOr<std::string> CommandLine::Choice(const std::string& flag,
                                                const std::string& fallback,
                                                const std::vector<std::string>& choices) const {
  const std::string value = String(flag, fallback);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  return absl::InvalidArgumentError(absl::StrFormat("--%s: expected one of %s, got '%s'", flag,
                                                    absl::StrJoin(choices, ", "), value));
}

absl::StatusOr<int64_t> CommandLine::Int(const std::string& flag, int64_t fallback, int64_t min,
                                         int64_t max) const {
  const std::optional<std::string> text = Value(flag);
  if (!text.has_value()) return fallback;
  const std::string range = absl::StrFormat("an integer in [%d, %d]", min, max);
  int64_t value = 0;
  if (!absl::SimpleAtoi(*text, &value) || value < min || value > max) {
    return NotANumber(flag, *text, range);
  }
  return value;
}

absl::StatusOr<uint64_t> CommandLine::Uint64(const std::string& flag, uint64_t fallback) const {
  const std::optional<std::string> text = Value(flag);
  if (!text.has_value()) return fallback;
  uint64_t value = 0;
  if (text->find('-') != std::string::npos || !absl::SimpleAtoi(*text, &value)) {
    return NotANumber(flag, *text, "an unsigned 64-bit integer");
  }
  return value;
}

absl::StatusOr<double> CommandLine::Double(const std::string& flag, double fallback, double min,
                                           double max) const {
  const std::optional<std::string> text = Value(flag);
  if (!text.has_value()) return fallback;
  double value = 0;
  if (!absl::SimpleAtod(*text, &value) || !std::isfinite(value) || value < min || value > max) {
    return NotANumber(flag, *text, absl::StrFormat("a number in [%g, %g]", min, max));
  }
  return value;
}

absl::StatusOr<std::vector<float>> CommandLine::FloatList(const std::string& flag) const {
  const std::optional<std::string> text = Value(flag);
  std::vector<float> values;
  if (!text.has_value()) return values;
  for (const absl::string_view item : absl::StrSplit(*text, ',')) {
    float value = 0;
    if (!absl::SimpleAtof(item, &value) || !std::isfinite(value)) {
      return NotANumber(flag, *text, "comma-separated finite numbers");
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace gaia::client
