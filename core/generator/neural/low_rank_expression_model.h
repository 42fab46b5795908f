// File: low_rank_expression_model.h
//
// A per-identity low-rank model of an expression branch δA(ψ) (GAIA Eq. 5), fitted without
// training from N samples of the exact branch (docs/neural.md, "Real-time expression option"):
//
//   residuals   R_n = δA(ψ_n) − δA(0),  R = [R_0; …; R_{N−1}]  (N × P, P = T²·22)
//   basis       R Rᵀ = V Λ Vᵀ (λ descending),  U_k = Rᵀ v_k / √λ_k  for the top K with
//               λ_k > 1e-12·λ_1 (orthonormal principal directions of R)            (PCA)
//   map         G = argmin_G Σ_n ‖c_n − G ψ_n‖²,  c_n = Uᵀ R_n = √λ_k·V[n, k]   (least squares)
//   per frame   δA(ψ) ≈ δA(0) + U·(G ψ)                                   (T²·22·K multiply-adds)
//
// It is exact when δA is affine in ψ with a Jacobian of rank ≤ K and the samples ψ_n span ψ.
// Fitting is deterministic for any pool size (fixed column blocks, reduced in order), and so is
// Evaluate (each output is one fixed sum).
//
//   ASSIGN_OR_RETURN(auto model, FitLowRankExpression(t, psi, mean, residuals, /*rank=*/16, &pool));
//   model->Evaluate(psi55, &pool, delta.values.data());
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/generator.h"

namespace gaia {

class ThreadPool;

class LowRankExpressionModel : public ExpressionModel {
 public:
  static constexpr int kMaxRank = 128;

  // mean δA(0) [P]; basis U as K rows of P (row k = U_k); map G [K, D] row-major. K ≤ kMaxRank.
  LowRankExpressionModel(int resolution, int psi_dim, std::vector<float> mean, std::vector<float> basis,
                         std::vector<float> map);

  int resolution() const { return resolution_; }
  int psi_dim() const { return psi_dim_; }   // D
  int rank() const { return rank_; }         // K (effective: components with λ ≈ 0 are dropped)
  size_t size() const { return mean_.size(); }  // P
  size_t bytes() const override;
  std::span<const float> basis_row(int k) const { return {basis_.data() + k * mean_.size(), mean_.size()}; }  // U_k

  // c = G ψ (K values).
  void Coefficients(std::span<const float> psi, float* c) const;
  // out[0:P] = δA(0) + U·(G ψ); chunks of texels on `pool` (may be null); allocates nothing.
  void Evaluate(std::span<const float> psi, ThreadPool* pool, float* out) const;
  // The same in plain loops with double accumulation, for tests.
  std::vector<double> EvaluateReference(std::span<const float> psi) const;

 private:
  int resolution_, psi_dim_, rank_;
  std::vector<float> mean_, basis_, map_;
};

// Fits the model to samples of the branch: psi [N, D] row-major, mean = δA(0) [P], residuals
// [N, P] row-major (row n = δA(ψ_n) − δA(0)). INVALID_ARGUMENT unless 1 ≤ rank ≤ min(D, kMaxRank),
// N ≥ D + 1 and the sizes agree. `pool` (may be null) lends threads.
absl::StatusOr<std::shared_ptr<const LowRankExpressionModel>> FitLowRankExpression(
    int resolution, std::span<const float> psi, std::vector<float> mean, std::span<const float> residuals, int rank,
    ThreadPool* pool);

}  // namespace gaia
