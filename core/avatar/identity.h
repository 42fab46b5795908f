// File: identity.h
//
// Identity: one generated head, ready to animate — the identity branch's output (w_s, β, Ā) and
// Ā lifted for every Gaussian (LiftedAttributes). This is what the server caches per identity
// (GAIA's 52 FPS trick: the identity branch runs once). Immutable once built.
//
//   ASSIGN_OR_RETURN(auto identity, CreateIdentity(*rig, generator, spec, &pool));
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "core/uv/avatar_rig.h"
#include "core/attributes/lifted_attributes.h"
#include "core/generator/generator.h"
#include "core/util/parallel.h"

namespace gaia {

struct Identity {
  std::shared_ptr<const GeneratedIdentity> generated;
  LiftedAttributes lifted;   // Ā through Eq. 7–9 (without I'(V_T))

  size_t bytes() const;      // memory held, for cache budgets
};

// Runs the identity branch and lifts Ā. The generator's resolution must equal the rig's map
// resolution (INVALID_ARGUMENT otherwise). `pool` may be null (single-threaded).
absl::StatusOr<std::shared_ptr<const Identity>> CreateIdentity(const AvatarRig& rig,
                                                               const Generator& generator,
                                                               const IdentitySpec& spec,
                                                               ThreadPool* pool);

// Lifts Ā of `generated` for the rig's Gaussians (the second half of CreateIdentity).
std::shared_ptr<const Identity> LiftIdentity(const AvatarRig& rig, const ActivationConstants& k,
                                             std::shared_ptr<const GeneratedIdentity> generated,
                                             ThreadPool* pool);

}  // namespace gaia
