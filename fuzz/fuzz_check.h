// File: fuzz_check.h — the contract every fuzzed parser keeps: it returns OK, or an error whose
// message says what is wrong (a crash, a sanitizer report or a bare error fails the target).
#pragma once

#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gaia::fuzz {

inline void ExpectOkOrExplained(const absl::Status& status) {
  if (status.ok() || !status.message().empty()) return;
  std::fprintf(stderr, "error without a message: %s\n", status.ToString().c_str());
  std::abort();
}

template <typename T>
void ExpectOkOrExplained(const absl::StatusOr<T>& result) {
  ExpectOkOrExplained(result.status());
}

}  // namespace gaia::fuzz
