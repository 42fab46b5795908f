#include "core/generator/neural/low_rank_expression.h"

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/attributes/attribute_maps.h"
#include "core/util/rng.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

constexpr double kExprSigma = 0.5;
constexpr double kJawOpenMax = 0.3;  // rad
constexpr double kJawSideSigma = 0.02;

int DefaultSamples(int psi_dim) { return 2 * (psi_dim + 1); }

// ψ55 = [expr[0:expr_dim] (zero-padded) | jaw 3 | eyelids 2], as NeuralGenerator assembles it.
void AssemblePsi(const ExpressionInput& input, int expr_dim, std::vector<float>& psi) {
  for (int i = 0; i < expr_dim; ++i) psi[i] = i < static_cast<int>(input.expr.size()) ? input.expr[i] : 0.0f;
  for (int i = 0; i < 3; ++i) psi[expr_dim + i] = input.jaw_pose[i];
  for (int i = 0; i < 2; ++i) psi[expr_dim + 3 + i] = input.eyelids[i];
}

class LowRankExpressionBranch : public ExpressionBranch {
 public:
  LowRankExpressionBranch(std::shared_ptr<const LowRankExpressionModel> model, int expr_dim)
      : model_(std::move(model)), expr_dim_(expr_dim), psi_(expr_dim + 5, 0.0f) {}

  void Generate(const ExpressionInput& input, AttributeMaps& delta) override {
    delta.resolution = model_->resolution();
    delta.values.resize(model_->size());
    AssemblePsi(input, expr_dim_, psi_);
    model_->Evaluate(psi_, input.pool, delta.values.data());
  }

 private:
  std::shared_ptr<const LowRankExpressionModel> model_;
  int expr_dim_;
  std::vector<float> psi_;
};

}  // namespace

absl::StatusOr<std::optional<LowRankExpressionOptions>> ParseExpressionApprox(std::string_view value, int psi_dim,
                                                                              std::string_view flag) {
  if (value == "none") return std::optional<LowRankExpressionOptions>();
  const int max_rank = std::min(psi_dim, LowRankExpressionModel::kMaxRank);
  const auto invalid = [&](std::string_view why) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: '%s' %s; expected none, lowrank:K or lowrank:K:N with 1 ≤ K ≤ %d and %d ≤ N ≤ %d", flag, value, why,
        max_rank, psi_dim + 1, kMaxExpressionSamples));
  };
  const std::vector<absl::string_view> parts = absl::StrSplit(absl::string_view(value.data(), value.size()), ':');
  if (parts[0] != "lowrank" || parts.size() < 2 || parts.size() > 3) return invalid("is not recognised");
  LowRankExpressionOptions o;
  if (!absl::SimpleAtoi(parts[1], &o.rank) || o.rank < 1 || o.rank > max_rank) return invalid("has K out of range");
  o.samples = DefaultSamples(psi_dim);
  if (parts.size() == 3 && (!absl::SimpleAtoi(parts[2], &o.samples) || o.samples < psi_dim + 1 ||
                            o.samples > kMaxExpressionSamples)) {
    return invalid("has N out of range");
  }
  return std::optional<LowRankExpressionOptions>(o);
}

std::vector<float> SampleExpressionInputs(int expr_dim, int samples, uint64_t seed) {
  const int d = expr_dim + 5;
  std::vector<float> psi(static_cast<size_t>(samples) * d, 0.0f);
  SplitMix64 rng(seed);
  for (int n = 1; n < samples; ++n) {
    float* row = psi.data() + static_cast<size_t>(n) * d;
    for (int k = 0; k < expr_dim; ++k) row[k] = static_cast<float>(kExprSigma * rng.Normal());
    row[expr_dim] = static_cast<float>(rng.Uniform(0.0, kJawOpenMax));
    row[expr_dim + 1] = static_cast<float>(kJawSideSigma * rng.Normal());
    row[expr_dim + 2] = static_cast<float>(kJawSideSigma * rng.Normal());
    row[expr_dim + 3] = static_cast<float>(rng.Uniform());
    row[expr_dim + 4] = static_cast<float>(rng.Uniform());
  }
  return psi;
}

ExpressionSamples SampleExpressionBranch(const Generator& exact, std::shared_ptr<const GeneratedIdentity> identity,
                                         int expr_dim, const LowRankExpressionOptions& options, ThreadPool* pool) {
  const int d = expr_dim + 5;
  const int n = options.samples > 0 ? options.samples : DefaultSamples(d);
  const int t = exact.resolution();
  const size_t p = static_cast<size_t>(t) * t * kAttrChannels;
  ExpressionSamples out;
  out.psi = SampleExpressionInputs(expr_dim, n, options.seed);
  out.residuals.resize(static_cast<size_t>(n) * p);
  std::unique_ptr<ExpressionBranch> branch = exact.NewExpressionBranch(std::move(identity));
  AttributeMaps delta(t);
  for (int s = 0; s < n; ++s) {
    const float* row = out.psi.data() + static_cast<size_t>(s) * d;
    ExpressionInput input;
    input.expr = std::span<const float>(row, expr_dim);
    std::copy_n(row + expr_dim, 3, input.jaw_pose.begin());
    std::copy_n(row + expr_dim + 3, 2, input.eyelids.begin());
    input.pool = pool;
    branch->Generate(input, delta);
    if (s == 0) out.mean = delta.values;  // ψ_0 = 0
    float* r = out.residuals.data() + static_cast<size_t>(s) * p;
    for (size_t i = 0; i < p; ++i) r[i] = delta.values[i] - out.mean[i];  // R_n = δA(ψ_n) − δA(0)
  }
  return out;
}

absl::StatusOr<std::shared_ptr<const LowRankExpressionModel>> BuildLowRankExpressionModel(
    const Generator& exact, std::shared_ptr<const GeneratedIdentity> identity, int expr_dim,
    const LowRankExpressionOptions& options, ThreadPool* pool) {
  ExpressionSamples s = SampleExpressionBranch(exact, std::move(identity), expr_dim, options, pool);
  return FitLowRankExpression(exact.resolution(), s.psi, std::move(s.mean), s.residuals, options.rank, pool);
}

LowRankExpressionGenerator::LowRankExpressionGenerator(const Generator& exact, int expr_dim,
                                                       LowRankExpressionOptions options)
    : exact_(exact), expr_dim_(expr_dim), options_(options) {}

absl::StatusOr<GeneratedIdentity> LowRankExpressionGenerator::GenerateIdentity(const IdentitySpec& spec,
                                                                                ThreadPool* pool) const {
  ASSIGN_OR_RETURN(GeneratedIdentity generated, exact_.GenerateIdentity(spec, pool));
  auto shared = std::make_shared<GeneratedIdentity>(std::move(generated));
  ASSIGN_OR_RETURN(shared->expression_model, BuildLowRankExpressionModel(exact_, shared, expr_dim_, options_, pool));
  return std::move(*shared);  // the exact branch that shared it is gone
}

std::unique_ptr<ExpressionBranch> LowRankExpressionGenerator::NewExpressionBranch(
    std::shared_ptr<const GeneratedIdentity> identity) const {
  auto model = std::dynamic_pointer_cast<const LowRankExpressionModel>(identity->expression_model);
  if (!model) model = BuildLowRankExpressionModel(exact_, identity, expr_dim_, options_, nullptr).value();
  return std::make_unique<LowRankExpressionBranch>(std::move(model), expr_dim_);
}

}  // namespace gaia
