// LinearSolver: input checks, the automatic rule, timing and the residual
// around the backends (backend.hpp). docs/solvers.md.

#include "backend.hpp"

#include <dec/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace dec::solvers {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr Method all_methods[] = {Method::automatic, Method::cholmod, Method::umfpack,
                                  Method::spqr,      Method::cg,      Method::ldlt};

std::string method_names() {
  std::string names;
  for (Method m : all_methods) names += std::string(names.empty() ? "" : ", ") + to_string(m);
  return names;
}

// Max absolute row sum (‖A‖∞) and ‖A·1‖∞, in one pass over the columns.
void row_sums(const SparseMatrix& A, double& norm_inf, double& ones_inf) {
  Eigen::VectorXd abs_sum = Eigen::VectorXd::Zero(A.rows()), sum = Eigen::VectorXd::Zero(A.rows());
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      abs_sum[it.row()] += std::abs(it.value());
      sum[it.row()] += it.value();
    }
  norm_inf = A.rows() ? abs_sum.maxCoeff() : 0;
  ones_inf = A.rows() ? sum.cwiseAbs().maxCoeff() : 0;
}

void check_finite(const Eigen::Ref<const Eigen::MatrixXd>& B, const char* what) {
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index i = 0; i < B.rows(); ++i)
      if (!std::isfinite(B(i, j))) {
        std::ostringstream message;
        message << "LinearSolver::solve: " << what << " has a non-finite entry " << B(i, j) << " at row " << i;
        if (B.cols() > 1) message << ", column " << j;
        throw InputError(message.str());
      }
}

// ‖A⁻¹‖₁ by Hager's method as refined by Higham (ACM TOMS 14, 1988,
// Algorithm 4.1; LAPACK dlacon): at most five solves with A and Aᵀ, and
// Higham's alternating test vector. A lower estimate, usually within a
// factor of 3 of the truth.
template <class Solve, class SolveTransposed>
double inverse_one_norm(Eigen::Index n, Solve solve, SolveTransposed solve_transposed) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n)), y, z, sign;
  double estimate = 0;
  Eigen::Index previous_j = -1;
  for (int iteration = 0; iteration < 5; ++iteration) {
    y = solve(x);
    const double norm = y.lpNorm<1>();
    if (iteration > 0 && norm <= estimate) break;
    estimate = norm;
    sign = y.unaryExpr([](double v) { return v >= 0 ? 1.0 : -1.0; });
    z = solve_transposed(sign);
    Eigen::Index j = 0;
    const double z_max = z.cwiseAbs().maxCoeff(&j);
    if (iteration > 0 && (z_max <= z.dot(x) || j == previous_j)) break;
    previous_j = j;
    x.setZero();
    x[j] = 1;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    x[i] = (i % 2 ? -1.0 : 1.0) * (1 + static_cast<double>(i) / static_cast<double>(std::max<Eigen::Index>(n - 1, 1)));
  const Eigen::VectorXd alternative = solve(x);
  return std::max(estimate, 2 * alternative.lpNorm<1>() / (3 * static_cast<double>(n)));
}

double one_norm(const SparseMatrix& A) {
  double best = 0;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    double column = 0;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) column += std::abs(it.value());
    best = std::max(best, column);
  }
  return best;
}

}  // namespace

// max |A_ij − A_ji| without forming Aᵀ (no fresh memory: build notes):
// each entry's mirror is found by binary search in its (sorted) column.
double max_asymmetry(const SparseMatrix& A) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* value = A.valuePtr();
  double worst = 0;
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (int q = outer[j]; q < outer[j + 1]; ++q) {
      const int i = inner[q];
      if (i >= j) continue;  // each pair once, from its upper entry; lower-only entries below
      const int* begin = inner + outer[i];
      const int* end = inner + outer[i + 1];
      const int* mirror = std::lower_bound(begin, end, static_cast<int>(j));
      const double other = mirror != end && *mirror == j ? value[mirror - inner] : 0.0;
      worst = std::max(worst, std::abs(value[q] - other));
    }
  // Entries below the diagonal whose mirror is absent.
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (int q = outer[j]; q < outer[j + 1]; ++q) {
      const int i = inner[q];
      if (i <= j) continue;
      const int* begin = inner + outer[i];
      const int* end = inner + outer[i + 1];
      const int* mirror = std::lower_bound(begin, end, static_cast<int>(j));
      if (mirror == end || *mirror != j) worst = std::max(worst, std::abs(value[q]));
    }
  return worst;
}

const char* to_string(Method method) {
  switch (method) {
    case Method::automatic: return "automatic";
    case Method::cholmod: return "cholmod";
    case Method::umfpack: return "umfpack";
    case Method::spqr: return "spqr";
    case Method::cg: return "cg";
    case Method::ldlt: return "ldlt";
  }
  return "?";
}

const char* to_string(MatrixKind kind) {
  switch (kind) {
    case MatrixKind::spd: return "spd";
    case MatrixKind::symmetric_indefinite: return "symmetric_indefinite";
    case MatrixKind::general: return "general";
  }
  return "?";
}

const char* to_string(Preconditioner preconditioner) {
  switch (preconditioner) {
    case Preconditioner::incomplete_cholesky: return "incomplete_cholesky";
    case Preconditioner::diagonal: return "diagonal";
    case Preconditioner::lumped_schur: return "lumped_schur";
  }
  return "?";
}

Method method_from_name(const std::string& name) {
  for (Method m : all_methods)
    if (name == to_string(m)) return m;
  throw InputError("unknown solver method \"" + name + "\" (methods: " + method_names() + ")");
}

std::vector<Method> available_methods() { return {std::begin(all_methods), std::end(all_methods)}; }

Method choose_method(MatrixKind kind, Index rows, long long nnz, Index direct_max_unknowns) {
  if (kind != MatrixKind::spd) return Method::umfpack;
  const bool surface_like = static_cast<double>(nnz) <= surface_max_entries_per_row * static_cast<double>(rows);
  const Index threshold = direct_max_unknowns > 0 ? direct_max_unknowns
                          : surface_like          ? default_direct_max_unknowns_surface
                                                  : default_direct_max_unknowns_volume;
  return rows <= threshold ? Method::cholmod : Method::cg;
}

LinearSolver::LinearSolver(SolverOptions options) : options_(options) {}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

bool LinearSolver::factored() const { return backend_ != nullptr; }

void LinearSolver::factor(const SparseMatrix& A, MatrixKind kind) {
  backend_.reset();
  report_ = SolveReport{};
  const Method method =
      options_.method == Method::automatic ? choose_method(kind, A.rows(), A.nonZeros(), options_.direct_max_unknowns)
                                           : options_.method;
  const std::string who = std::string("LinearSolver::factor (") + to_string(method) + "): ";
  if (A.rows() != A.cols() && method != Method::spqr) {
    std::ostringstream message;
    message << who << "the matrix is " << A.rows() << " × " << A.cols()
            << ", not square (only spqr takes a rectangular matrix)";
    throw InputError(message.str());
  }
  if (A.rows() == 0 || A.cols() == 0) throw InputError(who + "the matrix is empty");
  if (method == Method::cg && options_.preconditioner == Preconditioner::lumped_schur)
    throw InputError(who + "Preconditioner::lumped_schur is the Hodge decomposition's own (it needs d_k and M_k, "
                           "not A): use diagonal or incomplete_cholesky");
  if ((method == Method::cholmod || method == Method::cg) && kind != MatrixKind::spd)
    throw InputError(who + "needs an SPD matrix (MatrixKind::spd), got " + to_string(kind) +
                     "; use umfpack (or ldlt for a symmetric matrix)");
  if (method == Method::ldlt && kind == MatrixKind::general)
    throw InputError(who + "needs a symmetric matrix, got MatrixKind::general; use umfpack");
  A_ = A;
  A_.makeCompressed();
  for (Eigen::Index j = 0; j < A_.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A_, j); it; ++it)
      if (!std::isfinite(it.value())) {
        std::ostringstream message;
        message << who << "the matrix has a non-finite entry " << it.value() << " at (" << it.row() << ", "
                << it.col() << ")";
        throw InputError(message.str());
      }
  double norm_inf = 0, ones_inf = 0;
  row_sums(A_, norm_inf, ones_inf);
  if (kind != MatrixKind::general) {
    // The symmetric backends read one triangle only: an asymmetric matrix
    // declared symmetric would be solved silently wrong.
    const double asymmetry = max_asymmetry(A_);
    if (asymmetry > 1e-12 * norm_inf) {
      std::ostringstream message;
      message << who << "the matrix is declared " << to_string(kind) << " but max |A − Aᵀ| = " << asymmetry
              << " against ‖A‖∞ = " << norm_inf << "; store both triangles, or use MatrixKind::general";
      throw InputError(message.str());
    }
  }
  if (method != Method::spqr && options_.constant_kernel_tolerance > 0 && A_.rows() == A_.cols() &&
      ones_inf <= options_.constant_kernel_tolerance * norm_inf) {
    std::ostringstream message;
    message << who << "singular: the constant is in the kernel (‖A·1‖∞ = " << ones_inf << ", ‖A‖∞ = " << norm_inf
            << "), e.g. a pure-Neumann Laplacian; fix a value (a Dirichlet condition, or "
               "ConstantKernel::pin), solve with the constant removed (ConstantKernel::mean_zero), or use spqr "
               "for a least-squares solution";
    throw SolverError(message.str());
  }
  report_.method = method;
  report_.kind = kind;
  report_.preconditioner = options_.preconditioner;
  report_.rows = A_.rows();
  report_.cols = A_.cols();
  report_.nnz_A = A_.nonZeros();
  std::unique_ptr<Backend> backend;
  switch (method) {
    case Method::cholmod: backend = make_cholmod_backend(); break;
    case Method::umfpack: backend = make_umfpack_backend(); break;
    case Method::spqr: backend = make_spqr_backend(); break;
    case Method::cg: backend = make_cg_backend(); break;
    case Method::ldlt: backend = make_ldlt_backend(); break;
    case Method::automatic: break;
  }
  const auto start = Clock::now();
  backend->factor(A_, options_, report_);
  report_.factor_seconds = seconds_since(start);
  if (options_.estimate_condition && method != Method::cg && report_.rank == A_.cols() && A_.rows() == A_.cols()) {
    // κ₁ = ‖A‖₁ ‖A⁻¹‖₁ with solves by the new factorisation (CG estimates
    // its own, from its coefficients). Aᵀ = A for the symmetric kinds.
    Backend& b = *backend;
    SolveReport scratch = report_;
    const auto solve = [&](const Eigen::VectorXd& v) {
      Eigen::MatrixXd x;
      b.solve(A_, v, x, options_, scratch);
      return Eigen::VectorXd(x.col(0));
    };
    bool transposed_ok = true;
    const auto solve_transposed = [&](const Eigen::VectorXd& v) {
      if (kind != MatrixKind::general) return solve(v);
      Eigen::VectorXd x;
      transposed_ok = transposed_ok && b.solve_transposed(v, x);
      return transposed_ok ? x : Eigen::VectorXd(Eigen::VectorXd::Zero(v.size()));
    };
    const double inverse = inverse_one_norm(A_.rows(), solve, solve_transposed);
    if (transposed_ok) report_.condition_estimate = one_norm(A_) * inverse;
  }
  backend_ = std::move(backend);
}

Eigen::VectorXd LinearSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& b) {
  const Eigen::Map<const Eigen::MatrixXd> B(b.data(), b.size(), 1);
  return solve_many(B).col(0);
}

Eigen::MatrixXd LinearSolver::solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B) {
  if (!backend_) throw InputError("LinearSolver::solve: no matrix has been factored (call factor first)");
  if (B.rows() != A_.rows()) {
    std::ostringstream message;
    message << "LinearSolver::solve: the right-hand side has " << B.rows() << " rows, the matrix " << A_.rows();
    throw InputError(message.str());
  }
  check_finite(B, "the right-hand side");
  Eigen::MatrixXd X;
  report_.residual_history.clear();
  const auto start = Clock::now();
  backend_->solve(A_, B, X, options_, report_);
  report_.solve_seconds = seconds_since(start);
  report_.relative_residual = 0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (!X.col(j).allFinite())
      throw SolverError(std::string(to_string(report_.method)) + ": the solution has non-finite entries" +
                        (B.cols() > 1 ? " (column " + std::to_string(j) + ")" : std::string()) +
                        "; the matrix is singular or too ill-conditioned");
    const double b_norm = B.col(j).norm();
    if (b_norm > 0)
      report_.relative_residual = std::max(report_.relative_residual, (A_ * X.col(j) - B.col(j)).norm() / b_norm);
  }
  // A direct solve is one step; CG's last entry becomes the true residual.
  if (report_.residual_history.empty()) report_.residual_history.push_back(report_.relative_residual);
  else report_.residual_history.back() = report_.relative_residual;
  return X;
}

}  // namespace dec::solvers
