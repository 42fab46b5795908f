// File: low_rank_expression.h
//
// `--expression-approx lowrank:K[:N]`: a Generator that wraps an exact one (the neural
// generator) and replaces its expression branch by a per-identity low-rank model
// (low_rank_expression_model.h), built once per identity and cached with it:
//
//   identity    Ā, w_s from the exact generator; then N exact branch evaluations at
//               ψ55_0 = 0 and ψ55_n drawn from tracker-like ranges (SampleExpressionInputs),
//               fitted to δA(ψ) ≈ δA(0) + U·(G ψ55) with K components
//   per frame   ψ55 = [expr[0:expr_dim] | jaw 3 | eyelids 2] (as NeuralGenerator), then the model
//
// The exact branch must be a function of ψ55 alone (the neural one is; the procedural one also
// reads the posed head, so it cannot be wrapped).
//
//   ASSIGN_OR_RETURN(auto options, ParseExpressionApprox("lowrank:16", neural->expr_dim() + 5));
//   LowRankExpressionGenerator approx(*neural, neural->expr_dim(), *options);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/generator.h"
#include "core/generator/neural/low_rank_expression_model.h"

namespace gaia {

struct LowRankExpressionOptions {
  int rank = 16;                        // K
  int samples = 0;                      // N ≥ D + 1 (0: 2·(D + 1))
  uint64_t seed = 0x4c6f7752616e6b31;   // of the ψ samples
};

inline constexpr int kMaxExpressionSamples = 4096;

// "none" → nullopt; "lowrank:K" or "lowrank:K:N" with 1 ≤ K ≤ min(D, 128) and
// D + 1 ≤ N ≤ 4096 (D = psi_dim). INVALID_ARGUMENT naming `flag` and the limits otherwise.
absl::StatusOr<std::optional<LowRankExpressionOptions>> ParseExpressionApprox(std::string_view value, int psi_dim,
                                                                              std::string_view flag = "--expression-approx");

// N ψ55 samples [N, expr_dim + 5] row-major from SplitMix64(seed): row 0 is ψ = 0; then
// expr_k ~ N(0, 0.5²), jaw (x ~ U[0, 0.3] rad, y, z ~ N(0, 0.02²)), eyelids ~ U[0, 1] each —
// covering the demo track (common/demo_track.h: ψ ≤ 1, jaw ≤ 0.25 rad, eyelids in [0, 1]).
std::vector<float> SampleExpressionInputs(int expr_dim, int samples, uint64_t seed);

// The exact branch at the samples: psi [N, D], mean = δA(ψ_0 = 0) [P], residuals [N, P]
// (row n = δA(ψ_n) − δA(0)), what FitLowRankExpression takes. N exact evaluations.
struct ExpressionSamples {
  std::vector<float> psi, mean, residuals;
};
ExpressionSamples SampleExpressionBranch(const Generator& exact, std::shared_ptr<const GeneratedIdentity> identity,
                                         int expr_dim, const LowRankExpressionOptions& options, ThreadPool* pool);

// SampleExpressionBranch, then FitLowRankExpression with options.rank.
absl::StatusOr<std::shared_ptr<const LowRankExpressionModel>> BuildLowRankExpressionModel(
    const Generator& exact, std::shared_ptr<const GeneratedIdentity> identity, int expr_dim,
    const LowRankExpressionOptions& options, ThreadPool* pool);

class LowRankExpressionGenerator : public Generator {
 public:
  // `exact` must outlive this; options as ParseExpressionApprox returns them.
  LowRankExpressionGenerator(const Generator& exact, int expr_dim, LowRankExpressionOptions options);

  std::string_view kind() const override { return exact_.kind(); }
  int resolution() const override { return exact_.resolution(); }
  const ActivationConstants& activation() const override { return exact_.activation(); }
  Composition composition() const override { return exact_.composition(); }  // δA covers every texel
  // The exact identity with its expression_model set.
  absl::StatusOr<GeneratedIdentity> GenerateIdentity(const IdentitySpec& spec, ThreadPool* pool) const override;
  // Reads identity->expression_model (built here, single-threaded, when the identity lacks one).
  std::unique_ptr<ExpressionBranch> NewExpressionBranch(std::shared_ptr<const GeneratedIdentity> identity) const override;

  const LowRankExpressionOptions& options() const { return options_; }

 private:
  const Generator& exact_;
  int expr_dim_;
  LowRankExpressionOptions options_;
};

}  // namespace gaia
