// File: status_macros.h
//
// RETURN_IF_ERROR / ASSIGN_OR_RETURN with Abseil's semantics. Debian 12's Abseil 20220623
// ships neither macro, so they live here.
//
//   absl::StatusOr<HeadModel> LoadHead(const std::string& path) {
//     ASSIGN_OR_RETURN(Npz npz, ReadNpz(path));
//     RETURN_IF_ERROR(ValidateHeadModel(model));
//     ...
//   }
#pragma once

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define GAIA_STATUS_CONCAT_INNER(a, b) a##b
#define GAIA_STATUS_CONCAT(a, b) GAIA_STATUS_CONCAT_INNER(a, b)

// Evaluates `expr` (an absl::Status); returns it from the enclosing function if not OK.
#define RETURN_IF_ERROR(expr)                        \
  do {                                               \
    ::absl::Status gaia_status_ = (expr);            \
    if (!gaia_status_.ok()) return gaia_status_;     \
  } while (false)

// Evaluates `rexpr` (an absl::StatusOr<T>); on error returns its status, else moves the value
// into `lhs` (a declaration such as `Npz npz` or an existing variable).
#define ASSIGN_OR_RETURN(lhs, rexpr) \
  GAIA_ASSIGN_OR_RETURN_IMPL(GAIA_STATUS_CONCAT(gaia_statusor_, __LINE__), lhs, rexpr)

#define GAIA_ASSIGN_OR_RETURN_IMPL(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                               \
  if (!statusor.ok()) return std::move(statusor).status(); \
  lhs = std::move(statusor).value()
