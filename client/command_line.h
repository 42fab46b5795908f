// File: command_line.h
//
// The command line of gaia-client: `--name value` / `--name=value` flags (every flag takes a
// value, but the switches kSwitches, which may stand alone: `--render-local`) anywhere, and positional arguments, the first of which is the command. Typed reads check
// ranges and name the flag; a flag the command does not know, one given twice or one without a
// value is an error. Errors are usage errors (gaia-client exits 2 on them).
//
//   ASSIGN_OR_RETURN(CommandLine line, ParseCommandLine(args));
//   RETURN_IF_ERROR(line.AllowOnly({"server", "seed", "shape"}));
//   ASSIGN_OR_RETURN(uint64_t seed, line.Uint64("seed", 0));
//   ASSIGN_OR_RETURN(double fps, line.Double("fps", 25, 0, 1000));
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gaia::client {

// Flags that take no value (`--render-local`; `--render-local=false` turns one off).
inline const std::vector<std::string> kSwitches = {"render-local", "neutral-appearance"};

class CommandLine {
 public:
  const std::string& command() const { return command_; }
  // Positional arguments after the command.
  const std::vector<std::string>& positionals() const { return positionals_; }

  bool Has(const std::string& flag) const { return flags_.count(flag) != 0; }
  // A switch: false when absent, true alone or as =true/=1, false as =false/=0.
  absl::StatusOr<bool> Bool(const std::string& flag) const;
  // INVALID_ARGUMENT "create-identity: unknown flag --gif" for a flag outside `allowed`.
  absl::Status AllowOnly(const std::vector<std::string>& allowed) const;
  // Exactly `count` positional arguments, described by `what` ("TRACK") in the error.
  absl::Status ExpectPositionals(size_t count, const std::string& what) const;

  std::string String(const std::string& flag, const std::string& fallback) const;
  absl::StatusOr<std::string> Required(const std::string& flag) const;
  // One of `choices`, else "--format: expected one of jpeg, png, ..., got 'gif'".
  absl::StatusOr<std::string> Choice(const std::string& flag, const std::string& fallback,
                                     const std::vector<std::string>& choices) const;
  absl::StatusOr<int64_t> Int(const std::string& flag, int64_t fallback, int64_t min,
                              int64_t max) const;
  absl::StatusOr<uint64_t> Uint64(const std::string& flag, uint64_t fallback) const;
  absl::StatusOr<double> Double(const std::string& flag, double fallback, double min,
                                double max) const;
  // Comma-separated finite numbers ("0.5,-1,2"); empty when the flag is absent.
  absl::StatusOr<std::vector<float>> FloatList(const std::string& flag) const;

 private:
  friend absl::StatusOr<CommandLine> ParseCommandLine(const std::vector<std::string>& args);
  std::optional<std::string> Value(const std::string& flag) const;

  std::string command_;
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> flags_;  // name without the dashes → value
};

// Parses the arguments after the program name. INVALID_ARGUMENT for a flag without a value, a
// flag given twice, or no command.
absl::StatusOr<CommandLine> ParseCommandLine(const std::vector<std::string>& args);

}  // namespace gaia::client
