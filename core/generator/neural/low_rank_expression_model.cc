#include "core/generator/neural/low_rank_expression_model.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "Eigen/Dense"
#include "absl/strings/str_format.h"
#include "core/attributes/attribute_maps.h"
#include "core/util/parallel.h"

namespace gaia {
namespace {

constexpr int kEvaluateChunk = 4096;     // floats of δA per task (16 KB, stays in L1)
constexpr int kFitBlock = 65536;         // columns of R per reduction block (fixed: determinism)
constexpr int kFitChunk = 4096;          // columns converted to double at a time
constexpr double kRelativeEigenFloor = 1e-12;

using MatrixXdR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstStridedF = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                                 Eigen::OuterStride<>>;

}  // namespace

LowRankExpressionModel::LowRankExpressionModel(int resolution, int psi_dim, std::vector<float> mean,
                                               std::vector<float> basis, std::vector<float> map)
    : resolution_(resolution),
      psi_dim_(psi_dim),
      rank_(mean.empty() ? 0 : static_cast<int>(basis.size() / mean.size())),
      mean_(std::move(mean)),
      basis_(std::move(basis)),
      map_(std::move(map)) {}

size_t LowRankExpressionModel::bytes() const {
  return sizeof(*this) + sizeof(float) * (mean_.size() + basis_.size() + map_.size());
}

void LowRankExpressionModel::Coefficients(std::span<const float> psi, float* c) const {
  for (int k = 0; k < rank_; ++k) {
    const float* g = map_.data() + static_cast<size_t>(k) * psi_dim_;
    double acc = 0.0;
    for (int d = 0; d < psi_dim_; ++d) acc += static_cast<double>(g[d]) * psi[d];
    c[k] = static_cast<float>(acc);
  }
}

void LowRankExpressionModel::Evaluate(std::span<const float> psi, ThreadPool* pool, float* out) const {
  std::array<float, kMaxRank> c;
  Coefficients(psi, c.data());
  const size_t p = mean_.size();
  const float* u = basis_.data();
  ForChunks(pool, static_cast<int>(p), kEvaluateChunk, [&](int begin, int end) {
    float* o = out + begin;
    const int n = end - begin;
    std::copy(mean_.begin() + begin, mean_.begin() + end, o);
    int k = 0;
    for (; k + 4 <= rank_; k += 4) {  // four basis rows per pass over the chunk
      const float* u0 = u + static_cast<size_t>(k) * p + begin;
      const float* u1 = u0 + p;
      const float* u2 = u1 + p;
      const float* u3 = u2 + p;
      const float c0 = c[k], c1 = c[k + 1], c2 = c[k + 2], c3 = c[k + 3];
      for (int i = 0; i < n; ++i) o[i] += (c0 * u0[i] + c1 * u1[i]) + (c2 * u2[i] + c3 * u3[i]);
    }
    for (; k < rank_; ++k) {
      const float* uk = u + static_cast<size_t>(k) * p + begin;
      const float ck = c[k];
      for (int i = 0; i < n; ++i) o[i] += ck * uk[i];
    }
  });
}

std::vector<double> LowRankExpressionModel::EvaluateReference(std::span<const float> psi) const {
  const size_t p = mean_.size();
  std::vector<double> out(p);
  for (size_t i = 0; i < p; ++i) {
    double v = mean_[i];
    for (int k = 0; k < rank_; ++k) {
      double ck = 0.0;
      for (int d = 0; d < psi_dim_; ++d) ck += static_cast<double>(map_[static_cast<size_t>(k) * psi_dim_ + d]) * psi[d];
      v += ck * basis_[static_cast<size_t>(k) * p + i];
    }
    out[i] = v;
  }
  return out;
}

absl::StatusOr<std::shared_ptr<const LowRankExpressionModel>> FitLowRankExpression(
    int resolution, std::span<const float> psi, std::vector<float> mean, std::span<const float> residuals, int rank,
    ThreadPool* pool) {
  const size_t p = static_cast<size_t>(resolution) * resolution * kAttrChannels;
  if (mean.size() != p || p == 0 || residuals.size() % p != 0 || residuals.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "low-rank expression: mean has %d values and residuals %d, expected T²·22 = %d and a multiple of it",
        mean.size(), residuals.size(), p));
  }
  const int n = static_cast<int>(residuals.size() / p);
  if (psi.size() % n != 0) {
    return absl::InvalidArgumentError(absl::StrFormat("low-rank expression: %d ψ values for %d samples", psi.size(), n));
  }
  const int d = static_cast<int>(psi.size() / n);
  if (rank < 1 || rank > std::min(d, LowRankExpressionModel::kMaxRank)) {
    return absl::InvalidArgumentError(absl::StrFormat("low-rank expression: rank K = %d must be in [1, %d] (ψ has %d values)",
                                                      rank, std::min(d, LowRankExpressionModel::kMaxRank), d));
  }
  if (n < d + 1) {
    return absl::InvalidArgumentError(absl::StrFormat("low-rank expression: %d samples, need at least D + 1 = %d", n, d + 1));
  }

  // Gram S = R Rᵀ, reduced over fixed column blocks in order.
  const int blocks = static_cast<int>((p + kFitBlock - 1) / kFitBlock);
  std::vector<Eigen::MatrixXd> partial(blocks, Eigen::MatrixXd::Zero(n, n));
  auto gram_block = [&](int b, int) {
    Eigen::MatrixXd chunk(n, kFitChunk);
    const size_t end = std::min(p, static_cast<size_t>(b + 1) * kFitBlock);
    for (size_t c0 = static_cast<size_t>(b) * kFitBlock; c0 < end; c0 += kFitChunk) {
      const int cols = static_cast<int>(std::min<size_t>(kFitChunk, end - c0));
      ConstStridedF r(residuals.data() + c0, n, cols, Eigen::OuterStride<>(static_cast<Eigen::Index>(p)));
      chunk.leftCols(cols) = r.cast<double>();
      partial[b].noalias() += chunk.leftCols(cols) * chunk.leftCols(cols).transpose();
    }
  };
  if (pool) {
    pool->ParallelFor(blocks, gram_block);
  } else {
    for (int b = 0; b < blocks; ++b) gram_block(b, 0);
  }
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
  for (const Eigen::MatrixXd& s : partial) gram += s;

  // S = V Λ Vᵀ; keep the top K with λ_k > floor·λ_1 (Eigen sorts ascending).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double floor = kRelativeEigenFloor * std::max(lambda(n - 1), 0.0);
  int k_eff = 0;
  while (k_eff < rank && lambda(n - 1 - k_eff) > floor && lambda(n - 1 - k_eff) > 0.0) ++k_eff;
  MatrixXdR v_scaled(n, k_eff);   // v_k / √λ_k, so U_k = Rᵀ (v_k / √λ_k)
  Eigen::MatrixXd coeffs(n, k_eff);  // c_n = √λ_k·V[n, k]
  for (int k = 0; k < k_eff; ++k) {
    const double l = lambda(n - 1 - k);
    v_scaled.col(k) = eig.eigenvectors().col(n - 1 - k) / std::sqrt(l);
    coeffs.col(k) = eig.eigenvectors().col(n - 1 - k) * std::sqrt(l);
  }

  // U (K rows of P), each column block independent.
  std::vector<float> basis(static_cast<size_t>(k_eff) * p);
  const int chunks = static_cast<int>((p + kFitChunk - 1) / kFitChunk);
  auto basis_chunk = [&](int ci, int) {
    const size_t c0 = static_cast<size_t>(ci) * kFitChunk;
    const int cols = static_cast<int>(std::min<size_t>(kFitChunk, p - c0));
    ConstStridedF r(residuals.data() + c0, n, cols, Eigen::OuterStride<>(static_cast<Eigen::Index>(p)));
    const MatrixXdR u = v_scaled.transpose() * r.cast<double>();  // [K, cols]
    for (int k = 0; k < k_eff; ++k) {
      for (int i = 0; i < cols; ++i) basis[static_cast<size_t>(k) * p + c0 + i] = static_cast<float>(u(k, i));
    }
  };
  if (k_eff > 0) {
    if (pool) {
      pool->ParallelFor(chunks, basis_chunk);
    } else {
      for (int ci = 0; ci < chunks; ++ci) basis_chunk(ci, 0);
    }
  }

  // Gᵀ = argmin ‖Ψ Gᵀ − C‖ (Ψ [N, D]), by column-pivoted QR.
  std::vector<float> map(static_cast<size_t>(k_eff) * d);
  if (k_eff > 0) {
    Eigen::MatrixXd x(n, d);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < d; ++j) x(i, j) = psi[static_cast<size_t>(i) * d + j];
    }
    const Eigen::MatrixXd gt = x.colPivHouseholderQr().solve(coeffs);  // [D, K]
    for (int k = 0; k < k_eff; ++k) {
      for (int j = 0; j < d; ++j) map[static_cast<size_t>(k) * d + j] = static_cast<float>(gt(j, k));
    }
  }
  return std::make_shared<const LowRankExpressionModel>(resolution, d, std::move(mean), std::move(basis),
                                                        std::move(map));
}

}  // namespace gaia
