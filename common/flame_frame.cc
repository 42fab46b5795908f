#include "common/flame_frame.h"

#include <span>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/proto_fields.h"

namespace gaia {
namespace {

void Assign(google::protobuf::RepeatedField<float>* field, std::span<const float> values) {
  field->Assign(values.begin(), values.end());
}

}  // namespace

gaia::v1::FlameFrame ToFlameFrame(const FlameParams& params, uint64_t sequence, double time_code, bool with_eyelids) {
  gaia::v1::FlameFrame frame;
  frame.set_sequence(sequence);
  frame.set_time_code(time_code);
  Assign(frame.mutable_expr(), params.expr);
  if (with_eyelids) Assign(frame.mutable_eyelids(), params.eyelids);
  Assign(frame.mutable_rotation(), params.rotation);
  Assign(frame.mutable_neck_pose(), params.neck_pose);
  Assign(frame.mutable_jaw_pose(), params.jaw_pose);
  Assign(frame.mutable_eyes_pose(), params.eyes_pose);
  Assign(frame.mutable_translation(), params.translation);
  return frame;
}

absl::Status ParamsFromFrame(const v1::FlameFrame& f, int expr_dim, const std::string& field, FlameParams& p) {
  if (f.expr_size() > expr_dim) {
    return InvalidField(absl::StrCat(field, ".expr"),
                        absl::StrFormat("%d values, the stream declared expr_dim = %d", f.expr_size(), expr_dim));
  }
  if (auto s = CheckFinite(f.expr(), field, ".expr", kMaxCoefficient); !s.ok()) return s;
  p.shape.clear();
  p.expr.assign(f.expr().begin(), f.expr().end());
  p.eyelids = {};
  p.rotation = {};
  p.neck_pose = {};
  p.jaw_pose = {};
  p.eyes_pose = {};
  p.translation = {};
  if (auto s = CopyFixed(f.eyelids(), field, ".eyelids", kMaxCoefficient, p.eyelids); !s.ok()) return s;
  if (auto s = CopyFixed(f.rotation(), field, ".rotation", kMaxPoseComponent, p.rotation); !s.ok()) return s;
  if (auto s = CopyFixed(f.neck_pose(), field, ".neck_pose", kMaxPoseComponent, p.neck_pose); !s.ok()) return s;
  if (auto s = CopyFixed(f.jaw_pose(), field, ".jaw_pose", kMaxPoseComponent, p.jaw_pose); !s.ok()) return s;
  if (auto s = CopyFixed(f.eyes_pose(), field, ".eyes_pose", kMaxPoseComponent, p.eyes_pose); !s.ok()) return s;
  if (auto s = CopyFixed(f.translation(), field, ".translation", kMaxTranslationComponent, p.translation); !s.ok()) {
    return s;
  }
  if (!std::isfinite(f.time_code())) return InvalidField(absl::StrCat(field, ".time_code"), "not finite");
  return absl::OkStatus();
}

absl::StatusOr<FlameParams> ParamsFromFrame(const v1::FlameFrame& frame, int expr_dim, const std::string& field) {
  FlameParams params;
  if (auto s = ParamsFromFrame(frame, expr_dim, field, params); !s.ok()) return s;
  return params;
}

}  // namespace gaia
