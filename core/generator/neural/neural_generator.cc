#include "core/generator/neural/neural_generator.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/generator/neural/conv_onednn.h"
#include "core/io/file_bytes.h"
#include "core/util/parallel.h"
#include "core/util/rng.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr char kFormat[] = "gaia-neural-1";
constexpr float kMaxLatent = 1e4f;

absl::Status Invalid(const std::string& what) { return absl::InvalidArgumentError(absl::StrCat("neural weights: ", what)); }

absl::StatusOr<std::optional<float>> ReadConvClamp(const Safetensors& st) {
  const std::string v = st.MetadataString("conv_clamp", "none");
  if (v == "none") return std::optional<float>();
  ASSIGN_OR_RETURN(double c, st.MetadataDouble("conv_clamp", 0.0));
  if (c <= 0) return Invalid(absl::StrCat("__metadata__ 'conv_clamp' = '", v, "' must be 'none' or > 0"));
  return std::optional<float>(static_cast<float>(c));
}

// A 1×1 conv C→C with bias: weight [C, C, 1, 1] → [C, C].
absl::Status ReadPointwise(const Safetensors& st, const std::string& prefix, int c, std::vector<float>& w,
                           std::vector<float>& b) {
  ASSIGN_OR_RETURN(w, st.ReadFloats(prefix + ".weight", {c, c, 1, 1}));
  ASSIGN_OR_RETURN(b, st.ReadFloats(prefix + ".bias", {c}));
  return absl::OkStatus();
}

// out[0:c] = W·in[0:c] + b for one texel (W [c, c] row-major).
void Pointwise(const std::vector<float>& w, const std::vector<float>& b, int c, const float* in, float* out) {
  for (int o = 0; o < c; ++o) {
    float acc = 0.0f;
    for (int i = 0; i < c; ++i) acc += w[static_cast<size_t>(o) * c + i] * in[i];
    out[o] = acc + b[o];
  }
}

absl::Status CheckFinite(std::span<const float> v, std::string_view field) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || std::abs(v[i]) > kMaxLatent) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: must be finite with |value| ≤ %g", field, i, kMaxLatent));
    }
  }
  return absl::OkStatus();
}

class NeuralExpressionBranch : public ExpressionBranch {
 public:
  NeuralExpressionBranch(const NeuralGenerator& gen, std::shared_ptr<const GeneratedIdentity> identity)
      : gen_(gen), identity_(std::move(identity)), e_(gen.expression()) {
    cond_.assign(gen.expr_dim() + 5, 0.0f);
    if (gen.expression_mode() == ExpressionMode::kNone) return;
    ws_ = e_.synthesis.NewWorkspace(gen.backend());
    style_.assign(e_.synthesis.w_in(), 0.0f);
    hidden_.assign(e_.mlp0.out, 0.0f);
    if (gen.expression_mode() == ExpressionMode::kFork) {
      // The identity features at the fork resolution, once per stream.
      SynthesisNetwork::Workspace id_ws = gen.synthesis().NewWorkspace(gen.backend());
      const std::vector<float> styles = gen.IdentityStyles(identity_->w_s);
      const ConditionMaps condition = gen.IdentityCondition(identity_->beta);
      gen.synthesis().Run(styles.data(), nullptr, nullptr, id_ws, nullptr, e_.fork_resolution, &condition);
      const size_t r2 = static_cast<size_t>(e_.fork_resolution) * e_.fork_resolution;
      x_fork_.assign(id_ws.x_out(), id_ws.x_out() + r2 * gen.synthesis().channels_at(e_.fork_resolution));
      img_fork_.assign(id_ws.img_out(), id_ws.img_out() + r2 * gen.synthesis().img_channels());
      std::copy(identity_->w_s.begin(), identity_->w_s.end(), style_.begin());
    }
  }

  void Generate(const ExpressionInput& input, AttributeMaps& delta) override {
    const int t = gen_.resolution();
    delta.resolution = t;
    delta.values.resize(static_cast<size_t>(t) * t * kAttrChannels);
    if (gen_.expression_mode() == ExpressionMode::kNone) {
      std::fill(delta.values.begin(), delta.values.end(), 0.0f);
      return;
    }
    // ψ55 = [expr | jaw | eyelids] (expr truncated or zero-padded to expr_dim).
    const int n = gen_.expr_dim();
    for (int i = 0; i < n; ++i) cond_[i] = i < static_cast<int>(input.expr.size()) ? input.expr[i] : 0.0f;
    for (int i = 0; i < 3; ++i) cond_[n + i] = input.jaw_pose[i];
    for (int i = 0; i < 2; ++i) cond_[n + 3 + i] = input.eyelids[i];
    if (gen_.expression_mode() == ExpressionMode::kFull) {
      e_.mapping.Map(identity_->w_s, cond_, 1.0f, style_, scratch_);
      e_.synthesis.Run(style_.data(), nullptr, nullptr, ws_, input.pool);
    } else {
      e_.mlp0.Apply(cond_.data(), hidden_.data());
      for (float& v : hidden_) v = v >= 0.0f ? v : v * kLreluSlope;
      e_.mlp2.Apply(hidden_.data(), style_.data() + identity_->w_s.size());
      e_.synthesis.Run(style_.data(), x_fork_.data(), img_fork_.data(), ws_, input.pool);
    }
    const float* img = ws_.img_out();
    ForChunks(input.pool, t * t, 4096, [&](int begin, int end) {
      for (int p = begin; p < end; ++p) {
        const float* d = img + static_cast<size_t>(p) * kAttrChannels;
        float* out = delta.values.data() + static_cast<size_t>(p) * kAttrChannels;
        if (gen_.agora_masked_expression()) {
          AgoraMaskedResidual(d, e_.facial_mask[p], out);
        } else {
          Pointwise(e_.zero_conv, e_.zero_bias, kAttrChannels, d, out);
        }
      }
    });
  }

 private:
  // AGORA: d's colour residual zeroed, × m on every channel, then Z_p on the positions.
  void AgoraMaskedResidual(const float* d, float m, float* out) const {
    float masked[kAttrChannels];
    for (int c = 0; c < kAttrChannels; ++c) {
      masked[c] = (c >= kAttrColor && c < kAttrColor + kAttrColorChannels) ? 0.0f : d[c] * m;
    }
    Pointwise(e_.zero_conv, e_.zero_bias, 3, masked, out);
    std::copy(masked + 3, masked + kAttrChannels, out + 3);
  }

  const NeuralGenerator& gen_;
  std::shared_ptr<const GeneratedIdentity> identity_;
  const NeuralGenerator::Expression& e_;
  SynthesisNetwork::Workspace ws_;
  std::vector<float> cond_, style_, hidden_, scratch_, x_fork_, img_fork_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<NeuralGenerator>> NeuralGenerator::Load(const Safetensors& st,
                                                                        NeuralGeneratorOptions options) {
  const std::string format = st.MetadataString("gaia.format", "");
  if (format != kFormat) {
    return Invalid(absl::StrCat("__metadata__ 'gaia.format' is '", format, "', expected '", kFormat,
                                "' (convert checkpoints with tools/convert_stylegan_checkpoint.py)"));
  }
  if (st.MetadataString("architecture", "skip") != "skip") return Invalid("__metadata__ 'architecture' must be 'skip'");
  if (st.MetadataString("noise_mode", "const") != "const") return Invalid("__metadata__ 'noise_mode' must be 'const'");
  std::unique_ptr<NeuralGenerator> g(new NeuralGenerator());
  g->options_ = options;
  g->backend_ = options.backend ? options.backend : std::shared_ptr<const ConvBackend>(NewOneDnnConvBackend());
  for (const auto& [name, t] : st.tensors()) g->weight_bytes_ += static_cast<size_t>(t.numel()) * sizeof(float);
  ASSIGN_OR_RETURN(g->conv_clamp_, ReadConvClamp(st));
  ASSIGN_OR_RETURN(const SafetensorsTensor* fc0, st.Get("mapping.fc0.weight"));
  ASSIGN_OR_RETURN(g->camera_dim_, st.MetadataInt("camera_dim", 25, 0, 25));
  ASSIGN_OR_RETURN(g->beta_dim_, st.MetadataInt("beta_dim", 0, 0, 400));
  const std::string label = st.MetadataString("camera_label", "eg3d");
  if (label == "agora_frontal") {
    if (g->camera_dim_ != 12) return Invalid("__metadata__ camera_label 'agora_frontal' needs camera_dim 12");
    g->agora_camera_ = true;
  } else if (label != "eg3d") {
    return Invalid(absl::StrCat("__metadata__ 'camera_label' = '", label, "' must be eg3d or agora_frontal"));
  }
  const bool has_embed = st.Has("mapping.embed.weight");
  const int z_dim = static_cast<int>(fc0->shape.size() == 2 ? fc0->shape[1] : 0) -
                    (has_embed && fc0->shape.size() == 2 ? static_cast<int>(fc0->shape[0]) : 0);
  if (z_dim <= 0) return Invalid("tensor 'mapping.fc0.weight' must be [w_dim, z_dim (+ w_dim with an embed)]");
  ASSIGN_OR_RETURN(g->mapping_, MappingNetwork::Load(st, "mapping", z_dim));
  if (g->mapping_.c_dim() != g->camera_dim_ + g->beta_dim_) {
    return Invalid(absl::StrCat("tensor 'mapping.embed.weight' takes c_dim ", g->mapping_.c_dim(),
                                ", __metadata__ camera_dim + beta_dim is ", g->camera_dim_ + g->beta_dim_));
  }
  RETURN_IF_ERROR(g->LoadIdentityCondition(st));
  ASSIGN_OR_RETURN(g->style_padding_, st.MetadataInt("identity_style_padding", 0, 0, 4096));
  if (g->synthesis_.w_in() != g->mapping_.w_dim() + g->style_padding_) {
    return Invalid(absl::StrCat("synthesis styles take ", g->synthesis_.w_in(), " inputs, w_dim + __metadata__ "
                                "identity_style_padding is ", g->mapping_.w_dim() + g->style_padding_));
  }
  if (g->synthesis_.img_channels() != kAttrChannels) {
    return Invalid(absl::StrCat("synthesis writes ", g->synthesis_.img_channels(), " channels; this runtime needs ",
                                kAttrChannels, " (axis-angle rotations; 23-channel quaternion models are not supported)"));
  }
  ASSIGN_OR_RETURN(int64_t res, st.MetadataInt("img_resolution", g->synthesis_.resolution(), 4, 4096));
  if (res != g->synthesis_.resolution()) {
    return Invalid(absl::StrCat("__metadata__ img_resolution ", res, " but the blocks end at ", g->synthesis_.resolution()));
  }
  if (st.Has("zero_conv_position.weight")) {
    RETURN_IF_ERROR(ReadPointwise(st, "zero_conv_position", 3, g->position_conv_, g->position_bias_));
  }
  ASSIGN_OR_RETURN(double scale_init, st.MetadataDouble("activation.scale_init", 5.0));
  g->activation_.scale_init = static_cast<float>(scale_init);
  ASSIGN_OR_RETURN(int64_t permute, st.MetadataInt("activation.gghead_quaternion_permutation", 0, 0, 1));
  g->activation_.gghead_quaternion_permutation = permute == 1;
  ASSIGN_OR_RETURN(double rotation_range, st.MetadataDouble("activation.rotation_range", 2.0 * kPi));
  if (!(rotation_range > 0.0 && rotation_range <= 2.0 * kPi)) {
    return Invalid("__metadata__ 'activation.rotation_range' must be in (0, 2π]");
  }
  g->activation_.rotation_range = static_cast<float>(rotation_range);
  const std::string composition = st.MetadataString("composition", "gaia");
  if (composition == "agora") {
    g->composition_ = Composition::kAgora;
  } else if (composition != "gaia") {
    return Invalid(absl::StrCat("__metadata__ 'composition' = '", composition, "' must be gaia or agora"));
  }
  RETURN_IF_ERROR(g->LoadExpression(st));
  return g;
}

absl::Status NeuralGenerator::LoadIdentityCondition(const Safetensors& st) {
  const std::string kind = st.MetadataString("identity_condition", "none");
  int cc = 0;
  if (kind == "uv_displacement") {
    ASSIGN_OR_RETURN(int64_t channels, st.MetadataInt("condition_channels", 3, 3, 3));
    cc = static_cast<int>(channels);
  } else if (kind != "none") {
    return Invalid(absl::StrCat("__metadata__ 'identity_condition' = '", kind, "' must be none or uv_displacement"));
  }
  ASSIGN_OR_RETURN(synthesis_, SynthesisNetwork::Load(st, "synthesis", 4, conv_clamp_, cc));
  if (cc == 0) return absl::OkStatus();
  if (options_.uv_displacement == nullptr && options_.head != nullptr) {
    ASSIGN_OR_RETURN(UvBindings bindings, RasterizeUvBindings(*options_.head, synthesis_.resolution()));
    ASSIGN_OR_RETURN(UvDisplacement d, UvDisplacement::FromHead(*options_.head, bindings));
    options_.uv_displacement = std::make_shared<const UvDisplacement>(std::move(d));
  }
  if (options_.uv_displacement == nullptr) {
    return Invalid("__metadata__ identity_condition 'uv_displacement' needs the head's UV displacement (a head model "
                   "with AGORA's template UV layout; docs/neural.md)");
  }
  if (options_.uv_displacement->resolution() != synthesis_.resolution()) {
    return Invalid(absl::StrCat("the UV displacement map is ", options_.uv_displacement->resolution(), "², the weights write ",
                                synthesis_.resolution(), "² (--uv-resolution must equal img_resolution)"));
  }
  return absl::OkStatus();
}

std::vector<float> NeuralGenerator::IdentityStyles(std::span<const float> w_s) const {
  std::vector<float> styles(w_s.begin(), w_s.end());
  styles.resize(w_s.size() + style_padding_, 0.0f);
  return styles;
}

ConditionMaps NeuralGenerator::IdentityCondition(std::span<const float> beta) const {
  if (synthesis_.condition_channels() == 0) return {};
  const std::vector<float> d = options_.uv_displacement->Compute(beta);
  return MakeConditionMaps(d.data(), synthesis_.resolution(), synthesis_.condition_channels());
}

absl::Status NeuralGenerator::LoadExpression(const Safetensors& st) {
  const std::string mode = st.MetadataString("expression", "none");
  ASSIGN_OR_RETURN(expr_dim_, st.MetadataInt("expression_expr_dim", 50, 0, 100));
  const int cond = expr_dim_ + 5;
  const int w_dim = mapping_.w_dim();
  if (mode == "none") return absl::OkStatus();
  if (mode == "full") {
    mode_ = ExpressionMode::kFull;
    ASSIGN_OR_RETURN(expression_.mapping, MappingNetwork::Load(st, "expression.mapping", w_dim));
    if (expression_.mapping.c_dim() != cond) {
      return Invalid(absl::StrCat("tensor 'expression.mapping.embed.weight' takes ", expression_.mapping.c_dim(),
                                  " inputs, expected expr_dim + 5 = ", cond));
    }
    ASSIGN_OR_RETURN(expression_.synthesis, SynthesisNetwork::Load(st, "expression.synthesis", 4, conv_clamp_));
    if (expression_.synthesis.w_in() != expression_.mapping.w_dim()) return Invalid("expression synthesis style width != its w_dim");
  } else if (mode == "fork") {
    mode_ = ExpressionMode::kFork;
    ASSIGN_OR_RETURN(int64_t fork, st.MetadataInt("expression_fork_resolution", 64, 4, 2048));
    expression_.fork_resolution = static_cast<int>(fork);
    if (synthesis_.channels_at(expression_.fork_resolution) == 0 || fork >= synthesis_.resolution()) {
      return Invalid(absl::StrCat("__metadata__ expression_fork_resolution ", fork, " is not an inner block resolution"));
    }
    ASSIGN_OR_RETURN(expression_.mlp0, LoadFullyConnected(st, "expression.flame_mlp.0", cond, -1, 1.0f, false));
    ASSIGN_OR_RETURN(expression_.mlp2, LoadFullyConnected(st, "expression.flame_mlp.2", expression_.mlp0.out, w_dim, 1.0f, false));
    expression_.mlp0.weight_gain = expression_.mlp2.weight_gain = 1.0f;  // nn.Linear, no equalized lr
    ASSIGN_OR_RETURN(expression_.synthesis,
                     SynthesisNetwork::Load(st, "expression.synthesis", 2 * expression_.fork_resolution, conv_clamp_));
    if (expression_.synthesis.w_in() != 2 * w_dim) return Invalid("expression synthesis styles must take [w_s | mlp(ψ)] = 2·w_dim");
    if (expression_.synthesis.first_cin() != synthesis_.channels_at(expression_.fork_resolution)) {
      return Invalid("expression synthesis input channels differ from the identity's at the fork resolution");
    }
  } else {
    return Invalid(absl::StrCat("__metadata__ 'expression' = '", mode, "' must be none, full or fork"));
  }
  if (expression_.synthesis.resolution() != synthesis_.resolution() || expression_.synthesis.img_channels() != kAttrChannels) {
    return Invalid("expression synthesis must write the identity's resolution and 22 channels");
  }
  const std::string output = st.MetadataString("expression_output", "zero_conv");
  if (output == "zero_conv") {
    return ReadPointwise(st, "expression.zero_conv", kAttrChannels, expression_.zero_conv, expression_.zero_bias);
  }
  if (output != "agora_masked") {
    return Invalid(absl::StrCat("__metadata__ 'expression_output' = '", output, "' must be zero_conv or agora_masked"));
  }
  if (mode_ != ExpressionMode::kFork) return Invalid("__metadata__ expression_output 'agora_masked' needs expression 'fork'");
  const int t = synthesis_.resolution();
  ASSIGN_OR_RETURN(expression_.facial_mask, st.ReadFloats("expression.facial_mask", {t, t}));
  for (size_t i = 0; i < expression_.facial_mask.size(); ++i) {
    const float m = expression_.facial_mask[i];
    if (m != 0.0f && m != 1.0f) {
      return Invalid(absl::StrFormat("tensor 'expression.facial_mask'[%d] = %g: must be 0 or 1 (the converter thresholds "
                                     "AGORA's mask at 0.5)", i, m));
    }
  }
  return ReadPointwise(st, "expression.zero_conv_position", 3, expression_.zero_conv, expression_.zero_bias);
}

absl::StatusOr<GeneratedIdentity> NeuralGenerator::GenerateIdentity(const IdentitySpec& spec, ThreadPool* pool) const {
  std::vector<float> z = spec.z;
  if (z.empty()) {
    SplitMix64 rng(spec.seed);
    z.resize(mapping_.z_dim());
    for (float& v : z) v = static_cast<float>(rng.Normal());
  }
  if (static_cast<int>(z.size()) != mapping_.z_dim()) {
    return absl::InvalidArgumentError(absl::StrFormat("z: %d values, the generator's z_dim is %d", z.size(), mapping_.z_dim()));
  }
  RETURN_IF_ERROR(CheckFinite(z, "z"));
  RETURN_IF_ERROR(CheckFinite(spec.beta, "beta"));
  RETURN_IF_ERROR(CheckFinite(spec.camera, "camera"));
  if (!std::isfinite(spec.truncation) || spec.truncation < 0.0f || spec.truncation > 2.0f) {
    return absl::InvalidArgumentError("truncation: must be in [0, 2]");
  }
  if (options_.n_shape > 0 && static_cast<int>(spec.beta.size()) > options_.n_shape) {
    return absl::InvalidArgumentError(absl::StrFormat("beta: %d values, the model has at most %d", spec.beta.size(), options_.n_shape));
  }
  std::vector<float> c(camera_dim_ + beta_dim_, 0.0f);
  if (agora_camera_) {
    c[0] = c[4] = c[8] = 1.0f;  // [R(0) = I₃ | orthographic cam zeroed]
  } else {
    std::copy(spec.camera.begin(), spec.camera.begin() + camera_dim_, c.begin());
  }
  for (int i = 0; i < beta_dim_ && i < static_cast<int>(spec.beta.size()); ++i) c[camera_dim_ + i] = spec.beta[i];

  GeneratedIdentity out;
  out.w_s.resize(mapping_.w_dim());
  std::vector<float> scratch;
  mapping_.Map(z, c, spec.truncation, out.w_s, scratch);
  out.beta = spec.beta;
  if (options_.n_shape > 0) out.beta.resize(options_.n_shape, 0.0f);
  const int t = resolution();
  out.maps.resolution = t;
  {
    std::lock_guard<std::mutex> lock(identity_mu_);
    if (!identity_ws_) identity_ws_ = synthesis_.NewWorkspace(*backend_);
    const std::vector<float> styles = IdentityStyles(out.w_s);
    const ConditionMaps condition = IdentityCondition(out.beta);
    synthesis_.Run(styles.data(), nullptr, nullptr, *identity_ws_, pool, 0, &condition);
    const float* img = identity_ws_->img_out();
    out.maps.values.assign(img, img + static_cast<size_t>(t) * t * kAttrChannels);
  }
  if (!position_conv_.empty()) {
    for (int p = 0; p < t * t; ++p) {
      float* a = out.maps.texel(p);
      float pos[3];
      Pointwise(position_conv_, position_bias_, 3, a, pos);
      std::copy_n(pos, 3, a);
    }
  }
  return out;
}

std::unique_ptr<ExpressionBranch> NeuralGenerator::NewExpressionBranch(std::shared_ptr<const GeneratedIdentity> identity) const {
  return std::make_unique<NeuralExpressionBranch>(*this, std::move(identity));
}

absl::StatusOr<std::unique_ptr<NeuralGenerator>> LoadNeuralGenerator(const std::string& path, NeuralGeneratorOptions options) {
  ASSIGN_OR_RETURN(Safetensors st, LoadSafetensors(path));
  auto g = NeuralGenerator::Load(st, std::move(options));
  if (!g.ok()) return WithPath(g.status(), path);
  return g;
}

}  // namespace gaia
