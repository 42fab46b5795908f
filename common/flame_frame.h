// File: flame_frame.h
//
// FlameParams ⇄ the wire's gaia.v1.FlameFrame (same field names), in one place for the server,
// the client and the viewer.
//
//   ToFlameFrame     what clients send. The eyelids go out only when asked for (a track without
//                    them leaves the model's eyelids alone); the other pose fields always carry
//                    their values.
//   ParamsFromFrame  what the server accepts, every field validated once (proto_fields.h):
//                    expr at most the stream's declared expr_dim, |ψ|, |eyelids| ≤ kMaxCoefficient,
//                    pose vectors of 0 or exactly 3 (eyes 6) values with |θ| ≤ kMaxPoseComponent,
//                    translation ≤ kMaxTranslationComponent, a finite time_code.
//
//   gaia::v1::FlameFrame frame = ToFlameFrame(track.frames[i], /*sequence=*/i, time_code, track.has_eyelids);
//   RETURN_IF_ERROR(ParamsFromFrame(request.frame(), expr_dim, "frame", params));
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/head/flame_params.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia {

gaia::v1::FlameFrame ToFlameFrame(const FlameParams& params, uint64_t sequence, double time_code, bool with_eyelids);

// Into `out`, reusing its storage (a stream's frames allocate nothing once `out.expr` has grown);
// on error `out` is unspecified. `expr_dim`: the stream's declared expression length (≤ the
// model's); `field` prefixes the names in errors.
absl::Status ParamsFromFrame(const v1::FlameFrame& frame, int expr_dim, const std::string& field, FlameParams& out);
absl::StatusOr<FlameParams> ParamsFromFrame(const v1::FlameFrame& frame, int expr_dim, const std::string& field);

}  // namespace gaia
