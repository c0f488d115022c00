// smallest_eigenpairs: shift-invert Lanczos (Spectra) over a LinearSolver
// factor of K − σM. docs/solvers.md, "Eigenproblems".

#include <dec/solvers/eigen.hpp>

#include "backend.hpp"
#include "rayleigh_ritz.hpp"

#include <dec/error.hpp>

#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace dec::solvers {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr const char* who = "smallest_eigenpairs: ";

// ‖A‖∞ (max absolute row sum; = ‖A‖₁ for the symmetric K and M here).
double norm_inf(const SparseMatrix& A) {
  if (A.rows() == 0) return 0;
  const Eigen::VectorXd row_sums = A.cwiseAbs() * Eigen::VectorXd::Ones(A.cols());
  return row_sums.maxCoeff();
}

void check_matrix(const SparseMatrix& A, const char* name) {
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (!std::isfinite(it.value())) {
        std::ostringstream message;
        message << who << name << " has a non-finite entry " << it.value() << " at (" << it.row() << ", "
                << it.col() << ")";
        throw InputError(message.str());
      }
  // K − σM is checked by the LinearSolver, but K and M must each be
  // symmetric for the pencil to have real eigenvalues and M-orthogonal
  // eigenvectors.
  const double asymmetry = max_asymmetry(A);
  const double scale = norm_inf(A);
  if (asymmetry > 1e-12 * scale) {
    std::ostringstream message;
    message << who << name << " must be symmetric, but max |" << name << " − " << name << "ᵀ| = " << asymmetry
            << " > 1e-12 ‖" << name << "‖∞ = " << 1e-12 * scale;
    throw InputError(message.str());
  }
}

// (K − σM)⁻¹ for Spectra (the interface of Spectra::SymShiftInvert):
// set_shift factors (once per σ: every Lanczos run constructs a solver
// that calls it), perform_op solves. With a deflation basis U
// (M-orthonormal) the operator is P (K − σM)⁻¹ Pᵀ with the M-orthogonal
// projector P = I − U UᵀM: Spectra applies it to z = Mx, so Pᵀz = M P x
// and the run sees P(K − σM)⁻¹M P, M-self-adjoint with U in its kernel.
// Spectra calls perform_op through a const reference, hence the mutables.
class ShiftSolve {
 public:
  using Scalar = double;

  ShiftSolve(const SparseMatrix& K, const SparseMatrix& M, Method method, MatrixKind kind,
             const std::function<void(Eigen::Ref<Eigen::VectorXd>)>& projector)
      : K_(K), M_(M), kind_(kind), projector_(projector) {
    SolverOptions options;
    options.method = method;
    solver_ = LinearSolver(options);
  }

  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }

  void set_shift(double sigma) {
    if (solver_.factored() && sigma == factored_shift_) return;
    const SparseMatrix shifted = K_ - sigma * M_;
    try {
      solver_.factor(shifted, kind_);
    } catch (const SolverError& e) {
      std::ostringstream message;
      message << who << "factoring K − σM with σ = " << sigma << " as " << to_string(kind_) << " failed ("
              << e.what() << ")"
              << (kind_ == MatrixKind::spd ? "; K must be positive semidefinite and M positive definite"
                                           : "; σ may be an eigenvalue: move the shift");
      throw SolverError(message.str());
    }
    factored_shift_ = sigma;
  }

  /// U: n × k, M-orthonormal; MU = M·U. Empty: no deflation.
  void deflate(const Eigen::MatrixXd& U, const Eigen::MatrixXd& MU) {
    U_ = U;
    MU_ = MU;
  }

  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> z(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    if (U_.cols() == 0) {
      y = solver_.solve(z);
    } else {
      y = solver_.solve(z - MU_ * (U_.transpose() * z));
      y -= U_ * (MU_.transpose() * y);
    }
    if (projector_) projector_(y);
    solve_seconds_ += solver_.report().solve_seconds;
  }

  const SolveReport& report() const { return solver_.report(); }
  double solve_seconds() const { return solve_seconds_; }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  MatrixKind kind_;
  const std::function<void(Eigen::Ref<Eigen::VectorXd>)>& projector_;
  mutable LinearSolver solver_;
  double factored_shift_ = 0;
  Eigen::MatrixXd U_, MU_;
  mutable double solve_seconds_ = 0;
};

using MassProduct = Spectra::SparseSymMatProd<double>;
using ShiftInvertLanczos = Spectra::SymGEigsShiftSolver<ShiftSolve, MassProduct, Spectra::GEigsMode::ShiftInvert>;

// The Ritz pairs of one Lanczos run that converged.
struct LanczosRun {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  Index requested = 0;
  int restarts = 0;
  long long operator_applications = 0;
};

LanczosRun run_lanczos(ShiftSolve& shift_solve, MassProduct& mass_product, Index nev, Index ncv, double sigma,
                       const EigenOptions& options, const Eigen::MatrixXd& deflated, const Eigen::MatrixXd& M_deflated) {
  ShiftInvertLanczos lanczos(shift_solve, mass_product, nev, ncv, sigma);  // factors K − σM once
  // A fixed pseudo-random start (reproducible), M-orthogonal to the
  // deflated vectors so the Krylov space stays in their complement.
  std::mt19937 generator(20201);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd start(shift_solve.rows());
  for (Eigen::Index i = 0; i < start.size(); ++i) start[i] = uniform(generator);
  if (deflated.cols() > 0) start -= deflated * (M_deflated.transpose() * start);
  if (options.projector) options.projector(start);
  lanczos.init(start.data());
  lanczos.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                  Spectra::SortRule::SmallestAlge);
  LanczosRun run;
  run.values = lanczos.eigenvalues();
  run.vectors = lanczos.eigenvectors();
  run.requested = nev;
  run.restarts = static_cast<int>(lanczos.num_iterations());
  run.operator_applications = lanczos.num_operations();
  return run;
}

[[noreturn]] void throw_not_converged(const LanczosRun& run, const EigenOptions& options, Index ncv, double sigma,
                                      const char* stage) {
  std::ostringstream message;
  message << who << "only " << run.values.size() << " of " << run.requested << " eigenpairs converged" << stage
          << " after " << run.restarts << " restarts (tolerance " << options.tolerance << ", ncv " << ncv
          << ", σ = " << sigma << ")";
  if (run.values.size()) {
    message << "; converged λ:";
    for (Eigen::Index i = 0; i < run.values.size(); ++i) message << ' ' << run.values[i];
  }
  message << "; raise max_iterations or ncv, or loosen the tolerance";
  throw SolverError(message.str());
}

using detail::RitzPairs;

RitzPairs rayleigh_ritz(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& V, Index keep,
                        double sigma) {
  RitzPairs pairs;
  if (!detail::rayleigh_ritz(K, M, V, keep, sigma, pairs))
    throw SolverError(std::string(who) + "the Ritz vectors are linearly dependent in the M-inner product");
  return pairs;
}

double farthest_from(const Eigen::VectorXd& values, double sigma) {
  return (values.array() - sigma).abs().maxCoeff();
}

}  // namespace

double default_shift(const SparseMatrix& K, const SparseMatrix& M) {
  const double scale = K.diagonal().sum() / (M.diagonal().sum() * static_cast<double>(std::max<Index>(K.rows(), 1)));
  return -0.01 * (scale > 0 ? scale : 1.0);
}

EigenResult smallest_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, Index count,
                                const EigenOptions& options) {
  const Clock::time_point start = Clock::now();
  const Index n = K.rows();
  if (K.cols() != n || M.rows() != n || M.cols() != n) {
    std::ostringstream message;
    message << who << "K (" << K.rows() << " × " << K.cols() << ") and M (" << M.rows() << " × " << M.cols()
            << ") must be square and of the same size";
    throw InputError(message.str());
  }
  if (count <= 0 || count >= n) {
    std::ostringstream message;
    message << who << "count = " << count << " must satisfy 1 ≤ count < n = " << n
            << " (the number of rows of K and M; Lanczos needs count < n)";
    throw InputError(message.str());
  }
  const Index ncv = options.ncv > 0 ? options.ncv : std::min<Index>(n, std::max<Index>(2 * count + 1, 20));
  if (ncv <= count || ncv > n) {
    std::ostringstream message;
    message << who << "ncv = " << ncv << " must satisfy count = " << count << " < ncv ≤ n = " << n;
    throw InputError(message.str());
  }
  if (!(options.tolerance > 0) || options.max_iterations <= 0 || options.max_deflation_rounds < 0) {
    std::ostringstream message;
    message << who << "tolerance = " << options.tolerance << " and max_iterations = " << options.max_iterations
            << " must be positive, max_deflation_rounds = " << options.max_deflation_rounds << " ≥ 0";
    throw InputError(message.str());
  }
  if (options.shift && !std::isfinite(*options.shift)) {
    std::ostringstream message;
    message << who << "the shift " << *options.shift << " is not finite";
    throw InputError(message.str());
  }
  check_matrix(K, "K");
  check_matrix(M, "M");
  const Eigen::VectorXd mass_diagonal = M.diagonal();
  for (Index i = 0; i < n; ++i)
    if (!(mass_diagonal[i] > 0)) {
      std::ostringstream message;
      message << who << "M must be positive definite, but M(" << i << ", " << i << ") = " << mass_diagonal[i];
      throw InputError(message.str());
    }

  const double sigma = options.shift ? *options.shift : default_shift(K, M);
  const MatrixKind kind = sigma < 0 ? MatrixKind::spd : MatrixKind::symmetric_indefinite;
  Method method = options.method;
  if (method == Method::automatic) method = kind == MatrixKind::spd ? Method::cholmod : Method::umfpack;
  if (kind != MatrixKind::spd && (method == Method::cholmod || method == Method::cg)) {
    std::ostringstream message;
    message << who << "σ = " << sigma << " ≥ 0 may lie inside the spectrum, so K − σM may be indefinite and "
            << to_string(method) << " (SPD only) cannot factor it; use umfpack or ldlt, or a shift below 0";
    throw InputError(message.str());
  }

  // Spectra's ShiftInvert mode: Lanczos on (K − σM)⁻¹M in the M-inner
  // product; the largest |ν| = 1/|λ − σ| are the λ nearest σ.
  ShiftSolve shift_solve(K, M, method, kind, options.projector);
  MassProduct mass_product(M);
  const Eigen::MatrixXd none(n, 0);
  LanczosRun run = run_lanczos(shift_solve, mass_product, count, ncv, sigma, options, none, none);
  if (run.values.size() < count) throw_not_converged(run, options, ncv, sigma, "");
  EigenResult result;
  result.iterations = run.restarts;
  result.operator_applications = run.operator_applications;
  RitzPairs pairs = rayleigh_ritz(K, M, run.vectors, count, sigma);

  // Single-vector Lanczos sees one vector of each exactly repeated
  // eigenvalue (in exact arithmetic; roundoff brings the others in only
  // slowly): on the icosphere, whose symmetry makes 3-, 4- and 5-fold
  // eigenvalues, it returned λ₁₆ from the next cluster with a copy of λ₁₅
  // missing. Instead of an inertia count (which needs an LDLᵀ with
  // inertia, not what CHOLMOD/UMFPACK give), check by deflation: rerun in
  // the M-orthogonal complement of the pairs found, and merge anything
  // nearer σ than the farthest kept, until a run finds nothing nearer.
  // A check run asks for one pair at first (the nearest remaining is
  // what decides; 138 instead of 310 solves on icosphere(5), count 16) and
  // for twice as many after a round that found some.
  Index check_count = 1;
  for (int round = 0; round < options.max_deflation_rounds; ++round) {
    const Index remaining = n - static_cast<Index>(pairs.vectors.cols());
    if (remaining < 2) break;
    const Index nev = std::min({check_count, count, remaining - 1});
    const Index round_ncv = std::min(remaining, std::max<Index>(2 * nev + 1, 20));
    shift_solve.deflate(pairs.vectors, pairs.M_vectors);
    const LanczosRun check = run_lanczos(shift_solve, mass_product, nev, round_ncv, sigma, options, pairs.vectors,
                                         pairs.M_vectors);
    shift_solve.deflate(none, none);
    result.iterations += check.restarts;
    result.operator_applications += check.operator_applications;
    ++result.deflation_rounds;
    if (check.values.size() == 0) throw_not_converged(check, options, round_ncv, sigma, " in a deflated check");
    const double farthest = farthest_from(pairs.values, sigma);
    std::vector<Eigen::Index> nearer;
    for (Eigen::Index j = 0; j < check.values.size(); ++j)
      if (std::abs(check.values[j] - sigma) < farthest * (1 - 1e-8)) nearer.push_back(j);
    if (nearer.empty()) {
      result.verified = true;
      break;
    }
    Eigen::MatrixXd candidates(n, pairs.vectors.cols() + static_cast<Eigen::Index>(nearer.size()));
    candidates.leftCols(pairs.vectors.cols()) = pairs.vectors;
    for (std::size_t j = 0; j < nearer.size(); ++j)
      candidates.col(pairs.vectors.cols() + static_cast<Eigen::Index>(j)) = check.vectors.col(nearer[j]);
    pairs = rayleigh_ritz(K, M, candidates, count, sigma);
    check_count *= 2;
  }

  result.eigenvalues = pairs.values;
  result.eigenvectors = pairs.vectors;
  const Eigen::MatrixXd& KU = pairs.K_vectors;
  const Eigen::MatrixXd& MU = pairs.M_vectors;
  const double K_norm = norm_inf(K), M_norm = norm_inf(M);
  result.relative_residuals.resize(count);
  for (Index j = 0; j < count; ++j) {
    const double lambda = result.eigenvalues[j];
    const double denominator = (K_norm + std::abs(lambda) * M_norm) * result.eigenvectors.col(j).norm();
    const double residual = (KU.col(j) - lambda * MU.col(j)).norm();
    result.relative_residuals[j] = denominator > 0 ? residual / denominator : residual;
    (lambda < sigma ? result.count_below_shift : result.count_above_shift) += 1;
  }
  result.shift = sigma;
  result.factorization = shift_solve.report();
  result.factor_seconds = result.factorization.factor_seconds;
  result.solve_seconds = shift_solve.solve_seconds();
  result.total_seconds = seconds_since(start);
  return result;
}

}  // namespace dec::solvers
