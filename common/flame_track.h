// File: flame_track.h
//
// FlameTrack: a sequence of FLAME frames to replay (docs/client.md, "Track formats") — what the
// client's track readers (client/track_file.h) produce and the demo track (demo_track.h) is.
// Every frame's `expr` has the same length; the identity shape β, when the track has one, is
// kept once.
#pragma once

#include <vector>

#include "core/head/flame_params.h"

namespace gaia {

struct FlameTrack {
  std::vector<FlameParams> frames;  // `shape` empty in each; `expr` of one length
  std::vector<float> shape;         // β of the tracked identity, empty if the track has none
  std::vector<double> time_codes;   // seconds, one per frame, or empty (then frame / fps)
  bool has_eyelids = false;         // whether the track drives the eyelids

  int num_frames() const { return static_cast<int>(frames.size()); }
  int expr_dim() const { return frames.empty() ? 0 : static_cast<int>(frames[0].expr.size()); }
};

}  // namespace gaia
