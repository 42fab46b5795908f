#include "tools/avatar_scene.h"

#include "absl/strings/str_format.h"
#include "core/generator/neural/low_rank_expression.h"
#include "core/generator/neural/neural_generator.h"
#include "core/head/head_model_source.h"
#include "core/util/status_macros.h"

namespace gaia {

absl::StatusOr<std::unique_ptr<AvatarScene>> AvatarScene::Create(const std::string& head_model, int uv_resolution,
                                                                 const std::string& generator,
                                                                 const std::string& weights,
                                                                 const std::string& expression_approx) {
  if (generator != "procedural" && generator != "neural") {
    return absl::InvalidArgumentError("--generator: '" + generator + "', must be procedural or neural");
  }
  if ((generator == "neural") != !weights.empty()) {
    return absl::InvalidArgumentError(generator == "neural" ? "--weights: the neural generator needs a weight file"
                                                            : "--weights: the procedural generator takes no weights");
  }
  ASSIGN_OR_RETURN(auto head, LoadHeadModel(head_model));
  std::unique_ptr<AvatarScene> scene(new AvatarScene());
  if (generator == "neural") {
    ASSIGN_OR_RETURN(scene->neural_, LoadNeuralGenerator(weights, {.n_shape = head->n_shape,
                                                                   .backend = nullptr,
                                                                   .uv_displacement = nullptr,
                                                                   .head = head.get()}));
    if (scene->neural_->resolution() != uv_resolution) {
      return absl::InvalidArgumentError(absl::StrFormat("--uv-resolution: %d, but the weights write %d² maps",
                                                        uv_resolution, scene->neural_->resolution()));
    }
    ASSIGN_OR_RETURN(auto approx, ParseExpressionApprox(expression_approx, scene->neural_->expr_dim() + 5));
    if (approx) scene->approx_ = std::make_unique<LowRankExpressionGenerator>(*scene->neural_, scene->neural_->expr_dim(), *approx);
  } else if (expression_approx != "none") {
    return absl::InvalidArgumentError("--expression-approx: '" + expression_approx + "' needs --generator neural");
  }
  ASSIGN_OR_RETURN(scene->rig_, BuildAvatarRig(std::move(head), uv_resolution, uv_resolution));
  scene->generator_ = std::make_unique<ProceduralGenerator>(scene->rig_);
  scene->pool_ = std::make_unique<ThreadPool>(0);
  scene->renderer_ = std::make_unique<Renderer>(0);
  return scene;
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarScene::NewIdentity(const IdentitySpec& spec) {
  return CreateIdentity(*rig_, generator(), spec, pool_.get());
}

std::unique_ptr<Avatar> AvatarScene::NewAvatar(std::shared_ptr<const Identity> identity,
                                               SkinningOptions options) {
  return std::make_unique<Avatar>(rig_, std::move(identity), generator(), pool_.get(), options);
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
