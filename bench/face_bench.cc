// Benchmarks of core/face on the astronaut (skimage, 512², one face) with face-api's nets from
// kDefaultFaceModelsDir:
//
//   BM_FaceDetect/T            DetectFaces: pad/resize/normalise + SSD MobileNet v1 + decode + NMS
//   BM_FaceLandmarks68/T       DetectLandmarks68 on the detected box: crop + 112² + dense blocks + fc
//   BM_FaceAnalyze/T           AnalyzeFace: both (detectAllFaces(...).withFaceLandmarks())
//   BM_FaceAnalyzeReference    AnalyzeFace on the plain reference path (one thread), for scale
//   BM_PhotoDecode             DecodeImage of astronaut.png (the 512² PNG's bytes → RGB8)
//   BM_FaceModelsLoad          LoadFaceModels: parse + dequantize both nets, build the oneDNN
//                              primitives (once per server, not per photo)
//
// T = OpenMP threads of the fast path (FaceModelOptions::threads: oneDNN fixes them when the
// models load). Times are wall-clock (UseRealTime): oneDNN's threads are not the benchmark's, so
// the CPU column is the calling thread's only. Counters: faces found.
#include <span>
#include <string>

#include "benchmark/benchmark.h"
#include "core/face/face_analysis.h"
#include "core/io/file_bytes.h"

namespace gaia {
namespace {

const std::string& AstronautPng() {
  static const std::string* bytes =
      new std::string(ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", "bench").value());
  return *bytes;
}

std::span<const uint8_t> Bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

const Rgb8Image& Astronaut() {
  static const Rgb8Image* image = new Rgb8Image(DecodeImage(Bytes(AstronautPng())).value());
  return *image;
}

// The models with a fast path on `threads` OpenMP threads (1 or 2).
const FaceModels& Models(int threads) {
  static const FaceModels* models[2] = {
      new FaceModels(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value()),
      new FaceModels(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 2}).value())};
  return *models[threads - 1];
}

// Loads the models and runs both nets once outside the timed loop (oneDNN's first execution).
void WarmUp(const FaceModels& models, const FaceRunOptions& run = {}) {
  benchmark::DoNotOptimize(AnalyzeFace(models, Astronaut(), {}, run).value());
}

void BM_FaceDetect(benchmark::State& state) {
  const FaceModels& models = Models(static_cast<int>(state.range(0)));
  WarmUp(models);
  size_t faces = 0;
  for (auto _ : state) faces = DetectFaces(models, Astronaut()).value().size();
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_FaceDetect)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FaceLandmarks68(benchmark::State& state) {
  const FaceModels& models = Models(static_cast<int>(state.range(0)));
  WarmUp(models);
  const FaceBox box = DetectFaces(models, Astronaut()).value().at(0).box;
  for (auto _ : state) benchmark::DoNotOptimize(DetectLandmarks68(models, Astronaut(), box).value());
}
BENCHMARK(BM_FaceLandmarks68)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FaceAnalyze(benchmark::State& state) {
  const FaceModels& models = Models(static_cast<int>(state.range(0)));
  WarmUp(models);
  size_t faces = 0;
  for (auto _ : state) faces = AnalyzeFace(models, Astronaut()).value().size();
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_FaceAnalyze)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FaceAnalyzeReference(benchmark::State& state) {
  const FaceRunOptions reference{.path = NetPath::kReference};
  WarmUp(Models(1), reference);
  size_t faces = 0;
  for (auto _ : state) faces = AnalyzeFace(Models(1), Astronaut(), {}, reference).value().size();
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_FaceAnalyzeReference)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PhotoDecode(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(DecodeImage(Bytes(AstronautPng())).value());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * AstronautPng().size()));
}
BENCHMARK(BM_PhotoDecode)->Unit(benchmark::kMillisecond);

void BM_FaceModelsLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value());
}
BENCHMARK(BM_FaceModelsLoad)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gaia
