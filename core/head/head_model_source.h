// File: head_model_source.h
//
// One way to name a head model everywhere (`--head-model` of every binary): "procedural" for
// the embedded licence-clean head, or a path to a converted FLAME npz (docs/flame-npz.md).
//
//   ASSIGN_OR_RETURN(std::shared_ptr<const HeadModel> head, LoadHeadModel("procedural"));
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/head/head_model.h"

namespace gaia {

inline constexpr char kProceduralHeadName[] = "procedural";

// NOT_FOUND for a missing file, INVALID_ARGUMENT (naming the key) for a malformed one.
absl::StatusOr<std::shared_ptr<const HeadModel>> LoadHeadModel(const std::string& spec);

}  // namespace gaia
