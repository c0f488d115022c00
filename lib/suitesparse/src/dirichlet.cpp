// DirichletProblem: boundary values by elimination (dirichlet.hpp).

#include <dec/solvers/dirichlet.hpp>

#include <dec/error.hpp>

#include <cmath>
#include <sstream>

namespace dec::solvers {
namespace {

// Columns `columns` of A restricted to the rows with row_map[i] ≥ 0
// (renumbered to row_map[i]). Rows stay sorted since row_map is monotone
// on the kept rows.
SparseMatrix extract(const SparseMatrix& A, const std::vector<Index>& row_map, Index rows,
                     const std::vector<Index>& columns) {
  std::vector<int> outer(columns.size() + 1, 0);
  std::size_t count = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    for (SparseMatrix::InnerIterator it(A, columns[c]); it; ++it)
      if (row_map[static_cast<std::size_t>(it.row())] >= 0) ++count;
    outer[c + 1] = static_cast<int>(count);
  }
  SparseMatrix S(rows, static_cast<Index>(columns.size()));
  S.resizeNonZeros(static_cast<Index>(count));
  std::copy(outer.begin(), outer.end(), S.outerIndexPtr());
  std::size_t q = 0;
  for (Index column : columns)
    for (SparseMatrix::InnerIterator it(A, column); it; ++it) {
      const Index row = row_map[static_cast<std::size_t>(it.row())];
      if (row < 0) continue;
      S.innerIndexPtr()[q] = row;
      S.valuePtr()[q] = it.value();
      ++q;
    }
  return S;
}

}  // namespace

DirichletProblem::DirichletProblem(const SparseMatrix& A, const std::vector<Index>& constrained,
                                   DirichletOptions options)
    : n_(A.rows()), options_(std::move(options)), constrained_(constrained), solver_(options_.solver) {
  if (A.rows() != A.cols()) {
    std::ostringstream message;
    message << "DirichletProblem: the matrix is " << A.rows() << " × " << A.cols() << ", not square";
    throw InputError(message.str());
  }
  if (!constrained_.empty() && options_.constant_kernel != ConstantKernel::none)
    throw InputError("DirichletProblem: ConstantKernel::pin / mean_zero apply to a pure-Neumann problem only; "
                     "with constrained indices the constant is already fixed");
  if (constrained_.empty() && options_.constant_kernel != ConstantKernel::none) {
    if (options_.pin_index < 0 || options_.pin_index >= n_)
      throw InputError("DirichletProblem: pin_index " + std::to_string(options_.pin_index) + " is outside 0.." +
                       std::to_string(n_ - 1));
    if (!std::isfinite(options_.pin_value)) throw InputError("DirichletProblem: pin_value is not finite");
    if (options_.constant_kernel == ConstantKernel::mean_zero && options_.mean_weights.size() != 0) {
      if (options_.mean_weights.size() != n_)
        throw InputError("DirichletProblem: mean_weights has " + std::to_string(options_.mean_weights.size()) +
                         " entries, the matrix " + std::to_string(n_) + " rows");
      if (!options_.mean_weights.allFinite() || !(options_.mean_weights.sum() > 0))
        throw InputError("DirichletProblem: mean_weights must be finite with a positive sum");
    }
    constrained_.push_back(options_.pin_index);
  }
  std::vector<Index> boundary_map(static_cast<std::size_t>(n_), -1);
  for (std::size_t c = 0; c < constrained_.size(); ++c) {
    const Index i = constrained_[c];
    if (i < 0 || i >= n_)
      throw InputError("DirichletProblem: constrained index " + std::to_string(i) + " is outside 0.." +
                       std::to_string(n_ - 1));
    if (boundary_map[static_cast<std::size_t>(i)] >= 0)
      throw InputError("DirichletProblem: constrained index " + std::to_string(i) + " is listed twice");
    boundary_map[static_cast<std::size_t>(i)] = static_cast<Index>(c);
  }
  if (static_cast<Index>(constrained_.size()) == n_)
    throw InputError("DirichletProblem: every unknown is constrained; nothing to solve");
  std::vector<Index> free_map(static_cast<std::size_t>(n_), -1);
  for (Index i = 0; i < n_; ++i)
    if (boundary_map[static_cast<std::size_t>(i)] < 0) {
      free_map[static_cast<std::size_t>(i)] = static_cast<Index>(free_.size());
      free_.push_back(i);
    }
  SparseMatrix copy;  // only when A is not compressed
  if (!A.isCompressed()) {
    copy = A;
    copy.makeCompressed();
  }
  const SparseMatrix& compressed = A.isCompressed() ? A : copy;
  const auto free_count = static_cast<Index>(free_.size());
  A_II_ = extract(compressed, free_map, free_count, free_);
  A_IB_ = extract(compressed, free_map, free_count, constrained_);
  if (constrained.empty() && options_.constant_kernel != ConstantKernel::none) A_full_ = compressed;
  solver_.factor(A_II_, options_.kind);
  report_ = solver_.report();
}

DirichletProblem::~DirichletProblem() = default;
DirichletProblem::DirichletProblem(DirichletProblem&&) noexcept = default;
DirichletProblem& DirichletProblem::operator=(DirichletProblem&&) noexcept = default;

Eigen::VectorXd DirichletProblem::solve(const Eigen::Ref<const Eigen::VectorXd>& b,
                                        const Eigen::Ref<const Eigen::VectorXd>& values) {
  const Eigen::Map<const Eigen::MatrixXd> B(b.data(), b.size(), 1);
  const Eigen::Map<const Eigen::MatrixXd> G(values.data(), values.size(), 1);
  return solve_many(B, G).col(0);
}

Eigen::MatrixXd DirichletProblem::solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B,
                                        const Eigen::Ref<const Eigen::MatrixXd>& values) {
  const bool pure_neumann = options_.constant_kernel != ConstantKernel::none;
  const auto user_constrained = static_cast<Index>(constrained_.size()) - (pure_neumann ? 1 : 0);
  if (B.rows() != n_) {
    std::ostringstream message;
    message << "DirichletProblem::solve: the right-hand side has " << B.rows() << " rows, the matrix " << n_;
    throw InputError(message.str());
  }
  if (values.rows() != user_constrained || (values.cols() != B.cols() && values.cols() != 1 && user_constrained > 0)) {
    std::ostringstream message;
    message << "DirichletProblem::solve: the boundary values are " << values.rows() << " × " << values.cols()
            << ", expected " << user_constrained << " × " << B.cols() << " (or " << user_constrained << " × 1)";
    throw InputError(message.str());
  }
  if (!values.allFinite()) throw InputError("DirichletProblem::solve: the boundary values have a non-finite entry");
  if (!B.allFinite()) throw InputError("DirichletProblem::solve: the right-hand side has a non-finite entry");
  const Eigen::Index m = B.cols();
  // G: the constrained values, one column per right-hand side.
  Eigen::MatrixXd G(static_cast<Eigen::Index>(constrained_.size()), m);
  for (Eigen::Index j = 0; j < m; ++j) {
    if (user_constrained > 0) G.col(j).head(user_constrained) = values.col(values.cols() == 1 ? 0 : j);
    if (pure_neumann) G(user_constrained, j) = options_.pin_value;
  }
  Eigen::MatrixXd rhs = B;  // the right-hand side whose equations must hold
  if (options_.constant_kernel == ConstantKernel::mean_zero)
    for (Eigen::Index j = 0; j < m; ++j) rhs.col(j).array() -= rhs.col(j).mean();
  Eigen::MatrixXd reduced(static_cast<Eigen::Index>(free_.size()), m);
  for (std::size_t f = 0; f < free_.size(); ++f) reduced.row(static_cast<Eigen::Index>(f)) = rhs.row(free_[f]);
  reduced.noalias() -= A_IB_ * G;
  const Eigen::MatrixXd x_free = solver_.solve_many(reduced);
  Eigen::MatrixXd X(n_, m);
  for (std::size_t f = 0; f < free_.size(); ++f) X.row(free_[f]) = x_free.row(static_cast<Eigen::Index>(f));
  for (std::size_t c = 0; c < constrained_.size(); ++c) X.row(constrained_[c]) = G.row(static_cast<Eigen::Index>(c));
  if (options_.constant_kernel == ConstantKernel::mean_zero)
    for (Eigen::Index j = 0; j < m; ++j) {
      const double mean = options_.mean_weights.size() ? options_.mean_weights.dot(X.col(j)) / options_.mean_weights.sum()
                                                        : X.col(j).mean();
      X.col(j).array() -= mean;
    }
  // Dirichlet: (A x − b)_I is the reduced system's residual, relative to
  // its right-hand side b_I − A_IB g_B. Pure Neumann: every equation must
  // hold, the pinned one included (it shows an incompatible b).
  report_ = solver_.report();
  if (pure_neumann) {
    report_.relative_residual = 0;
    const Eigen::MatrixXd residual = A_full_ * X - rhs;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double b_norm = rhs.col(j).norm();
      if (b_norm > 0) report_.relative_residual = std::max(report_.relative_residual, residual.col(j).norm() / b_norm);
    }
    report_.residual_history.back() = report_.relative_residual;  // it ends at the residual reported
  }
  return X;
}

}  // namespace dec::solvers
