// File: track_file.h
//
// Reading a FlameTrack (common/flame_track.h) to replay (docs/client.md, "Track formats"): from
// a VHAP/GaussianAvatars `.npz`, a `.jsonl` (one JSON object per frame) or a `.csv` (one row per
// frame), chosen by the file's extension; shorter `expr` rows are zero-padded when read.
//
//   ASSIGN_OR_RETURN(FlameTrack track, ReadFlameTrack("tracked_flame_params.npz"));
//   RETURN_IF_ERROR(PadTrackExpr(track, model_info.expr_dim()));
//   double t = TrackTimeCode(track, /*index=*/40, /*fps=*/25);   // 1.6 s unless the track says
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/flame_track.h"

namespace gaia::client {

// Reads `path` by its extension (.npz, .jsonl, .csv; any case). INVALID_ARGUMENT for another
// extension, an empty track or malformed content (messages start with the path); NOT_FOUND if
// the file cannot be opened.
absl::StatusOr<FlameTrack> ReadFlameTrack(const std::string& path);

// Zero-pads every frame's expr to `expr_dim` components (the model's ψ dimension).
// INVALID_ARGUMENT "expr: the track has 120 components, the model at most 100" if it is longer.
absl::Status PadTrackExpr(FlameTrack& track, int expr_dim);

// Makes every frame's expr as long as the longest one (zeros appended); used by the readers.
void EqualizeExprLengths(FlameTrack& track);

// Frame rate of the track's timeline: from its time codes when it has them (frames per second of
// their mean step), else `fps`, else (fps = 0, unpaced) 25.
double TrackFrameRate(const FlameTrack& track, double fps);

// Time code of the `index`-th frame sent when the track is replayed in a loop: the track's own
// time code (shifted by whole track lengths after the first pass) or index / TrackFrameRate.
double TrackTimeCode(const FlameTrack& track, int64_t index, double fps);

}  // namespace gaia::client
