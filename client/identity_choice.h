// File: identity_choice.h
//
// `--identity ID | --seed S` of render and replay: an existing identity, or the identity of a
// seed (created on first use; CreateIdentity is idempotent, so a later call finds the same id).
//
//   ASSIGN_OR_RETURN(IdentityChoice choice, ParseIdentityChoice(line));         // usage errors
//   ASSIGN_OR_RETURN(std::string id, ResolveIdentity(client, choice, track.shape));
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/avatar_client.h"
#include "client/command_line.h"

namespace gaia::client {

struct IdentityChoice {
  std::string identity_id;  // given: use it as it is
  uint64_t seed = 0;        // else: the identity of this seed
};

// INVALID_ARGUMENT if both --identity and --seed are given, or --seed is not a uint64.
absl::StatusOr<IdentityChoice> ParseIdentityChoice(const CommandLine& line);

// The identity id: the given one, or CreateIdentity(seed, shape). With a given id, a non-empty
// `shape` (the track's β) cannot apply and is reported as ignored on stderr.
absl::StatusOr<std::string> ResolveIdentity(AvatarClient& client, const IdentityChoice& choice,
                                            const std::vector<float>& shape);

}  // namespace gaia::client
