#include "core/head/flame_params.h"

#include <cmath>
#include <span>
#include <string_view>

#include "absl/strings/str_format.h"
#include "core/head/head_model.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

absl::Status CheckValues(std::string_view field, std::span<const float> values, float limit) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: not finite", field, i));
    }
    if (std::abs(values[i]) > limit) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s[%d]: %g is outside [-%g, %g]", field, i, values[i], limit, limit));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckLength(std::string_view field, size_t length, int limit) {
  if (length > static_cast<size_t>(limit)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: %d values, the model has at most %d", field, length, limit));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateFlameParams(const FlameParams& p, const HeadModel& model) {
  RETURN_IF_ERROR(CheckLength("shape", p.shape.size(), model.n_shape));
  RETURN_IF_ERROR(CheckLength("expr", p.expr.size(), model.n_expr));
  const struct {
    std::string_view field;
    std::span<const float> values;
    float limit;
  } fields[] = {
      {"shape", p.shape, kMaxCoefficient},
      {"expr", p.expr, kMaxCoefficient},
      {"eyelids", p.eyelids, kMaxCoefficient},
      {"rotation", p.rotation, kMaxPoseComponent},
      {"neck_pose", p.neck_pose, kMaxPoseComponent},
      {"jaw_pose", p.jaw_pose, kMaxPoseComponent},
      {"eyes_pose", p.eyes_pose, kMaxPoseComponent},
      {"translation", p.translation, kMaxTranslationComponent},
  };
  for (const auto& f : fields) {
    RETURN_IF_ERROR(CheckValues(f.field, f.values, f.limit));
  }
  return absl::OkStatus();
}

}  // namespace gaia
