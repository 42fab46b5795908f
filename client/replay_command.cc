// replay: drives an identity with a FLAME track over one Animate stream (frames written out,
// optional contact sheet and GIF), or in load mode (--streams N --duration S) over N concurrent
// streams looping the track; prints the stats line(s) on stdout.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "client/animate_stream.h"
#include "client/avatar_client.h"
#include "client/commands.h"
#include "client/console.h"
#include "client/identity_choice.h"
#include "client/output_format.h"
#include "client/replay_output.h"
#include "client/replay_stats.h"
#include "client/track_file.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

constexpr double kDefaultLatestFps = 25.0;

struct ReplayOptions {
  std::string server;
  std::string track_path;
  IdentityChoice identity;
  gaia::v1::OutputFormat format = gaia::v1::JPEG;
  int resolution = 512;
  gaia::v1::DeliveryPolicy policy = gaia::v1::LATEST;
  double fps = kDefaultLatestFps;
  std::string out_dir;
  std::string contact_sheet;
  std::string gif;
  int streams = 1;
  double duration_s = 0;  // > 0: load mode
  bool render_local = false;
  bool neutral_appearance = false;
};

absl::Status CheckPictureFlag(const CommandLine& line, const std::string& flag,
                              const std::string& extension, gaia::v1::OutputFormat format) {
  if (!line.Has(flag)) return absl::OkStatus();
  if (!absl::EndsWithIgnoreCase(line.String(flag, ""), extension)) {
    return absl::InvalidArgumentError(absl::StrFormat("--%s: expected a %s file, got '%s'", flag,
                                                      extension, line.String(flag, "")));
  }
  if (!IsImageFormat(format) && !line.Has("render-local")) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--%s: needs an image --format (jpeg or png) or --render-local", flag));
  }
  return absl::OkStatus();
}

// --streams N --duration S; either one turns load mode on, and then frames are not kept.
absl::Status ParseLoadFlags(const CommandLine& line, ReplayOptions& options) {
  if (!line.Has("streams") && !line.Has("duration")) return absl::OkStatus();
  if (!line.Has("duration")) return absl::InvalidArgumentError("--streams: needs --duration S");
  ASSIGN_OR_RETURN(const int64_t streams, line.Int("streams", 1, 1, 1000));
  options.streams = static_cast<int>(streams);
  ASSIGN_OR_RETURN(options.duration_s, line.Double("duration", 0, 0.001, 86400));
  for (const char* flag : {"out", "contact-sheet", "gif", "render-local"}) {
    if (line.Has(flag)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("--%s: not available in load mode (--streams/--duration)", flag));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<ReplayOptions> ParseReplayOptions(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"server", "identity", "seed", "out", "format", "resolution",
                                  "fps", "policy", "contact-sheet", "gif", "streams", "duration",
                                  "render-local", "neutral-appearance"}));
  RETURN_IF_ERROR(line.ExpectPositionals(1, "one TRACK (.npz, .jsonl or .csv)"));
  ReplayOptions options;
  options.server = line.String("server", kDefaultServer);
  options.track_path = line.positionals()[0];
  ASSIGN_OR_RETURN(options.identity, ParseIdentityChoice(line));
  ASSIGN_OR_RETURN(options.format, ParseOutputFormat(line.String("format", "jpeg")));
  ASSIGN_OR_RETURN(const int64_t resolution, line.Int("resolution", 512, 16, 16384));
  options.resolution = static_cast<int>(resolution);
  ASSIGN_OR_RETURN(const std::string policy,
                   line.Choice("policy", "latest", {"latest", "lossless"}));
  options.policy = policy == "lossless" ? gaia::v1::LOSSLESS : gaia::v1::LATEST;
  const double default_fps = options.policy == gaia::v1::LOSSLESS ? 0.0 : kDefaultLatestFps;
  ASSIGN_OR_RETURN(options.fps, line.Double("fps", default_fps, 0, 1000));
  options.out_dir = line.String("out", "");
  ASSIGN_OR_RETURN(options.render_local, line.Bool("render-local"));
  if (options.render_local && options.format != gaia::v1::RIG) {
    return absl::InvalidArgumentError("--render-local: needs --format rig (the client animates RIG streams)");
  }
  ASSIGN_OR_RETURN(options.neutral_appearance, line.Bool("neutral-appearance"));
  RETURN_IF_ERROR(CheckPictureFlag(line, "contact-sheet", ".png", options.format));
  RETURN_IF_ERROR(CheckPictureFlag(line, "gif", ".gif", options.format));
  options.contact_sheet = line.String("contact-sheet", "");
  options.gif = line.String("gif", "");
  RETURN_IF_ERROR(ParseLoadFlags(line, options));
  return options;
}

gaia::v1::StreamConfig MakeStreamConfig(const ReplayOptions& options,
                                        const std::string& identity_id, int expr_dim) {
  gaia::v1::StreamConfig config;
  config.set_identity_id(identity_id);
  *config.mutable_output() = MakeOutputConfig(options.format, options.resolution);
  config.mutable_output()->set_neutral_appearance(options.neutral_appearance);
  config.set_policy(options.policy);
  config.set_expr_dim(expr_dim);
  return config;
}

absl::Status MakeOutDir(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return absl::InternalError(
        absl::StrFormat("--out: cannot create '%s': %s", dir, error.message()));
  }
  return absl::OkStatus();
}

absl::Status RunSingleStream(AvatarClient& client, const ReplayOptions& options,
                             const StreamPlan& plan) {
  if (!options.out_dir.empty()) RETURN_IF_ERROR(MakeOutDir(options.out_dir));
  const FlameTrack& track = *plan.track;
  ReplayOutput output(
      {options.format, options.out_dir, options.contact_sheet, options.gif, track.num_frames(),
       options.render_local});
  StreamCounters counters;
  ProgressBar bar([&] {
    const uint64_t received = counters.frames_received.load();
    return Progress{static_cast<double>(counters.frames_sent.load()) / track.num_frames(),
                    absl::StrFormat("sent %d/%d, received %d", counters.frames_sent.load(),
                                    track.num_frames(), received)};
  });
  absl::StatusOr<ReplayStats> stats = RunAnimateStream(client.stub(), plan, &output, counters);
  bar.Finish();
  if (!stats.ok()) return stats.status();
  RETURN_IF_ERROR(output.WritePictures(TrackFrameRate(track, options.fps)));
  std::printf("%s\n", FormatStatsLine(*stats).c_str());
  if (options.render_local) std::printf("%s\n", output.LocalStatsLine().c_str());
  return absl::OkStatus();
}

absl::Status RunLoad(AvatarClient& client, const ReplayOptions& options, const StreamPlan& plan) {
  const int n = options.streams;
  std::vector<StreamCounters> counters(n);
  std::vector<absl::StatusOr<ReplayStats>> results(n, absl::UnknownError("not run"));
  const Clock::time_point start = Clock::now();
  ProgressBar bar([&] {
    uint64_t frames = 0;
    for (const StreamCounters& c : counters) frames += c.frames_received.load();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    return Progress{elapsed / options.duration_s,
                    absl::StrFormat("%d streams, %d frames received", n, frames)};
  });
  std::vector<std::thread> streams;
  for (int i = 0; i < n; ++i) {
    streams.emplace_back(
        [&, i] { results[i] = RunAnimateStream(client.stub(), plan, nullptr, counters[i]); });
  }
  for (std::thread& stream : streams) stream.join();
  bar.Finish();

  std::vector<ReplayStats> stats;
  absl::Status first_failure;
  for (int i = 0; i < n; ++i) {
    if (results[i].ok()) {
      stats.push_back(*results[i]);
      continue;
    }
    const absl::Status failure(results[i].status().code(),
                               absl::StrFormat("stream %d: %s", i, results[i].status().message()));
    PrintNotice(absl::StrFormat("gaia-client: %s", failure.message()));
    if (first_failure.ok()) first_failure = failure;
  }
  if (!first_failure.ok()) return first_failure;
  std::printf("%s\n", FormatStatsLine(CombineReplayStats(stats)).c_str());
  for (int i = 0; i < n; ++i) std::printf("%s\n", FormatStreamLine(i, stats[i]).c_str());
  return absl::OkStatus();
}

absl::Status Replay(const ReplayOptions& options) {
  ASSIGN_OR_RETURN(FlameTrack track, ReadFlameTrack(options.track_path));
  AvatarClient client(options.server);
  ASSIGN_OR_RETURN(const gaia::v1::ModelInfo info, client.GetModelInfo());
  RETURN_IF_ERROR(PadTrackExpr(track, info.expr_dim()));
  ASSIGN_OR_RETURN(const std::string identity_id,
                   ResolveIdentity(client, options.identity, track.shape));
  StreamPlan plan;
  plan.config = MakeStreamConfig(options, identity_id, info.expr_dim());
  plan.track = &track;
  plan.fps = options.fps;
  plan.loop_seconds = options.duration_s;
  if (options.duration_s > 0) return RunLoad(client, options, plan);
  return RunSingleStream(client, options, plan);
}

}  // namespace

absl::StatusOr<CommandAction> PrepareReplay(const CommandLine& line) {
  ASSIGN_OR_RETURN(const ReplayOptions options, ParseReplayOptions(line));
  return [options] { return Replay(options); };
}

}  // namespace gaia::client
