#include "tools/avatar_scene.h"

#include "core/util/status_macros.h"

namespace gaia {

absl::StatusOr<std::unique_ptr<AvatarScene>> AvatarScene::Create(const std::string& head_model, int uv_resolution,
                                                                 const std::string& generator,
                                                                 const std::string& weights,
                                                                 const std::string& expression_approx) {
  std::unique_ptr<AvatarScene> scene(new AvatarScene());
  ASSIGN_OR_RETURN(scene->model_, AvatarModel::Load({.head_model = head_model,
                                                     .uv_resolution = uv_resolution,
                                                     .generator = generator,
                                                     .weights = weights,
                                                     .expression_approx = expression_approx}));
  scene->pool_ = std::make_unique<ThreadPool>(0);
  scene->renderer_ = std::make_unique<Renderer>(scene->pool_.get());
  return scene;
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarScene::NewIdentity(const IdentitySpec& spec) {
  return model_->NewIdentity(spec, pool_.get());
}

std::unique_ptr<Avatar> AvatarScene::NewAvatar(std::shared_ptr<const Identity> identity, SkinningOptions options) {
  return model_->NewAvatar(std::move(identity), pool_.get(), options);
}

OrbitParams AvatarScene::DefaultOrbit(double yaw, double pitch, double radius_scale) const {
  return model_->DefaultOrbit(yaw, pitch, radius_scale);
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
