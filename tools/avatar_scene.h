// File: avatar_scene.h
//
// AvatarScene: the offline tools' avatar pipeline in one object — the avatar model (head model,
// rig at UV resolution T, generator: procedural, or neural from a weight file; see
// core/avatar/avatar_model.h), one thread pool for the avatar and the renderer, and the default
// framing (an orbit camera around the head, from the head's face anchors).
//
//   ASSIGN_OR_RETURN(auto scene, AvatarScene::Create("procedural", 256));
//   ASSIGN_OR_RETURN(auto neural, AvatarScene::Create("procedural", 256, "neural", "g.safetensors"));
//   ASSIGN_OR_RETURN(auto identity, scene->NewIdentity({.seed = 7}));
//   auto avatar = scene->NewAvatar(identity);
//   RgbImage image = scene->Render(avatar->Animate(frame), camera, Vec3f::Ones());
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/avatar/avatar.h"
#include "core/avatar/avatar_model.h"
#include "core/render/camera.h"
#include "core/render/renderer.h"
#include "core/util/parallel.h"
#include "tools/image_io.h"

namespace gaia {

class AvatarScene {
 public:
  // generator: "procedural" (no weights) or "neural" (weights: a GAIA neural safetensors file
  // whose resolution must equal uv_resolution); expression_approx: "none" or, neural only,
  // "lowrank:K[:N]" (low_rank_expression.h).
  static absl::StatusOr<std::unique_ptr<AvatarScene>> Create(const std::string& head_model, int uv_resolution,
                                                             const std::string& generator = "procedural",
                                                             const std::string& weights = "",
                                                             const std::string& expression_approx = "none");

  absl::StatusOr<std::shared_ptr<const Identity>> NewIdentity(const IdentitySpec& spec);
  std::unique_ptr<Avatar> NewAvatar(std::shared_ptr<const Identity> identity, SkinningOptions options = {});

  // Orbit around the head's centre at the default distance (radius_scale × the framing radius).
  OrbitParams DefaultOrbit(double yaw, double pitch, double radius_scale = 1.0) const;
  RgbImage Render(const GaussianCloud& cloud, const Camera& camera, const Vec3f& background);

  const AvatarModel& model() const { return *model_; }
  const AvatarRig& rig() const { return model_->rig(); }
  const Generator& generator() const { return model_->generator(); }

 private:
  AvatarScene() = default;
  std::unique_ptr<AvatarModel> model_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<Renderer> renderer_;  // on pool_
  RenderOutput output_;
};

}  // namespace gaia
