// The backends on Eigen alone: SimplicialLDLT (the no-dependency direct
// fallback) and a preconditioned conjugate gradient. CG is written out
// rather than taken from Eigen::ConjugateGradient to keep its
// coefficients α, β, from which the Lanczos tridiagonal gives a condition
// estimate (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed.,
// §6.7.3, eq. 6.103), and to report the residual reached on failure.

#include "backend.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace dec::solvers {
namespace {

class LdltBackend final : public LinearSolver::Backend {
 public:
  void factor(const SparseMatrix& A, const SolverOptions&, SolveReport& report) override {
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success)
      throw SolverError("ldlt: factorisation failed (a zero pivot: the matrix is singular, or needs pivoting; "
                        "use umfpack)");
    const Eigen::VectorXd d = ldlt_.vectorD().cwiseAbs();
    const double lo = d.minCoeff(), hi = d.maxCoeff();
    // Without pivoting a singular matrix shows as a pivot at roundoff level.
    if (!(lo > 64 * std::numeric_limits<double>::epsilon() * hi)) {
      Eigen::Index at = 0;
      d.minCoeff(&at);
      std::ostringstream message;
      message << "ldlt: the matrix is numerically singular: pivot " << lo << " against the largest " << hi
              << " (elimination step " << at << "); fix its kernel (e.g. a Dirichlet value) or use spqr";
      throw SolverError(message.str());
    }
    report.nnz_factor = static_cast<long long>(ldlt_.matrixL().nestedExpression().nonZeros()) + A.rows();
    report.rank = A.rows();
  }

  void solve(const SparseMatrix&, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
             const SolverOptions&, SolveReport&) override {
    X = ldlt_.solve(B);
  }

 private:
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
};

class CgBackend final : public LinearSolver::Backend {
 public:
  void factor(const SparseMatrix& A, const SolverOptions& options, SolveReport& report) override {
    preconditioner_ = options.preconditioner;
    report.rank = A.rows();
    if (preconditioner_ == Preconditioner::incomplete_cholesky) {
      ic_.compute(A);
      if (ic_.info() != Eigen::Success)
        throw SolverError("cg: the incomplete Cholesky factorisation failed (is the matrix SPD?)");
      report.nnz_factor = ic_.matrixL().nonZeros();
    } else {
      inverse_diagonal_ = A.diagonal();
      for (Eigen::Index i = 0; i < inverse_diagonal_.size(); ++i) {
        if (!(inverse_diagonal_[i] > 0)) {
          std::ostringstream message;
          message << "cg: diagonal entry " << i << " is " << inverse_diagonal_[i]
                  << ", not positive: the matrix is not SPD";
          throw SolverError(message.str());
        }
        inverse_diagonal_[i] = 1 / inverse_diagonal_[i];
      }
      report.nnz_factor = A.rows();
    }
    first_solve_ = true;
  }

  void solve(const SparseMatrix& A, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
             const SolverOptions& options, SolveReport& report) override {
    X.resize(B.rows(), B.cols());
    report.iterations = 0;
    report.residual_history.clear();
    for (Eigen::Index j = 0; j < B.cols(); ++j) {
      const bool estimate = options.estimate_condition && first_solve_ && j == 0;
      report.iterations = std::max(report.iterations, pcg(A, B.col(j), X.col(j), options, estimate, report));
      merge_worst(report.residual_history, column_history_);
    }
    first_solve_ = false;
  }

 private:
  // history ← the worst of history and column per step (SolveReport::
  // residual_history). Each ends at its final value, which the shorter one
  // keeps: the last entry of `history` is the worst final value of the
  // columns merged so far, so extending it extends each of them.
  static void merge_worst(std::vector<double>& history, const std::vector<double>& column) {
    if (column.empty()) return;
    if (history.empty()) {
      history = column;
      return;
    }
    const double history_final = history.back();
    if (history.size() < column.size()) history.resize(column.size(), history_final);
    for (std::size_t i = 0; i < history.size(); ++i)
      history[i] = std::max(history[i], i < column.size() ? column[i] : column.back());
  }

  void apply_preconditioner(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
    if (preconditioner_ == Preconditioner::incomplete_cholesky)
      z = ic_.solve(r);
    else
      z = inverse_diagonal_.cwiseProduct(r);
  }

  // Returns the iterations; x starts at 0.
  int pcg(const SparseMatrix& A, const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x,
          const SolverOptions& options, bool estimate, SolveReport& report) {
    // A is symmetric: its column-major storage read row-major is A itself,
    // and the row-major product (a gather) is the faster one.
    const SparseMatrixTransposeView A_rows(A.cols(), A.rows(), A.nonZeros(), A.outerIndexPtr(), A.innerIndexPtr(),
                                           A.valuePtr());
    const Eigen::Index n = b.size();
    const int max_iterations = options.cg_max_iterations > 0 ? options.cg_max_iterations : static_cast<int>(2 * n);
    const double b_norm = b.norm();
    x.setZero();
    column_history_.assign(1, b_norm == 0 ? 0.0 : 1.0);  // x₀ = 0: r₀ = b
    if (b_norm == 0) return 0;
    const double target = options.cg_tolerance * b_norm;
    r_ = b;
    apply_preconditioner(r_, z_);
    p_ = z_;
    double rz = r_.dot(z_);
    std::vector<double> alphas, betas;
    double r_norm = b_norm;
    int k = 0;
    while (r_norm > target) {
      if (k == max_iterations) {
        std::ostringstream message;
        message << "cg (" << to_string(preconditioner_) << " preconditioner) did not converge: relative residual "
                << r_norm / b_norm << " after " << k << " iterations (tolerance " << options.cg_tolerance
                << ", cg_max_iterations " << max_iterations << ")";
        throw SolverError(message.str());
      }
      q_.noalias() = A_rows * p_;
      const double pq = p_.dot(q_);
      if (!(pq > 0)) {
        std::ostringstream message;
        message << "cg: breakdown at iteration " << k << ": pᵀAp = " << pq
                << " is not positive, the matrix is not positive definite";
        throw SolverError(message.str());
      }
      const double alpha = rz / pq;
      x += alpha * p_;
      r_ -= alpha * q_;
      r_norm = r_.norm();
      column_history_.push_back(r_norm / b_norm);
      apply_preconditioner(r_, z_);
      const double rz_next = r_.dot(z_);
      const double beta = rz_next / rz;
      rz = rz_next;
      p_ = z_ + beta * p_;
      ++k;
      if (estimate) {
        alphas.push_back(alpha);
        betas.push_back(beta);
      }
    }
    if (estimate && !alphas.empty()) report.condition_estimate = lanczos_condition(alphas, betas);
    return k;
  }

  // The Lanczos tridiagonal T of the preconditioned operator from the CG
  // coefficients: T_jj = 1/α_j + β_{j−1}/α_{j−1}, T_j,j+1 = √β_j / α_j;
  // its extreme eigenvalues approximate those of M⁻¹A (from inside).
  static double lanczos_condition(const std::vector<double>& alphas, const std::vector<double>& betas) {
    const auto m = static_cast<Eigen::Index>(alphas.size());
    Eigen::VectorXd diagonal(m), off(std::max<Eigen::Index>(m - 1, 0));
    for (Eigen::Index j = 0; j < m; ++j) {
      diagonal[j] = 1 / alphas[j] + (j > 0 ? betas[j - 1] / alphas[j - 1] : 0.0);
      if (j + 1 < m) off[j] = std::sqrt(betas[j]) / alphas[j];
    }
    if (m == 1) return 1;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
    eigen.computeFromTridiagonal(diagonal, off, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& lambda = eigen.eigenvalues();
    return lambda[0] > 0 ? lambda[m - 1] / lambda[0] : std::numeric_limits<double>::infinity();
  }

  Preconditioner preconditioner_ = Preconditioner::diagonal;
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> ic_;
  Eigen::VectorXd inverse_diagonal_;
  Eigen::VectorXd r_, z_, p_, q_;  // reused across solves
  std::vector<double> column_history_;  // ‖r_k‖/‖b‖ of the column being solved
  bool first_solve_ = true;
};

}  // namespace

std::unique_ptr<LinearSolver::Backend> make_ldlt_backend() { return std::make_unique<LdltBackend>(); }
std::unique_ptr<LinearSolver::Backend> make_cg_backend() { return std::make_unique<CgBackend>(); }

}  // namespace dec::solvers
