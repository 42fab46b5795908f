#include "server/avatar_runtime.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/io/file_bytes.h"
#include "core/photo/photo_identity.h"
#include "core/util/status_macros.h"
#include "server/identity_id.h"

namespace gaia {

absl::StatusOr<std::unique_ptr<AvatarRuntime>> AvatarRuntime::Create(const ServerOptions& options) {
  const AvatarModelOptions model_options{.head_model = options.head_model,
                                         .uv_resolution = options.uv_resolution,
                                         .generator = options.generator,
                                         .weights = options.weights,
                                         .expression_approx = options.expression_approx};
  // The fingerprint hashes the weight file, so different weights never share identity ids.
  std::string weight_bytes;
  if (options.generator == "neural" && !options.weights.empty()) {
    ASSIGN_OR_RETURN(weight_bytes, ReadFileBytes(options.weights, "--weights"));
  }
  std::unique_ptr<AvatarRuntime> rt(new AvatarRuntime());
  rt->options_ = options;
  ASSIGN_OR_RETURN(rt->model_, AvatarModel::Load(model_options, weight_bytes));
  const HeadModel& head = rt->model_->head();
  rt->fingerprint_ = rt->model_->neural()
                         ? ModelFingerprint(head, "neural:" + Sha256Hex(weight_bytes), kNeuralGeneratorVersion,
                                            options.uv_resolution)
                         : ModelFingerprint(head, options.generator, kProceduralGeneratorVersion, options.uv_resolution);
  rt->limits_ = ServerLimits{head.n_shape, head.n_expr, rt->model_->z_dim(), options.max_resolution, {options.generator}};
  rt->registry_ = std::make_unique<IdentityRegistry>(options.data_dir, rt->fingerprint_);
  std::vector<std::string> skipped;
  RETURN_IF_ERROR(rt->registry_->Load(&skipped));
  for (const std::string& file : skipped) {
    std::fprintf(stderr, "gaia-server: skipped registry file %s (unreadable, or from another model)\n", file.c_str());
  }
  rt->cache_ = std::make_unique<IdentityCache>(options.cache_mb << 20);
  rt->metrics_ = std::make_unique<ServerMetrics>(*rt->cache_);
  rt->executor_ = std::make_unique<Executor>(options.threads);
  absl::StatusOr<FaceModels> face = LoadFaceModels(options.face_models, {.threads = 1});
  if (face.ok()) {
    rt->face_models_ = std::make_unique<FaceModels>(*std::move(face));
  } else {
    rt->face_models_status_ = absl::FailedPreconditionError("--face-models: " + std::string(face.status().message()));
    if (options.face_models_set) return rt->face_models_status_;
    std::fprintf(stderr, "gaia-server: %s; identities from photos are refused\n",
                 std::string(rt->face_models_status_.message()).c_str());
  }
  return rt;
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarRuntime::IdentityFor(const std::string& id) {
  const std::optional<ServerIdentitySpec> spec = registry_->Find(id);
  if (!spec) return absl::NotFoundError("identity_id: no identity '" + id + "' (CreateIdentity first)");
  return Generate(id, *spec);
}

absl::StatusOr<std::shared_ptr<const Identity>> AvatarRuntime::Generate(const std::string& id,
                                                                        const ServerIdentitySpec& spec) {
  return cache_->Get(id, [&]() -> absl::StatusOr<std::shared_ptr<const Identity>> {
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<std::shared_ptr<const Identity>> identity;
    if (spec.photo_sha256.empty()) {
      identity = model_->NewIdentity(spec.spec, executor_->pool());
    } else if (!face_models_) {
      identity = absl::FailedPreconditionError("spec.photo: this server has no face models (" +
                                               std::string(face_models_status_.message()) + ")");
    } else {
      const std::span<const uint8_t> photo(reinterpret_cast<const uint8_t*>(spec.photo.data()), spec.photo.size());
      auto made = CreatePhotoIdentity(rig(), model_->generator(), *face_models_, photo, spec.spec, executor_->pool(),
                                      "spec.photo");
      if (made.ok()) identity = std::move(made->identity);
      else identity = made.status();
    }
    metrics_->identity_generate.Observe(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return identity;
  });
}

std::unique_ptr<Avatar> AvatarRuntime::NewAvatar(std::shared_ptr<const Identity> identity) {
  return model_->NewAvatar(std::move(identity), executor_->pool(), SkinningOptions{});
}

ImageEncoding AvatarRuntime::Encoding(const std::string& identity_id, const OutputSpec& output) const {
  ImageEncoding e;
  e.format = output.format == v1::PNG ? ImageFormat::kPng : ImageFormat::kJpeg;
  e.jpeg_quality = output.jpeg_quality;
  e.digital_source_type = model_->neural() ? kDigitalSourceTrainedAlgorithmic : kDigitalSourceAlgorithmic;
  e.identity_id = identity_id;
  e.model_fingerprint = fingerprint_;
  const std::optional<ServerIdentitySpec> spec = registry_->Find(identity_id);
  e.from_photo = spec && !spec->photo_sha256.empty();
  return e;
}

void AvatarRuntime::FillIdentity(const std::string& id, const ServerIdentitySpec& spec, v1::Identity* out) const {
  out->set_id(id);
  SpecToProto(spec, out->mutable_spec());
  out->set_model_fingerprint(fingerprint_);
  out->set_gaussians(rig().size());
  const size_t bytes = cache_->BytesOf(id);
  out->set_cached(bytes > 0);
  out->set_cached_bytes(static_cast<int64_t>(bytes));
}

void AvatarRuntime::FillModelInfo(v1::ModelInfo* out) const {
  const HeadModel& head = model_->head();
  out->set_head_model(options_.head_model == "procedural" ? "procedural"
                                                          : std::filesystem::path(options_.head_model).filename().string());
  out->set_model_fingerprint(fingerprint_);
  out->set_shape_dim(head.n_shape);
  out->set_expr_dim(head.n_expr);
  out->set_num_joints(kNumJoints);
  out->set_has_eyelids(head.has_eyelids());
  out->add_generators(options_.generator);
  out->set_z_dim(limits_.z_dim);
  out->set_uv_resolution(options_.uv_resolution);
  out->set_gaussians(rig().size());
  out->set_max_resolution(options_.max_resolution);
  out->set_max_streams(options_.max_streams);
  out->set_max_message_bytes(options_.max_message_bytes);
  for (v1::OutputFormat f : {v1::JPEG, v1::PNG, v1::GAUSSIANS_F32, v1::GAUSSIANS_F16, v1::GAUSSIANS_Q, v1::RIG}) {
    out->add_output_formats(f);
  }
}

}  // namespace gaia
