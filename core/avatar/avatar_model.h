// File: avatar_model.h
//
// AvatarModel: the one assembly of everything identities and avatars are made from, as the
// `--head-model`, `--uv-resolution`, `--generator`, `--weights` and `--expression-approx` flags
// of gaia-server and gaia-tool name it — the head model, its rig at UV resolution T, the
// generator (the procedural one; or neural weights, optionally behind the low-rank expression
// approximation) and the head's face anchors for the default camera framing. Immutable once
// loaded; identities and avatars borrow a thread pool from the caller.
//
//   ASSIGN_OR_RETURN(auto model, AvatarModel::Load({.head_model = "procedural", .uv_resolution = 256}));
//   ASSIGN_OR_RETURN(auto identity, model->NewIdentity({.seed = 7}, &pool));
//   std::unique_ptr<Avatar> avatar = model->NewAvatar(identity, &pool);
//   const Camera camera = OrbitCamera(model->DefaultOrbit(/*yaw=*/0.3, /*pitch=*/0), 512, 512);
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/avatar/avatar.h"
#include "core/avatar/identity.h"
#include "core/avatar/skinning_options.h"
#include "core/generator/generator.h"
#include "core/generator/neural/neural_generator.h"
#include "core/generator/procedural_generator.h"
#include "core/head/face_anchors.h"
#include "core/render/camera.h"
#include "core/uv/avatar_rig.h"
#include "core/util/parallel.h"

namespace gaia {

struct AvatarModelOptions {
  std::string head_model = "procedural";   // "procedural" or a converted FLAME npz
  int uv_resolution = 256;                 // T of the maps and of the Gaussians' sample grid
  std::string generator = "procedural";    // "procedural" (no weights) or "neural"
  std::string weights;                     // neural: a GAIA safetensors file writing T² maps
  std::string expression_approx = "none";  // neural only: "none" or "lowrank:K[:N]"
};

class AvatarModel {
 public:
  // INVALID_ARGUMENT naming the flag for a bad combination (a generator other than procedural or
  // neural, weights missing or superfluous, weights of another T, an approximation without
  // neural weights); the head model's and the weight file's own errors, with the path.
  static absl::StatusOr<std::unique_ptr<AvatarModel>> Load(const AvatarModelOptions& options);
  // The same with the neural weight file already read into `weight_bytes` (the server hashes
  // them for its identity ids); ignored for the procedural generator.
  static absl::StatusOr<std::unique_ptr<AvatarModel>> Load(const AvatarModelOptions& options,
                                                           std::string_view weight_bytes);

  const AvatarModelOptions& options() const { return options_; }
  const HeadModel& head() const { return *rig_->head; }
  const AvatarRig& rig() const { return *rig_; }
  // The generator identities come from (the approximation when one wraps the neural generator).
  const Generator& generator() const { return *generator_; }
  bool neural() const { return neural_ != nullptr; }
  int z_dim() const { return neural_ ? neural_->z_dim() : kProceduralZDim; }
  const FaceAnchors& anchors() const { return anchors_; }

  // Orbit around the head's centre at the default distance (radius_scale × the framing radius).
  OrbitParams DefaultOrbit(double yaw, double pitch, double radius_scale = 1.0) const;

  // The identity branch plus the lift of Ā (CreateIdentity); `pool` may be null.
  absl::StatusOr<std::shared_ptr<const Identity>> NewIdentity(const IdentitySpec& spec, ThreadPool* pool) const;
  std::unique_ptr<Avatar> NewAvatar(std::shared_ptr<const Identity> identity, ThreadPool* pool,
                                    SkinningOptions options = {}) const;

 private:
  AvatarModel() = default;

  AvatarModelOptions options_;
  std::shared_ptr<const AvatarRig> rig_;
  FaceAnchors anchors_;
  std::unique_ptr<ProceduralGenerator> procedural_;  // --generator procedural
  std::unique_ptr<NeuralGenerator> neural_;          // --generator neural
  std::unique_ptr<Generator> approx_;                // wraps neural_ for --expression-approx lowrank:K
  const Generator* generator_ = nullptr;
};

}  // namespace gaia
