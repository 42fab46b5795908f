// File: face_analysis.h
//
// Face detection and 68 landmarks in C++, running face-api's trained nets (npm
// @vladmandic/face-api 1.7.15, MIT) from their tfjs weight files, the way face-api runs them in
// tfjs (docs/face-models.md):
//   DetectFaces       detectAllFaces(image, SsdMobilenetv1Options): the image padded to a
//                     square (zeros right/below), resized to 512², normalised, SSD MobileNet v1,
//                     boxes decoded and suppressed, mapped back to image pixels.
//   DetectLandmarks68 faceLandmark68Net on the face region extractFaceTensors slices for `box`
//                     (clipped to the image, floored), padded to a centred square, resized to
//                     112², normalised; the 68 points mapped back to image pixels as face-api's
//                     withFaceLandmarks reports them: relative position × the floored crop's
//                     size + the box's unfloored corner (face-api's own quirk: the points sit up
//                     to 1 px right/below of the crop's content when the box corner is fractional).
//   AnalyzeFace       both, as detectAllFaces(...).withFaceLandmarks(): every detected face,
//                     best score first, with its landmarks.
// Boxes and points are continuous image coordinates in pixels, x right and y down from the
// image's top-left corner, as face-api reports them; points in iBUG-68 order (docs/face-models.md). Weights come from `dir` (kDefaultFaceModelsDir unless told otherwise);
// both nets run on NetPath::kFast (oneDNN, weights prepared at load) or NetPath::kReference
// (plain loops). The fast path's thread count is fixed at load (FaceModelOptions::threads; oneDNN
// sets it when it creates its primitives). FaceModels is immutable after load: the functions may
// be called from any number of threads at once.
//
//   ASSIGN_OR_RETURN(FaceModels models, LoadFaceModels(kDefaultFaceModelsDir));
//   ASSIGN_OR_RETURN(Rgb8Image photo, DecodeImage(bytes));
//   ASSIGN_OR_RETURN(std::vector<FaceAnalysis> faces, AnalyzeFace(models, photo));
//   const FaceAnalysis* face = LargestFace(faces);   // null when none
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/face/face_box.h"
#include "core/face/face_landmark_68_net.h"
#include "core/face/ssd_mobilenet_v1.h"
#include "core/io/image_decode.h"
#include "core/util/math.h"

namespace gaia {

// Where deploy/fetch-face-models.sh installs the weights; the default of the server's
// `--face-models DIR`.
inline constexpr char kDefaultFaceModelsDir[] = "/usr/local/share/gaia/face-models";
inline constexpr char kFaceDetectorModel[] = "ssd_mobilenetv1_model";
inline constexpr char kFaceLandmarkModel[] = "face_landmark_68_model";

struct FaceDetection {
  double score = 0;  // 0..1
  FaceBox box;       // image pixels
};

using Landmarks68 = std::array<Vec2d, FaceLandmark68Net::kNumPoints>;  // image pixels, iBUG-68 order

struct FaceAnalysis {
  FaceDetection detection;
  Landmarks68 landmarks;
};

// face-api's SsdMobilenetv1Options.
struct DetectOptions {
  double min_confidence = 0.5;  // a face needs score > min_confidence; in (0, 1)
  int max_results = 100;        // ≥ 1
};

struct FaceRunOptions {
  NetPath path = NetPath::kFast;
};

struct FaceModelOptions {
  // OpenMP threads each fast-path convolution runs on; 0: the loading thread's OpenMP count
  // (OMP_NUM_THREADS, else all cores).
  int threads = 0;
};

class FaceModels {
 public:
  const std::string& dir() const { return dir_; }
  int threads() const { return threads_; }  // of the fast path
  const SsdMobilenetV1& detector() const { return detector_; }
  const FaceLandmark68Net& landmark_net() const { return landmark_net_; }

 private:
  friend absl::StatusOr<FaceModels> LoadFaceModels(const std::string& dir, const FaceModelOptions& options);
  std::string dir_;
  int threads_ = 1;
  SsdMobilenetV1 detector_;
  FaceLandmark68Net landmark_net_;
};

// Loads kFaceDetectorModel and kFaceLandmarkModel from `dir`. A missing or unreadable folder or
// file is NOT_FOUND / INVALID_ARGUMENT naming the folder and what is missing; wrong contents
// name the file and the tensor; threads < 0 is INVALID_ARGUMENT.
absl::StatusOr<FaceModels> LoadFaceModels(const std::string& dir, const FaceModelOptions& options = {});

// INVALID_ARGUMENT for an empty or inconsistent image or options out of range.
absl::StatusOr<std::vector<FaceDetection>> DetectFaces(const FaceModels& models, const Rgb8Image& image,
                                                       const DetectOptions& options = {},
                                                       const FaceRunOptions& run = {});

// INVALID_ARGUMENT for a box that is not finite or leaves no pixel inside the image.
absl::StatusOr<Landmarks68> DetectLandmarks68(const FaceModels& models, const Rgb8Image& image, const FaceBox& box,
                                              const FaceRunOptions& run = {});

absl::StatusOr<std::vector<FaceAnalysis>> AnalyzeFace(const FaceModels& models, const Rgb8Image& image,
                                                      const DetectOptions& options = {},
                                                      const FaceRunOptions& run = {});

// The face with the largest box area (the first of equals); null when there is none.
const FaceDetection* LargestFace(std::span<const FaceDetection> faces);
const FaceAnalysis* LargestFace(std::span<const FaceAnalysis> faces);

}  // namespace gaia
