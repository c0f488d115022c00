// SuiteSparseQR: rank-revealing sparse QR for least squares, rectangular
// or rank-deficient systems. Never chosen automatically (build notes: on
// an SPD system at N=32 it took 12 s against CHOLMOD's 0.8 s). The
// solution is SPQR's basic solution x = E (R \ (Qᵀ b)) over the numerical
// rank (as spqr_backslash), not the minimum-norm one.

#include "cholmod_views.hpp"

#include <SuiteSparseQR.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace dec::solvers {
namespace {

class SpqrBackend final : public LinearSolver::Backend {
 public:
  SpqrBackend() {
    cholmod_l_start(&common_);
    common_.print = 0;
  }
  ~SpqrBackend() override {
    if (qr_) SuiteSparseQR_free<double>(&qr_, &common_);
    cholmod_l_finish(&common_);
  }

  void factor(const SparseMatrix& A, const SolverOptions& options, SolveReport& report) override {
    LongIndexCopy index(A);
    cholmod_sparse view = cholmod_view(A, index, 0);  // unsymmetric: both triangles
    const double tol = options.spqr_tolerance >= 0 ? options.spqr_tolerance : SPQR_DEFAULT_TOL;
    qr_ = SuiteSparseQR_factorize<double>(SPQR_ORDERING_DEFAULT, tol, &view, &common_);
    if (!qr_ || common_.status < CHOLMOD_OK)
      throw SolverError("spqr: factorisation failed (status " + std::to_string(common_.status) + ")");
    report.rank = static_cast<Index>(qr_->rank);
    report.nnz_factor = static_cast<long long>(common_.SPQR_istat[0]);  // nnz(R) (upper bound)
    if (options.estimate_condition && (A.rows() != A.cols() || qr_->rank < A.cols())) {
      // Rectangular or rank-deficient: max |Rᵢᵢ| / min |Rᵢᵢ| over the rank
      // (LinearSolver estimates κ₁ with solves otherwise). The factorisation object does not expose R's diagonal: refactor
      // once, returning R, only when asked.
      cholmod_sparse* R = nullptr;
      long* E = nullptr;
      const long rank = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, tol, 0, &view, &R, &E, &common_);
      double lo = std::numeric_limits<double>::infinity(), hi = 0;
      if (R) {
        const auto* p = static_cast<const long*>(R->p);
        const auto* i = static_cast<const long*>(R->i);
        const auto* x = static_cast<const double*>(R->x);
        for (long j = 0; j < std::min<long>(rank, static_cast<long>(R->ncol)); ++j)
          for (long q = p[j]; q < p[j + 1]; ++q)
            if (i[q] == j) {
              lo = std::min(lo, std::abs(x[q]));
              hi = std::max(hi, std::abs(x[q]));
            }
      }
      report.condition_estimate = lo > 0 && hi > 0 ? hi / lo : std::numeric_limits<double>::infinity();
      cholmod_l_free_sparse(&R, &common_);
      if (E) cholmod_l_free(static_cast<size_t>(A.cols()), sizeof(long), E, &common_);
    }
  }

  void solve(const SparseMatrix&, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
             const SolverOptions&, SolveReport&) override {
    Eigen::MatrixXd rhs = B;
    cholmod_dense b = cholmod_view(rhs);
    cholmod_dense* y = SuiteSparseQR_qmult<double>(SPQR_QTX, qr_, &b, &common_);
    cholmod_dense* x = y ? SuiteSparseQR_solve<double>(SPQR_RETX_EQUALS_B, qr_, y, &common_) : nullptr;
    cholmod_l_free_dense(&y, &common_);
    if (!x) throw SolverError("spqr: solve failed (status " + std::to_string(common_.status) + ")");
    X.resize(static_cast<Eigen::Index>(x->nrow), rhs.cols());
    for (Eigen::Index j = 0; j < rhs.cols(); ++j)
      X.col(j) = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x) + j * static_cast<Eigen::Index>(x->d),
                                                   X.rows());
    cholmod_l_free_dense(&x, &common_);
  }

 private:
  cholmod_common common_{};
  SuiteSparseQR_factorization<double>* qr_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver::Backend> make_spqr_backend() { return std::make_unique<SpqrBackend>(); }

}  // namespace dec::solvers
