// File: avatar_runtime.h
//
// AvatarRuntime: what every RPC shares — the avatar model (head model, rig, generator, face
// anchors: core/avatar/avatar_model.h), the model fingerprint, the identity registry and cache,
// the executor — and the core-facing operations the handlers need (identity lookup with
// transparent regeneration, avatars, image provenance).
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/avatar/avatar.h"
#include "core/avatar/avatar_model.h"
#include "core/encode/image_encoder.h"
#include "core/face/face_analysis.h"
#include "core/head/face_anchors.h"
#include "gaia/v1/avatar.pb.h"
#include "server/executor.h"
#include "server/identity_cache.h"
#include "server/identity_registry.h"
#include "server/metrics.h"
#include "server/proto_convert.h"
#include "server/server_options.h"

namespace gaia {

// 2: issue 16 (drawn shape, new head); 3: wider draws, facial hair, Fitzpatrick skin, open smile;
// 4: a photo identity's hair colour read just above its hairline (MeasurePhotoAppearance), and
// hair over its forehead where the photo shows some (WithPhotoAppearance); 5: skin's white
// specular sheen, teeth that no longer show through the chin, lips that no drawn shape crosses
// or parts, eyeballs that no drawn shape pushes through the shut lids; 6: shut lids that cover
// the eye (the folded lid skin sized for the shut lid, turned and relit as it closes); 7: hair
// strands that run away from the crown, band-limited to the texel spacing (no rings round it).
inline constexpr int kProceduralGeneratorVersion = 7;
inline constexpr int kNeuralGeneratorVersion = 1;

class AvatarRuntime {
 public:
  static absl::StatusOr<std::unique_ptr<AvatarRuntime>> Create(const ServerOptions& options);

  const ServerOptions& options() const { return options_; }
  const ServerLimits& limits() const { return limits_; }
  const std::string& fingerprint() const { return fingerprint_; }
  const AvatarModel& model() const { return *model_; }
  const AvatarRig& rig() const { return model_->rig(); }
  const FaceAnchors& anchors() const { return model_->anchors(); }
  IdentityRegistry& registry() { return *registry_; }
  IdentityCache& cache() { return *cache_; }
  Executor& executor() { return *executor_; }
  ServerMetrics& metrics() { return *metrics_; }

  // Executor thread only. NOT_FOUND for an unregistered id; a cache miss regenerates.
  absl::StatusOr<std::shared_ptr<const Identity>> IdentityFor(const std::string& id);
  // Executor thread only. The identity of `spec` (cached under `id`): the generator's, or for a
  // photo spec CreatePhotoIdentity's (core/photo) — INVALID_ARGUMENT "spec.photo: <reason>" for a
  // photo without a usable face, FAILED_PRECONDITION naming --face-models when none are loaded.
  absl::StatusOr<std::shared_ptr<const Identity>> Generate(const std::string& id, const ServerIdentitySpec& spec);
  // Every output, image or Gaussian, rotates SH band 1 with the head (SkinningOptions::rotate_sh),
  // so a client rendering the buffers sees the server's image (docs/gaussian-buffers.md).
  std::unique_ptr<Avatar> NewAvatar(std::shared_ptr<const Identity> identity);
  ImageEncoding Encoding(const std::string& identity_id, const OutputSpec& output) const;

  void FillIdentity(const std::string& id, const ServerIdentitySpec& spec, v1::Identity* out) const;
  void FillModelInfo(v1::ModelInfo* out) const;

 private:
  AvatarRuntime() = default;

  ServerOptions options_;
  ServerLimits limits_;
  std::string fingerprint_;
  std::unique_ptr<AvatarModel> model_;
  std::unique_ptr<IdentityRegistry> registry_;
  std::unique_ptr<IdentityCache> cache_;
  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<Executor> executor_;
  std::unique_ptr<FaceModels> face_models_;  // null when --face-models did not load
  absl::Status face_models_status_;
};

}  // namespace gaia
