#include "tools/avatar_scene.h"

#include "core/head/head_model_source.h"
#include "core/util/status_macros.h"

namespace gaia {

absl::StatusOr<std::unique_ptr<AvatarScene>> AvatarScene::Create(const std::string& head_model,
                                                                 int uv_resolution) {
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(head_model));
  std::unique_ptr<AvatarScene> scene(new AvatarScene());
  ASSIGN_OR_RETURN(scene->rig_, BuildAvatarRig(std::move(head), uv_resolution, uv_resolution));
  scene->generator_ = std::make_unique<ProceduralGenerator>(scene->rig_);
  scene->pool_ = std::make_unique<ThreadPool>(0);
  scene->renderer_ = std::make_unique<Renderer>(0);
  return scene;
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarScene::NewIdentity(const IdentitySpec& spec) {
  return CreateIdentity(*rig_, *generator_, spec, pool_.get());
}

std::unique_ptr<Avatar> AvatarScene::NewAvatar(std::shared_ptr<const Identity> identity,
                                               SkinningOptions options) {
  return std::make_unique<Avatar>(rig_, std::move(identity), *generator_, pool_.get(), options);
}

OrbitParams AvatarScene::DefaultOrbit(double yaw, double pitch, double radius_scale) const {
  return FramingOrbit(generator_->anchors(), yaw, pitch, radius_scale);
}

RgbImage AvatarScene::Render(const GaussianCloud& cloud, const Camera& camera, const Vec3f& background) {
  RenderOptions options;
  options.background = background;
  renderer_->Render(cloud, camera, options, output_);
  RgbImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.rgb = output_.rgb;
  return image;
}

}  // namespace gaia
