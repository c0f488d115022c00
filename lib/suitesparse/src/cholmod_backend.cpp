// CHOLMOD supernodal Cholesky through its C API with SuiteSparse_long
// indices (cholmod_l_*): the failing column of a matrix that is not
// positive definite is not reachable through
// Eigen's CholmodSupport. The solve reuses CHOLMOD's workspace
// (cholmod_l_solve2) across calls: fresh memory is slow here (build notes).

#include "cholmod_views.hpp"

#include <dec/error.hpp>

#include <string>

namespace dec::solvers {
namespace {

class CholmodBackend final : public LinearSolver::Backend {
 public:
  CholmodBackend() {
    cholmod_l_start(&common_);
    common_.print = 0;  // errors become exceptions below, not stderr lines
  }
  ~CholmodBackend() override {
    cholmod_l_free_dense(&X_, &common_);
    cholmod_l_free_dense(&Y_, &common_);
    cholmod_l_free_dense(&E_, &common_);
    cholmod_l_free_factor(&L_, &common_);
    cholmod_l_finish(&common_);
  }

  void factor(const SparseMatrix& A, const SolverOptions&, SolveReport& report) override {
    LongIndexCopy index(A);
    cholmod_sparse view = cholmod_view(A, index, -1);  // symmetric, lower triangle used

    L_ = cholmod_l_analyze(&view, &common_);
    if (!L_ || common_.status < CHOLMOD_OK)
      throw SolverError("cholmod: symbolic analysis failed (status " + std::to_string(common_.status) +
                        (common_.status == CHOLMOD_OUT_OF_MEMORY ? ", out of memory" : "") + ")");
    const double predicted_lnz = common_.lnz;
    cholmod_l_factorize(&view, L_, &common_);
    if (common_.status == CHOLMOD_NOT_POSDEF) {
      // L->minor is the step (in the fill-reducing order) where the pivot
      // was not positive; Perm maps it to A's column.
      const auto* perm = static_cast<const long*>(L_->Perm);
      const long step = static_cast<long>(L_->minor);
      const long column = perm && step < A.cols() ? perm[step] : step;
      throw SolverError("cholmod: the matrix is not positive definite: the pivot of column " + std::to_string(column) +
                        " (elimination step " + std::to_string(step) + " of " + std::to_string(A.cols()) +
                        ") is not positive; for a symmetric indefinite matrix use umfpack or ldlt "
                        "(MatrixKind::symmetric_indefinite)");
    }
    if (common_.status < CHOLMOD_OK)
      throw SolverError("cholmod: numeric factorisation failed (status " + std::to_string(common_.status) +
                        (common_.status == CHOLMOD_OUT_OF_MEMORY
                             ? ", out of memory; predicted nnz(L) = " + std::to_string(predicted_lnz) + ")"
                             : ")"));
    report.nnz_factor = static_cast<long long>(common_.lnz);
    report.rank = A.rows();
  }

  void solve(const SparseMatrix&, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
             const SolverOptions&, SolveReport&) override {
    Eigen::MatrixXd rhs = B;  // contiguous column-major copy
    cholmod_dense b = cholmod_view(rhs);
    if (!cholmod_l_solve2(CHOLMOD_A, L_, &b, nullptr, &X_, nullptr, &Y_, &E_, &common_) ||
        common_.status < CHOLMOD_OK)
      throw SolverError("cholmod: solve failed (status " + std::to_string(common_.status) + ")");
    X.resize(rhs.rows(), rhs.cols());
    const auto* x = static_cast<const double*>(X_->x);
    for (Eigen::Index j = 0; j < rhs.cols(); ++j)
      X.col(j) = Eigen::Map<const Eigen::VectorXd>(x + j * static_cast<Eigen::Index>(X_->d), rhs.rows());
  }

 private:
  cholmod_common common_{};
  cholmod_factor* L_ = nullptr;
  cholmod_dense *X_ = nullptr, *Y_ = nullptr, *E_ = nullptr;  // reused by cholmod_l_solve2
};

}  // namespace

std::unique_ptr<LinearSolver::Backend> make_cholmod_backend() { return std::make_unique<CholmodBackend>(); }

}  // namespace dec::solvers
