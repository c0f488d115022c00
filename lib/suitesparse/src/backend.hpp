#pragma once
// The interface every solver backend implements (private to dec::suitesparse).
// LinearSolver validates the input, times the calls, checks the answer is
// finite and computes the residual; a backend only factors and solves.

#include <dec/solvers/linear_solver.hpp>

#include <memory>
#include <vector>

namespace dec::solvers {

struct LinearSolver::Backend {
  virtual ~Backend() = default;
  /// A: both triangles stored for the symmetric kinds. Fills
  /// report.nnz_factor, report.rank and (if options.estimate_condition)
  /// report.condition_estimate. Throws SolverError on numerical failure.
  virtual void factor(const SparseMatrix& A, const SolverOptions& options, SolveReport& report) = 0;
  /// X (cols × B.cols()) from B; CG sets report.iterations and
  /// report.residual_history (and, on the first solve with
  /// estimate_condition, condition_estimate); the direct backends leave
  /// the history empty for LinearSolver to fill.
  virtual void solve(const SparseMatrix& A, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
                     const SolverOptions& options, SolveReport& report) = 0;
  /// Aᵀ X = B, for the condition estimate of an unsymmetric matrix; only
  /// backends that have it override (UMFPACK).
  virtual bool solve_transposed(const Eigen::VectorXd&, Eigen::VectorXd&) { return false; }
};

std::unique_ptr<LinearSolver::Backend> make_cholmod_backend();
std::unique_ptr<LinearSolver::Backend> make_umfpack_backend();
std::unique_ptr<LinearSolver::Backend> make_spqr_backend();
std::unique_ptr<LinearSolver::Backend> make_cg_backend();
std::unique_ptr<LinearSolver::Backend> make_ldlt_backend();

/// max |A_ij − A_ji| over the stored entries and their mirrors, without
/// forming Aᵀ (linear_solver.cpp; also the eigensolver's check of K and M).
double max_asymmetry(const SparseMatrix& A);

/// Copies of a column-major matrix's index arrays as SuiteSparse_long
/// (`long` on Linux), for the *_l_ / umfpack_dl_ interfaces.
struct LongIndexCopy {
  std::vector<long> outer, inner;
  explicit LongIndexCopy(const SparseMatrix& A)
      : outer(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1),
        inner(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros()) {}
};

}  // namespace dec::solvers
