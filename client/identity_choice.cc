#include "client/identity_choice.h"

#include "client/console.h"
#include "core/util/status_macros.h"

namespace gaia::client {

absl::StatusOr<IdentityChoice> ParseIdentityChoice(const CommandLine& line) {
  if (line.Has("identity") && line.Has("seed")) {
    return absl::InvalidArgumentError("--identity and --seed: give one or the other");
  }
  IdentityChoice choice;
  if (line.Has("identity")) {
    ASSIGN_OR_RETURN(choice.identity_id, line.Required("identity"));
  }
  ASSIGN_OR_RETURN(choice.seed, line.Uint64("seed", 0));
  return choice;
}

absl::StatusOr<std::string> ResolveIdentity(AvatarClient& client, const IdentityChoice& choice,
                                            const std::vector<float>& shape) {
  if (!choice.identity_id.empty()) {
    if (!shape.empty()) {
      PrintNotice("gaia-client: the shape (β) of the input is ignored: --identity fixes it");
    }
    return choice.identity_id;
  }
  gaia::v1::IdentitySpec spec;
  spec.set_seed(choice.seed);
  spec.mutable_shape()->Assign(shape.begin(), shape.end());
  ASSIGN_OR_RETURN(gaia::v1::Identity identity, client.CreateIdentity(spec));
  return identity.id();
}

}  // namespace gaia::client
