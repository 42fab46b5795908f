// track: FLAME parameters from a folder of images of one face (core/photo/photo_track.h), written
// as an npz track that replay plays (docs/client.md, "Commands": track).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "client/commands.h"
#include "client/console.h"
#include "client/track_npz.h"
#include "core/face/face_analysis.h"
#include "core/head/head_model_source.h"
#include "core/io/file_bytes.h"
#include "core/photo/photo_track.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

namespace fs = std::filesystem;

struct TrackOptions {
  std::string frames_dir, out_path, face_models, head_model;
};

bool IsImageName(const fs::path& path) {
  const std::string extension = absl::AsciiStrToLower(path.extension().string());
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg";
}

// Names in natural order: runs of digits compare as numbers ("f2" before "f10").
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      const size_t za = na.find_first_not_of('0'), zb = nb.find_first_not_of('0');
      const std::string va = za == std::string::npos ? "" : na.substr(za), vb = zb == std::string::npos ? "" : nb.substr(zb);
      if (va.size() != vb.size()) return va.size() < vb.size();
      if (va != vb) return va < vb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// The images of `dir` (.png, .jpg, .jpeg), in natural order of their names.
absl::StatusOr<std::vector<fs::path>> FrameImages(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return absl::NotFoundError(absl::StrFormat("FRAMES_DIR: '%s' is not a folder", dir));
  std::vector<fs::path> images;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec) && IsImageName(entry.path())) images.push_back(entry.path());
  }
  if (ec) return absl::NotFoundError(absl::StrFormat("FRAMES_DIR: cannot list '%s': %s", dir, ec.message()));
  if (images.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat("FRAMES_DIR: no .png, .jpg or .jpeg image in '%s'", dir));
  }
  std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return images;
}

// Frames without a fit hold the nearest earlier fitted frame's parameters (the first fitted
// frame's before it).
std::vector<FlameParams> HoldGaps(const std::vector<std::optional<FlameParams>>& fitted) {
  const auto first = std::find_if(fitted.begin(), fitted.end(), [](const auto& f) { return f.has_value(); });
  std::vector<FlameParams> frames;
  const FlameParams* held = &**first;
  for (const std::optional<FlameParams>& f : fitted) {
    if (f) held = &*f;
    frames.push_back(*held);
  }
  return frames;
}

absl::Status RunTrack(const TrackOptions& o) {
  ASSIGN_OR_RETURN(const std::vector<fs::path> images, FrameImages(o.frames_dir));
  absl::StatusOr<FaceModels> models = LoadFaceModels(o.face_models);
  if (!models.ok()) return absl::Status(models.status().code(), "--face-models: " + std::string(models.status().message()));
  absl::StatusOr<std::shared_ptr<const HeadModel>> head = LoadHeadModel(o.head_model);
  if (!head.ok()) return absl::Status(head.status().code(), "--head-model: " + std::string(head.status().message()));
  PhotoTracker tracker(*models, **head);
  std::vector<std::optional<FlameParams>> fitted;
  int skipped = 0;
  double rms_sum = 0;
  for (const fs::path& image : images) {
    const std::string name = image.filename().string();
    ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(image.string(), name));
    const absl::StatusOr<LandmarkFit> fit = tracker.Next({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, name);
    if (!fit.ok()) {
      if (fit.status().code() != absl::StatusCode::kInvalidArgument) return fit.status();
      PrintNotice(absl::StrFormat("gaia-client: WARNING: %s; the frame holds the previous one", fit.status().message()));
      fitted.emplace_back();
      ++skipped;
      continue;
    }
    fitted.push_back(tracker.ReplayFrame(*fit));
    rms_sum += fit->rms_inner_px;
  }
  if (skipped == static_cast<int>(images.size())) {
    return absl::InvalidArgumentError(absl::StrFormat("FRAMES_DIR: no face found in any of the %d images", skipped));
  }
  FlameTrack track;
  track.frames = HoldGaps(fitted);
  track.shape = tracker.shape();
  track.has_eyelids = true;
  RETURN_IF_ERROR(WriteNpzTrack(o.out_path, track));
  PrintNotice(absl::StrFormat("gaia-client: tracked %d images (%d without a usable face held the frame before), "
                              "landmark RMS %.2f px -> %s",
                              track.num_frames(), skipped, rms_sum / (track.num_frames() - skipped), o.out_path));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<CommandAction> PrepareTrack(const CommandLine& line) {
  RETURN_IF_ERROR(line.AllowOnly({"out", "face-models", "head-model"}));
  RETURN_IF_ERROR(line.ExpectPositionals(1, "one FRAMES_DIR"));
  TrackOptions o;
  o.frames_dir = line.positionals()[0];
  ASSIGN_OR_RETURN(o.out_path, line.Required("out"));
  if (!absl::EndsWithIgnoreCase(o.out_path, ".npz")) {
    return absl::InvalidArgumentError(absl::StrFormat("track: --out must be a .npz path, got '%s'", o.out_path));
  }
  o.face_models = line.String("face-models", kDefaultFaceModelsDir);
  o.head_model = line.String("head-model", "procedural");
  return [o]() { return RunTrack(o); };
}

}  // namespace gaia::client
