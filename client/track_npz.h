// File: track_npz.h
//
// FLAME tracks as numpy .npz (the VHAP `tracked_flame_params.npz` / GaussianAvatars
// `flame_param.npz` layout): `expr (T,E)` (required), `rotation (T,3)`, `neck_pose (T,3)`,
// `jaw_pose (T,3)`, `eyes_pose (T,6)`, `translation (T,3)`, optional `eyelids (T,2)` and
// `shape (S,)` or `(1,S)`; float32 or float64. Missing pose arrays are zero; other members
// (`timestep_id` strings, `dynamic_offset`, ...) are ignored. Read with core/io's npz reader,
// which takes the ZIP64 headers numpy's np.savez writes.
//
//   ASSIGN_OR_RETURN(FlameTrack track, ReadNpzTrack("tracked_flame_params.npz"));
//   RETURN_IF_ERROR(WriteNpzTrack("copy.npz", track));
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/track_file.h"
#include "core/io/npz.h"

namespace gaia::client {

// Errors name the key: "neck_pose: 99 frames, expr has 100", "rotation: expected shape (T, 3)
// float32/float64, got (100, 4) float32", "frame 7: jaw_pose[1] is not finite".
absl::StatusOr<FlameTrack> TrackFromNpz(const Npz& npz);
absl::StatusOr<FlameTrack> ReadNpzTrack(const std::string& path);

// The track as float32 arrays under the names above (eyelids only if the track has them, shape
// only if non-empty; time codes are not stored).
Npz TrackToNpz(const FlameTrack& track);
absl::Status WriteNpzTrack(const std::string& path, const FlameTrack& track);

}  // namespace gaia::client
