// File: bench_avatar_model.h — the embedded default (procedural head and generator) at UV
// resolution T, assembled once per T and shared by the avatar and Gaussian-buffer benchmarks.
#pragma once

#include <map>
#include <memory>

#include "core/avatar/avatar_model.h"

namespace gaia {

inline const AvatarModel& BenchAvatarModel(int t) {
  static std::map<int, std::unique_ptr<AvatarModel>> models;
  std::unique_ptr<AvatarModel>& model = models[t];
  if (!model) {
    AvatarModelOptions options;
    options.uv_resolution = t;
    model = *AvatarModel::Load(options);
  }
  return *model;
}

}  // namespace gaia
