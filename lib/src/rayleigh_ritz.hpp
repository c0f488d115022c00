#pragma once
// Rayleigh–Ritz for K u = λ M u in the span of given vectors: the final
// step of the shift-invert eigensolvers of dec::suitesparse (Spectra) and
// dec::petsc (SLEPc). Internal (not installed).

#include <dec/types.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace dec::detail {

struct RitzPairs {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors, K_vectors, M_vectors;  // U, KU, MU
};

// (VᵀKV) y = λ (VᵀMV) y, keeping the `keep` λ nearest σ, ascending. It
// makes U = VY M-orthonormal to roundoff (a Krylov basis is only as
// orthogonal as its reorthogonalisation) and the λ Rayleigh quotients.
// False when V is linearly dependent in the M-inner product.
inline bool rayleigh_ritz(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& V, Index keep,
                          double sigma, RitzPairs& pairs) {
  const Eigen::MatrixXd KV = K * V, MV = M * V;
  Eigen::MatrixXd projected_K = V.transpose() * KV, projected_M = V.transpose() * MV;
  projected_K = 0.5 * (projected_K + projected_K.transpose()).eval();
  projected_M = 0.5 * (projected_M + projected_M.transpose()).eval();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> projected(projected_K, projected_M);
  if (projected.info() != Eigen::Success) return false;
  std::vector<Index> order(static_cast<std::size_t>(V.cols()));
  std::iota(order.begin(), order.end(), 0);
  const Eigen::VectorXd& lambda = projected.eigenvalues();
  std::stable_sort(order.begin(), order.end(),
                   [&](Index a, Index b) { return std::abs(lambda[a] - sigma) < std::abs(lambda[b] - sigma); });
  order.resize(static_cast<std::size_t>(std::min<Index>(keep, static_cast<Index>(V.cols()))));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return lambda[a] < lambda[b]; });
  Eigen::MatrixXd Y(V.cols(), static_cast<Eigen::Index>(order.size()));
  pairs.values.resize(Y.cols());
  for (Eigen::Index j = 0; j < Y.cols(); ++j) {
    Y.col(j) = projected.eigenvectors().col(order[static_cast<std::size_t>(j)]);
    pairs.values[j] = lambda[order[static_cast<std::size_t>(j)]];
  }
  pairs.vectors = V * Y;
  pairs.K_vectors = KV * Y;
  pairs.M_vectors = MV * Y;
  return true;
}

}  // namespace dec::detail
