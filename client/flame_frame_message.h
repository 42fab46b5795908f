// File: flame_frame_message.h
//
// FlameParams as the wire's gaia.v1.FlameFrame (same field names). The eyelids go out only when
// asked for (a track without them leaves the model's eyelids alone); the other pose fields
// always carry their values.
//
//   gaia::v1::FlameFrame frame = ToFlameFrame(track.frames[i], /*sequence=*/i, time_code,
//                                             track.has_eyelids);
#pragma once

#include <cstdint>

#include "core/head/flame_params.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia::client {

gaia::v1::FlameFrame ToFlameFrame(const FlameParams& params, uint64_t sequence, double time_code,
                                  bool with_eyelids);

}  // namespace gaia::client
