// make-demo-track: writes the generated demo track (demo_track.h) as a float32 npz.
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "client/commands.h"
#include "client/console.h"
#include "client/track_npz.h"
#include "common/demo_track.h"
#include "core/util/status_macros.h"

namespace gaia::client {

absl::StatusOr<CommandAction> PrepareMakeDemoTrack(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"seconds", "fps"}));
  RETURN_IF_ERROR(line.ExpectPositionals(1, "one OUT.npz"));
  const std::string out_path = line.positionals()[0];
  if (!absl::EndsWithIgnoreCase(out_path, ".npz")) {
    return absl::InvalidArgumentError(
        absl::StrFormat("make-demo-track: expected an OUT.npz path, got '%s'", out_path));
  }
  ASSIGN_OR_RETURN(const double seconds, line.Double("seconds", 6, 0.04, 3600));
  ASSIGN_OR_RETURN(const double fps, line.Double("fps", 25, 1, 240));
  return [out_path, seconds, fps]() -> absl::Status {
    const FlameTrack track = MakeDemoTrack(seconds, fps);
    RETURN_IF_ERROR(WriteNpzTrack(out_path, track));
    PrintNotice(absl::StrFormat("gaia-client: wrote %s (%d frames at %g fps)", out_path,
                                track.num_frames(), fps));
    return absl::OkStatus();
  };
}

}  // namespace gaia::client
