#include "core/avatar/avatar_model.h"

#include "absl/strings/str_format.h"
#include "core/generator/neural/low_rank_expression.h"
#include "core/head/head_model_source.h"
#include "core/io/file_bytes.h"
#include "core/io/safetensors.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

absl::Status ValidateGeneratorFlags(const AvatarModelOptions& o) {
  if (o.generator != "procedural" && o.generator != "neural") {
    return absl::InvalidArgumentError("--generator: '" + o.generator + "', must be procedural or neural");
  }
  if ((o.generator == "neural") != !o.weights.empty()) {
    return absl::InvalidArgumentError(o.generator == "neural" ? "--weights: the neural generator needs a weight file"
                                                              : "--weights: the procedural generator takes no weights");
  }
  if (o.generator != "neural" && o.expression_approx != "none") {
    return absl::InvalidArgumentError("--expression-approx: '" + o.expression_approx + "' needs --generator neural");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<NeuralGenerator>> LoadNeural(const AvatarModelOptions& o, std::string_view bytes,
                                                            const HeadModel& head) {
  auto st = ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  if (!st.ok()) return WithPath(st.status(), o.weights);
  auto neural = NeuralGenerator::Load(
      *st, {.n_shape = head.n_shape, .backend = nullptr, .uv_displacement = nullptr, .head = &head});
  if (!neural.ok()) return WithPath(neural.status(), o.weights);
  if ((*neural)->resolution() != o.uv_resolution) {
    return absl::InvalidArgumentError(absl::StrFormat("--uv-resolution: %d, but the weights write %d² maps",
                                                      o.uv_resolution, (*neural)->resolution()));
  }
  return neural;
}

}  // namespace

absl::StatusOr<std::unique_ptr<AvatarModel>> AvatarModel::Load(const AvatarModelOptions& options) {
  RETURN_IF_ERROR(ValidateGeneratorFlags(options));
  if (options.generator != "neural") return Load(options, {});
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(options.weights, "--weights"));
  return Load(options, bytes);
}

absl::StatusOr<std::unique_ptr<AvatarModel>> AvatarModel::Load(const AvatarModelOptions& options,
                                                               std::string_view weight_bytes) {
  RETURN_IF_ERROR(ValidateGeneratorFlags(options));
  std::unique_ptr<AvatarModel> model(new AvatarModel());
  model->options_ = options;
  ASSIGN_OR_RETURN(std::shared_ptr<const HeadModel> head, LoadHeadModel(options.head_model));
  if (options.generator == "neural") {
    ASSIGN_OR_RETURN(model->neural_, LoadNeural(options, weight_bytes, *head));
    model->generator_ = model->neural_.get();
    const int expr_dim = model->neural_->expr_dim();
    ASSIGN_OR_RETURN(auto approx, ParseExpressionApprox(options.expression_approx, expr_dim + 5));
    if (approx) {
      model->approx_ = std::make_unique<LowRankExpressionGenerator>(*model->neural_, expr_dim, *approx);
      model->generator_ = model->approx_.get();
    }
  }
  model->anchors_ = ComputeFaceAnchors(*head);
  ASSIGN_OR_RETURN(model->rig_, BuildAvatarRig(std::move(head), options.uv_resolution, options.uv_resolution));
  if (options.generator == "procedural") {
    model->procedural_ = std::make_unique<ProceduralGenerator>(model->rig_);
    model->generator_ = model->procedural_.get();
  }
  return model;
}

OrbitParams AvatarModel::DefaultOrbit(double yaw, double pitch, double radius_scale) const {
  return FramingOrbit(anchors_, yaw, pitch, radius_scale);
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarModel::NewIdentity(const IdentitySpec& spec,
                                                                        ThreadPool* pool) const {
  return CreateIdentity(*rig_, *generator_, spec, pool);
}

std::unique_ptr<Avatar> AvatarModel::NewAvatar(std::shared_ptr<const Identity> identity, ThreadPool* pool,
                                               SkinningOptions options) const {
  return std::make_unique<Avatar>(rig_, std::move(identity), *generator_, pool, options);
}

}  // namespace gaia
