// File: replay_output.h
//
// Where the frames of a replay go (docs/client.md, "Output layout"): image payloads as
// DIR/000000.jpg (or .png), 000001.jpg, ... named by sequence; Gaussian payloads as
// DIR/static.bin once, then DIR/000000.bin, ... (the reassembled buffers, checked with the
// decoders of core/encode/gaussian_buffer.h); and thumbnails for the contact sheet and GIF.
//
//   ReplayOutput output(options);
//   ... RunAnimateStream(stub, plan, &output, counters) ...
//   RETURN_IF_ERROR(output.WritePictures(TrackFrameRate(track, fps)));
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "client/replay_pictures.h"
#include "client/stream_receiver.h"
#include "client/gaussian_stream_decoder.h"
#include "client/local_render.h"
#include "gaia/v1/avatar.pb.h"

namespace gaia::client {

struct ReplayOutputOptions {
  gaia::v1::OutputFormat format = gaia::v1::JPEG;
  std::string out_dir;        // empty: frames are not written
  std::string contact_sheet;  // PNG path, or empty (image formats only)
  std::string gif;            // GIF path, or empty (image formats only)
  int64_t track_frames = 0;   // frames the replay sends (for the pictures' picks)
  bool render_local = false;  // RIG: animate and render each frame here, DIR/000000.png …
};

class ReplayOutput : public StreamSink {
 public:
  // `options.out_dir`, if given, must exist.
  explicit ReplayOutput(ReplayOutputOptions options);

  // Gaussian formats: decodes the static part (INVALID_ARGUMENT if malformed) and writes it.
  absl::Status OnGaussianStatic(const std::string& payload) override;
  // Writes the frame; Gaussian payloads must apply to the static part and carry `sequence`.
  absl::Status OnFrame(uint64_t sequence, const std::string& payload) override;

  // Writes the contact sheet and the GIF (at the GIF's share of `frame_rate`), if asked for.
  // FAILED_PRECONDITION naming the flag if no frame arrived for them.
  absl::Status WritePictures(double frame_rate) const;
  // --render-local: the local animate + render figures (LocalRender::StatsLine), else empty.
  std::string LocalStatsLine() const;

 private:
  std::string FramePath(uint64_t sequence) const;
  absl::Status CheckGaussianFrame(uint64_t sequence, const std::string& payload);
  absl::Status KeepThumbnails(uint64_t sequence, const std::string& payload, const std::string& extension);
  // The locally rendered PNG of the frame just applied.
  absl::StatusOr<std::string> RenderLocally(uint64_t sequence);

  ReplayOutputOptions options_;
  GaussianStreamDecoder gaussians_;
  std::optional<ContactSheetFrames> sheet_;
  std::optional<GifFrames> gif_frames_;
  std::optional<LocalRender> local_;
};

}  // namespace gaia::client
