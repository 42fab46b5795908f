// Benchmarks of the photo → identity path (core/photo) on the skimage astronaut (512², one face),
// procedural head and generator at T = 256, face-api's nets from kDefaultFaceModelsDir:
//
//   BM_PhotoFit/T        FitPhoto: decode + detection + 68 landmarks + the landmark fit
//   BM_LandmarkFit       FitLandmarks alone (Ceres, two stages)
//   BM_PhotoTexture      ApplyPhotoTexture on a generated identity's maps
//   BM_PhotoIdentity/T   CreatePhotoIdentity: all of it plus the identity branch and the lift —
//                        issue 17's "photo → identity ready" (target ≤ 1 s at 512² on 2 cores)
//
// T = the face nets' OpenMP threads and the ThreadPool's threads (1 or 2). Wall-clock times.
#include <memory>
#include <span>
#include <string>

#include "benchmark/benchmark.h"
#include "core/uv/avatar_rig.h"
#include "core/generator/procedural_generator.h"
#include "core/head/procedural_head.h"
#include "core/io/file_bytes.h"
#include "core/photo/photo_identity.h"
#include "core/util/parallel.h"

namespace gaia {
namespace {

std::span<const uint8_t> Astronaut() {
  static const std::string* bytes =
      new std::string(ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", "bench").value());
  return {reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size()};
}

const FaceModels& Models(int threads) {
  static const FaceModels* models[2] = {
      new FaceModels(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 1}).value()),
      new FaceModels(LoadFaceModels(kDefaultFaceModelsDir, {.threads = 2}).value())};
  return *models[threads - 1];
}

struct Pipeline {
  std::shared_ptr<const AvatarRig> rig;
  std::unique_ptr<ProceduralGenerator> generator;
};

const Pipeline& Procedural() {
  static const Pipeline* p = [] {
    auto* out = new Pipeline;
    out->rig = BuildAvatarRig(std::make_shared<HeadModel>(ProceduralHead()), 256, 256).value();
    out->generator = std::make_unique<ProceduralGenerator>(out->rig);
    return out;
  }();
  return *p;
}

void BM_PhotoFit(benchmark::State& state) {
  const FaceModels& models = Models(static_cast<int>(state.range(0)));
  benchmark::DoNotOptimize(FitPhoto(models, ProceduralHead(), Astronaut()).value());
  for (auto _ : state) benchmark::DoNotOptimize(FitPhoto(models, ProceduralHead(), Astronaut()).value());
}
BENCHMARK(BM_PhotoFit)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LandmarkFit(benchmark::State& state) {
  const PhotoFit fit = FitPhoto(Models(1), ProceduralHead(), Astronaut()).value();
  for (auto _ : state) {
    benchmark::DoNotOptimize(FitLandmarks(ProceduralHead(), fit.face.landmarks, fit.image.width, fit.image.height).value());
  }
}
BENCHMARK(BM_LandmarkFit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PhotoTexture(benchmark::State& state) {
  const Pipeline& p = Procedural();
  const PhotoFit fit = FitPhoto(Models(1), ProceduralHead(), Astronaut()).value();
  const GeneratedIdentity identity = p.generator->GenerateIdentity({.seed = 1}, nullptr).value();
  for (auto _ : state) {
    AttributeMaps maps = identity.maps;
    benchmark::DoNotOptimize(ApplyPhotoTexture(*p.rig, p.generator->activation(), fit.image, fit.fit, maps).value());
  }
}
BENCHMARK(BM_PhotoTexture)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PhotoIdentity(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Pipeline& p = Procedural();
  ThreadPool pool(threads);
  const FaceModels& models = Models(threads);
  for (auto _ : state) {
    benchmark::DoNotOptimize(CreatePhotoIdentity(*p.rig, *p.generator, models, Astronaut(), {}, &pool).value());
  }
}
BENCHMARK(BM_PhotoIdentity)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gaia
