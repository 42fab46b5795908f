#include "client/replay_output.h"

#include <filesystem>

#include "absl/strings/str_format.h"
#include "client/animated_gif.h"
#include "client/output_format.h"
#include "client/rgb8_image.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia::client {

ReplayOutput::ReplayOutput(ReplayOutputOptions options)
    : options_(std::move(options)), gaussians_(options_.format) {
  if (!options_.contact_sheet.empty()) sheet_.emplace(options_.track_frames);
  if (!options_.gif.empty()) gif_frames_.emplace(options_.track_frames);
  if (options_.render_local) local_.emplace();
}

std::string ReplayOutput::FramePath(uint64_t sequence) const {
  return (std::filesystem::path(options_.out_dir) /
          absl::StrFormat("%06d%s", sequence, local_ ? ".png" : FrameFileExtension(options_.format)))
      .string();
}

absl::Status ReplayOutput::OnGaussianStatic(const std::string& payload) {
  RETURN_IF_ERROR(gaussians_.SetStatic(payload));
  if (options_.out_dir.empty()) return absl::OkStatus();
  return WriteFileAtomically((std::filesystem::path(options_.out_dir) / "static.bin").string(), payload, "--out");
}

absl::Status ReplayOutput::OnFrame(uint64_t sequence, const std::string& payload) {
  if (IsImageFormat(options_.format)) {
    RETURN_IF_ERROR(KeepThumbnails(sequence, payload, FrameFileExtension(options_.format)));
  } else {
    RETURN_IF_ERROR(CheckGaussianFrame(sequence, payload));
  }
  if (!local_) {
    if (options_.out_dir.empty()) return absl::OkStatus();
    return WriteFileAtomically(FramePath(sequence), payload, "--out");
  }
  ASSIGN_OR_RETURN(const std::string png, RenderLocally(sequence));
  RETURN_IF_ERROR(KeepThumbnails(sequence, png, ".png"));
  if (options_.out_dir.empty()) return absl::OkStatus();
  return WriteFileAtomically(FramePath(sequence), png, "--out");
}

absl::StatusOr<std::string> ReplayOutput::RenderLocally(uint64_t sequence) {
  if (gaussians_.rig() == nullptr) {
    return absl::InvalidArgumentError(absl::StrFormat("frame %d: --render-local needs a RIG stream", sequence));
  }
  absl::StatusOr<std::string> png = local_->Draw(*gaussians_.rig());
  if (!png.ok()) return absl::InvalidArgumentError(absl::StrFormat("frame %d: %s", sequence, png.status().message()));
  return png;
}

std::string ReplayOutput::LocalStatsLine() const { return local_ ? local_->StatsLine() : std::string();
}

absl::Status ReplayOutput::CheckGaussianFrame(uint64_t sequence, const std::string& payload) {
  if (!gaussians_.has_static()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("frame %d: arrived before the gaussian_static part", sequence));
  }
  absl::StatusOr<uint64_t> buffer_sequence = gaussians_.Apply(payload);
  if (!buffer_sequence.ok()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("frame %d: %s", sequence, buffer_sequence.status().message()));
  }
  if (*buffer_sequence != sequence) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "frame %d: its Gaussian buffer carries sequence %d", sequence, *buffer_sequence));
  }
  return absl::OkStatus();
}

absl::Status ReplayOutput::KeepThumbnails(uint64_t sequence, const std::string& payload,
                                          const std::string& extension) {
  const bool for_sheet = sheet_.has_value() && sheet_->Wants(sequence);
  const bool for_gif = gif_frames_.has_value() && gif_frames_->Wants(sequence);
  if (!for_sheet && !for_gif) return absl::OkStatus();
  absl::StatusOr<Rgb8Image> image =
      DecodeImage(payload, "frame" + extension);
  if (!image.ok()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("frame %d: %s", sequence, image.status().message()));
  }
  Rgb8Image thumbnail = FitWithin(*image, kThumbnailSide);
  if (for_sheet) sheet_->Add(sequence, thumbnail);
  if (for_gif) gif_frames_->Add(sequence, std::move(thumbnail));
  return absl::OkStatus();
}

absl::Status ReplayOutput::WritePictures(double frame_rate) const {
  if (sheet_.has_value()) {
    if (sheet_->empty()) {
      return absl::FailedPreconditionError("--contact-sheet: no frame arrived to show");
    }
    RETURN_IF_ERROR(WritePngImage(options_.contact_sheet, sheet_->Compose()));
  }
  if (gif_frames_.has_value()) {
    if (gif_frames_->frames().empty()) {
      return absl::FailedPreconditionError("--gif: no frame arrived to show");
    }
    RETURN_IF_ERROR(
        WriteAnimatedGif(options_.gif, gif_frames_->frames(), gif_frames_->FrameRate(frame_rate)));
  }
  return absl::OkStatus();
}

}  // namespace gaia::client
