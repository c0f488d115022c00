// UMFPACK LU with SuiteSparse_long indices (umfpack_dl_*) and METIS
// ordering: with int indices it ran out of memory at 250k 3D unknowns,
// and METIS was 4.7x faster than AMD there (build notes). The C API is
// used directly for the singular-matrix status and the rcond estimate;
// the solve reuses its workspace (umfpack_dl_wsolve).

#include "backend.hpp"

#include <umfpack.h>

#include <cmath>
#include <limits>
#include <string>

namespace dec::solvers {
namespace {

class UmfpackBackend final : public LinearSolver::Backend {
 public:
  UmfpackBackend() {
    umfpack_dl_defaults(control_);
    control_[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS;
  }
  ~UmfpackBackend() override {
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
  }

  void factor(const SparseMatrix& A, const SolverOptions&, SolveReport& report) override {
    index_ = std::make_unique<LongIndexCopy>(A);
    values_.assign(A.valuePtr(), A.valuePtr() + A.nonZeros());  // kept: iterative refinement reads A
    const long n = A.rows();
    void* symbolic = nullptr;
    long status = umfpack_dl_symbolic(n, n, index_->outer.data(), index_->inner.data(), values_.data(), &symbolic,
                                      control_, info_);
    if (status != UMFPACK_OK) throw SolverError("umfpack: symbolic analysis failed: " + describe(status));
    status = umfpack_dl_numeric(index_->outer.data(), index_->inner.data(), values_.data(), symbolic, &numeric_,
                                control_, info_);
    umfpack_dl_free_symbolic(&symbolic);
    if (status == UMFPACK_WARNING_singular_matrix)
      throw SolverError("umfpack: the matrix is singular (a zero pivot in U; rcond = " +
                        std::to_string(info_[UMFPACK_RCOND]) +
                        "); fix its kernel (e.g. a Dirichlet value) or use spqr for a least-squares solution");
    if (status != UMFPACK_OK) throw SolverError("umfpack: numeric factorisation failed: " + describe(status));
    report.nnz_factor = static_cast<long long>(info_[UMFPACK_LNZ] + info_[UMFPACK_UNZ]);
    report.rank = A.rows();
    work_index_.resize(static_cast<size_t>(n));
    work_.resize(static_cast<size_t>(5 * n));  // 5n: with iterative refinement
  }

  bool solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    x.resize(b.size());
    const long status = umfpack_dl_wsolve(UMFPACK_At, index_->outer.data(), index_->inner.data(), values_.data(),
                                          x.data(), b.data(), numeric_, control_, info_, work_index_.data(),
                                          work_.data());
    return status == UMFPACK_OK;
  }

  void solve(const SparseMatrix&, const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::MatrixXd& X,
             const SolverOptions&, SolveReport&) override {
    X.resize(B.rows(), B.cols());
    Eigen::VectorXd column;
    for (Eigen::Index j = 0; j < B.cols(); ++j) {
      column = B.col(j);
      const long status = umfpack_dl_wsolve(UMFPACK_A, index_->outer.data(), index_->inner.data(), values_.data(),
                                            X.col(j).data(), column.data(), numeric_, control_, info_,
                                            work_index_.data(), work_.data());
      if (status != UMFPACK_OK) throw SolverError("umfpack: solve failed: " + describe(status));
    }
  }

 private:
  static std::string describe(long status) {
    switch (status) {
      case UMFPACK_ERROR_out_of_memory: return "out of memory";
      case UMFPACK_ERROR_invalid_matrix: return "invalid matrix";
      case UMFPACK_WARNING_singular_matrix: return "singular matrix";
      default: return "status " + std::to_string(status);
    }
  }

  double control_[UMFPACK_CONTROL];
  double info_[UMFPACK_INFO];
  std::unique_ptr<LongIndexCopy> index_;
  std::vector<double> values_;
  void* numeric_ = nullptr;
  std::vector<long> work_index_;
  std::vector<double> work_;
};

}  // namespace

std::unique_ptr<LinearSolver::Backend> make_umfpack_backend() { return std::make_unique<UmfpackBackend>(); }

}  // namespace dec::solvers
