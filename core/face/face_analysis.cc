#include "core/face/face_analysis.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/face/face_input.h"
#include "core/face/ssd_postprocess.h"
#include "core/face/tfjs_weights.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr double kNmsIouThreshold = 0.5;
constexpr double kMaxBoxCoordinate = 1e7;  // pixels; far beyond a 4096² photo

// Sets the calling thread's OpenMP thread count for a scope and restores it after.
class ScopedOmpThreads {
 public:
  explicit ScopedOmpThreads(int threads) : previous_(omp_get_max_threads()), set_(threads > 0) {
    if (set_) omp_set_num_threads(threads);
  }
  ~ScopedOmpThreads() {
    if (set_) omp_set_num_threads(previous_);
  }

 private:
  int previous_;
  bool set_;
};

std::string ManifestName(const std::string& model) { return absl::StrCat(model, "-weights_manifest.json"); }

absl::Status CheckModelsDir(const std::string& dir) {
  const std::string expected = absl::StrCat("it should hold ", ManifestName(kFaceDetectorModel), ", ",
                                            ManifestName(kFaceLandmarkModel),
                                            " and their .bin shards; deploy/fetch-face-models.sh installs them");
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) {
    return absl::NotFoundError(absl::StrCat("face models: folder '", dir, "' does not exist (", expected, ")"));
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    return absl::InvalidArgumentError(absl::StrCat("face models: '", dir, "' is not a folder (", expected, ")"));
  }
  std::vector<std::string> missing;
  for (const char* model : {kFaceDetectorModel, kFaceLandmarkModel}) {
    if (!std::filesystem::is_regular_file(std::filesystem::path(dir) / ManifestName(model), ec)) {
      missing.push_back(ManifestName(model));
    }
  }
  if (!missing.empty()) {
    return absl::NotFoundError(absl::StrCat("face models: folder '", dir, "' has no ", absl::StrJoin(missing, " and "),
                                            " (", expected, ")"));
  }
  return absl::OkStatus();
}

absl::Status InFaceModels(const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat("face models: ", status.message()));
}

absl::Status CheckImage(const Rgb8Image& image) {
  if (image.width <= 0 || image.height <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("image: empty (", image.width, "×", image.height, " pixels)"));
  }
  if (image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return absl::InvalidArgumentError(absl::StrCat("image: ", image.rgb.size(), " bytes of RGB for ", image.width, "×",
                                                   image.height, " pixels (", 3ull * image.width * image.height,
                                                   " expected)"));
  }
  return absl::OkStatus();
}

absl::Status CheckOptions(const DetectOptions& options) {
  if (!(options.min_confidence > 0 && options.min_confidence < 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("detect options: min_confidence ", options.min_confidence, " is not in (0, 1)"));
  }
  if (options.max_results < 1) {
    return absl::InvalidArgumentError(absl::StrCat("detect options: max_results ", options.max_results, " is below 1"));
  }
  return absl::OkStatus();
}

// face-api's locateFaces: a relative box of the padded 512² input → image pixels. False when the
// box lies wholly outside the image (face-api's Rect would throw on its negative size) or is not
// finite (a side that rounds to 0 of 512, e.g. 2000×1: face-api divides by it).
bool ToImageBox(const float* relative, const Rgb8Image& image, FaceBox& box) {
  const double scale = static_cast<double>(SsdMobilenetV1::kInputSize) / std::max(image.width, image.height);
  const double pad_x = SsdMobilenetV1::kInputSize / std::round(image.width * scale);
  const double pad_y = SsdMobilenetV1::kInputSize / std::round(image.height * scale);
  const double top = std::max(0.0, static_cast<double>(relative[0])) * pad_y;
  const double left = std::max(0.0, static_cast<double>(relative[1])) * pad_x;
  const double bottom = std::min(1.0, static_cast<double>(relative[2])) * pad_y;
  const double right = std::min(1.0, static_cast<double>(relative[3])) * pad_x;
  if (!(right >= left && bottom >= top) || !std::isfinite(right) || !std::isfinite(bottom)) return false;
  box = {left * image.width, top * image.height, (right - left) * image.width, (bottom - top) * image.height};
  return true;
}

absl::StatusOr<PixelRect> FaceCrop(const Rgb8Image& image, const FaceBox& box) {
  for (const double v : {box.x, box.y, box.width, box.height}) {
    if (!std::isfinite(v) || std::abs(v) > kMaxBoxCoordinate) {
      return absl::InvalidArgumentError(absl::StrCat("face box (", box.x, ", ", box.y, ", ", box.width, "×",
                                                     box.height, "): coordinates must be finite and within ±",
                                                     kMaxBoxCoordinate, " pixels"));
    }
  }
  const PixelRect rect = ClipAtImageBorders(box, image.width, image.height);
  if (rect.width <= 0 || rect.height <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("face box (", box.x, ", ", box.y, ", ", box.width, "×",
                                                   box.height, ") leaves no whole pixel inside the ", image.width,
                                                   "×", image.height, " image"));
  }
  return rect;
}

// FaceLandmark68NetBase.postProcess, then withFaceLandmarks' shift by the box corner.
Landmarks68 ToImagePoints(const std::vector<float>& xy, const PixelRect& crop, const FaceBox& box) {
  const double scale = static_cast<double>(FaceLandmark68Net::kInputSize) / std::max(crop.width, crop.height);
  const double width = crop.width * scale, height = crop.height * scale;
  const float pad_x = static_cast<float>(width < height ? std::abs(width - height) / 2 : 0.0);
  const float pad_y = static_cast<float>(height < width ? std::abs(width - height) / 2 : 0.0);
  const float size = static_cast<float>(FaceLandmark68Net::kInputSize);
  Landmarks68 points;
  for (int i = 0; i < FaceLandmark68Net::kNumPoints; ++i) {
    const float rel_x = (xy[2 * i] * size - pad_x) / static_cast<float>(width);
    const float rel_y = (xy[2 * i + 1] * size - pad_y) / static_cast<float>(height);
    points[i] = Vec2d(rel_x * static_cast<double>(crop.width) + box.x, rel_y * static_cast<double>(crop.height) + box.y);
  }
  return points;
}

Landmarks68 RunLandmarks(const FaceModels& models, const Rgb8Image& image, const PixelRect& crop, const FaceBox& box,
                         NetPath path) {
  FeatureMap x = ToBatchTensor(image, crop, FaceLandmark68Net::kInputSize, /*centered=*/true);
  NormaliseLandmarkInput(x);
  return ToImagePoints(models.landmark_net().Run(x, path), crop, box);
}

template <typename Face>
const Face* Largest(std::span<const Face> faces, const FaceBox& (*box_of)(const Face&)) {
  const Face* best = nullptr;
  for (const Face& f : faces) {
    if (best == nullptr || box_of(f).area() > box_of(*best).area()) best = &f;
  }
  return best;
}

}  // namespace

absl::StatusOr<FaceModels> LoadFaceModels(const std::string& dir, const FaceModelOptions& options) {
  if (options.threads < 0) {
    return absl::InvalidArgumentError(absl::StrCat("face models: threads ", options.threads, " is negative"));
  }
  RETURN_IF_ERROR(CheckModelsDir(dir));
  const ScopedOmpThreads threads(options.threads);  // oneDNN fixes it per primitive, here
  FaceModels models;
  models.dir_ = dir;
  models.threads_ = omp_get_max_threads();
  absl::StatusOr<TfjsWeights> detector = LoadTfjsWeights(dir, kFaceDetectorModel);
  RETURN_IF_ERROR(InFaceModels(detector.status()));
  absl::StatusOr<SsdMobilenetV1> ssd = SsdMobilenetV1::Load(*detector);
  RETURN_IF_ERROR(InFaceModels(ssd.status()));
  models.detector_ = *std::move(ssd);
  absl::StatusOr<TfjsWeights> landmarks = LoadTfjsWeights(dir, kFaceLandmarkModel);
  RETURN_IF_ERROR(InFaceModels(landmarks.status()));
  absl::StatusOr<FaceLandmark68Net> net = FaceLandmark68Net::Load(*landmarks);
  RETURN_IF_ERROR(InFaceModels(net.status()));
  models.landmark_net_ = *std::move(net);
  return models;
}

absl::StatusOr<std::vector<FaceDetection>> DetectFaces(const FaceModels& models, const Rgb8Image& image,
                                                       const DetectOptions& options, const FaceRunOptions& run) {
  RETURN_IF_ERROR(CheckImage(image));
  RETURN_IF_ERROR(CheckOptions(options));
  FeatureMap x = ToBatchTensor(image, {0, 0, image.width, image.height}, SsdMobilenetV1::kInputSize, false);
  NormaliseSsdInput(x);
  const SsdOutputs out = models.detector().Run(x, run.path);
  const std::vector<float> boxes = DecodeSsdBoxes(out.box_encodings, models.detector().anchors());
  const std::vector<float> scores = SsdScores(out.class_logits);
  std::vector<FaceDetection> faces;
  for (const int i : NonMaxSuppression(boxes, scores, options.max_results, kNmsIouThreshold, options.min_confidence)) {
    FaceDetection face{scores[i], {}};
    if (ToImageBox(&boxes[4 * static_cast<size_t>(i)], image, face.box)) faces.push_back(face);
  }
  return faces;
}

absl::StatusOr<Landmarks68> DetectLandmarks68(const FaceModels& models, const Rgb8Image& image, const FaceBox& box,
                                              const FaceRunOptions& run) {
  RETURN_IF_ERROR(CheckImage(image));
  ASSIGN_OR_RETURN(const PixelRect crop, FaceCrop(image, box));
  return RunLandmarks(models, image, crop, box, run.path);
}

absl::StatusOr<std::vector<FaceAnalysis>> AnalyzeFace(const FaceModels& models, const Rgb8Image& image,
                                                      const DetectOptions& options, const FaceRunOptions& run) {
  ASSIGN_OR_RETURN(const std::vector<FaceDetection> detections, DetectFaces(models, image, options, run));
  std::vector<FaceAnalysis> faces;
  for (const FaceDetection& detection : detections) {
    const absl::StatusOr<PixelRect> crop = FaceCrop(image, detection.box);
    if (!crop.ok()) continue;  // extractFaceTensors drops boxes with no whole pixel
    faces.push_back({detection, RunLandmarks(models, image, *crop, detection.box, run.path)});
  }
  return faces;
}

const FaceDetection* LargestFace(std::span<const FaceDetection> faces) {
  return Largest<FaceDetection>(faces, [](const FaceDetection& f) -> const FaceBox& { return f.box; });
}

const FaceAnalysis* LargestFace(std::span<const FaceAnalysis> faces) {
  return Largest<FaceAnalysis>(faces, [](const FaceAnalysis& f) -> const FaceBox& { return f.detection.box; });
}

}  // namespace gaia
