// File: proto_fields.h
//
// Checks of gaia.v1 message fields at the edge, in the service's error convention:
// INVALID_ARGUMENT naming the field as the client spelled it and the limit,
// e.g. "frame.jaw_pose: 2 values, expected 0 or 3" or "spec.z[4]: must be finite with |value| ≤ 10000".
// A field's name is given as a prefix and a member ("frame", ".jaw_pose"), joined only for an
// error, so that checking a valid message builds no string.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include <google/protobuf/repeated_field.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace gaia {

inline absl::Status InvalidField(absl::string_view field, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

// Every value finite with |value| ≤ limit.
template <typename Repeated>
absl::Status CheckFinite(const Repeated& values, absl::string_view field, absl::string_view member, double limit) {
  for (int i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || std::abs(values[i]) > limit) {
      return InvalidField(absl::StrFormat("%s%s[%d]", field, member, i),
                          absl::StrFormat("must be finite with |value| ≤ %g", limit));
    }
  }
  return absl::OkStatus();
}

// A fixed-size vector: 0 values (zero) or exactly N, each checked by CheckFinite.
template <size_t N>
absl::Status CopyFixed(const google::protobuf::RepeatedField<float>& values, absl::string_view field,
                       absl::string_view member, double limit, std::array<float, N>& out) {
  if (values.size() != 0 && values.size() != static_cast<int>(N)) {
    return InvalidField(absl::StrCat(field, member), absl::StrFormat("%d values, expected 0 or %d", values.size(), N));
  }
  if (auto s = CheckFinite(values, field, member, limit); !s.ok()) return s;
  for (int i = 0; i < values.size(); ++i) out[i] = values[i];
  return absl::OkStatus();
}

}  // namespace gaia
