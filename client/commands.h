// File: commands.h
//
// The commands of gaia-client (docs/client.md). Each Prepare* function checks a command line
// and returns the command as an action to run: its errors are usage errors (exit 2), the
// action's errors are failures (exit 1).
//
//   ASSIGN_OR_RETURN(CommandAction action, PrepareCommand(line));
//   RETURN_IF_ERROR(action());
#pragma once

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/command_line.h"

namespace gaia::client {

using CommandAction = std::function<absl::Status()>;

inline constexpr char kDefaultServer[] = "127.0.0.1:50051";

// The usage text (all commands and flags).
std::string UsageText();

// Dispatches on line.command(): create-identity, list, info, render, replay, make-demo-track, track.
absl::StatusOr<CommandAction> PrepareCommand(const CommandLine& line);

// create-identity [--seed S] [--shape v1,v2,... | --photo FILE]: prints the identity id (--photo:
// a JPEG/PNG of the user, docs/photo.md).
absl::StatusOr<CommandAction> PrepareCreateIdentity(const CommandLine& line);
// list: every identity, one line each: "<id> seed=<S> gaussians=<N> cached=<yes|no>".
absl::StatusOr<CommandAction> PrepareList(const CommandLine& line);
// info: GetModelInfo as "name: value" lines.
absl::StatusOr<CommandAction> PrepareInfo(const CommandLine& line);
// render [--identity ID | --seed S] [--params P.json] [--format F] [--resolution R] --out FILE
absl::StatusOr<CommandAction> PrepareRender(const CommandLine& line);
// replay TRACK [--identity ID | --seed S] [--out DIR] [--format F] [--resolution R] [--fps F]
//        [--policy latest|lossless] [--contact-sheet FILE.png] [--gif FILE.gif]
//        [--streams N --duration S]
absl::StatusOr<CommandAction> PrepareReplay(const CommandLine& line);
// make-demo-track OUT.npz [--seconds 6] [--fps 25]
absl::StatusOr<CommandAction> PrepareMakeDemoTrack(const CommandLine& line);
// track FRAMES_DIR --out TRACK.npz [--face-models DIR] [--head-model procedural|FILE.npz]: the
// face in each image of FRAMES_DIR (.png/.jpg/.jpeg, natural name order) fitted in sequence
// (core/photo/photo_track.h), written as a track replay plays; runs locally, no server.
absl::StatusOr<CommandAction> PrepareTrack(const CommandLine& line);

}  // namespace gaia::client
