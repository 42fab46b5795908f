#include "client/flame_frame_message.h"

#include <span>

namespace gaia::client {
namespace {

void Assign(google::protobuf::RepeatedField<float>* field, std::span<const float> values) {
  field->Assign(values.begin(), values.end());
}

}  // namespace

gaia::v1::FlameFrame ToFlameFrame(const FlameParams& params, uint64_t sequence, double time_code,
                                  bool with_eyelids) {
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

}  // namespace gaia::client
