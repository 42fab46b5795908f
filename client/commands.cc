#include "client/commands.h"

#include "absl/strings/str_format.h"

namespace gaia::client {

std::string UsageText() {
  return R"(gaia-client: command-line client of the GAIA avatar service (docs/client.md)

  gaia-client [--server HOST:PORT] create-identity [--seed S] [--shape v1,v2,... | --photo FILE]
  gaia-client [--server HOST:PORT] list
  gaia-client [--server HOST:PORT] info
  gaia-client [--server HOST:PORT] render [--identity ID | --seed S] [--params PARAMS.json]
      [--format jpeg|png|gaussians-f16|gaussians-f32|gaussians-q] [--resolution R] --out FILE
  gaia-client [--server HOST:PORT] replay TRACK [--identity ID | --seed S] [--out DIR]
      [--format jpeg|png|gaussians-f16|gaussians-f32|gaussians-q|rig [--render-local]]
      [--neutral-appearance] [--resolution R] [--fps F]
      [--policy latest|lossless] [--contact-sheet FILE.png] [--gif FILE.gif]
      [--streams N --duration S]
  gaia-client make-demo-track OUT.npz [--seconds 6] [--fps 25]
  gaia-client track FRAMES_DIR --out TRACK.npz [--face-models DIR] [--head-model procedural|FILE.npz]

--server defaults to 127.0.0.1:50051. TRACK is a .npz (VHAP/GaussianAvatars names), .jsonl or
.csv FLAME track. track fits the face in each image of FRAMES_DIR (.png, .jpg, .jpeg; in
natural name order) on this machine and writes a TRACK that replay plays. Exit status: 0 done, 1 failed, 2 usage error.
)";
}

absl::StatusOr<CommandAction> PrepareCommand(const CommandLine& line) {
  const std::string& command = line.command();
  if (command == "create-identity") return PrepareCreateIdentity(line);
  if (command == "list") return PrepareList(line);
  if (command == "info") return PrepareInfo(line);
  if (command == "render") return PrepareRender(line);
  if (command == "replay") return PrepareReplay(line);
  if (command == "make-demo-track") return PrepareMakeDemoTrack(line);
  if (command == "track") return PrepareTrack(line);
  return absl::InvalidArgumentError(absl::StrFormat(
      "unknown command '%s' (expected create-identity, list, info, render, replay, "
      "make-demo-track or track)",
      command));
}

}  // namespace gaia::client
