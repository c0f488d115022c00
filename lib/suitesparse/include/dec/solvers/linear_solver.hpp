#pragma once
/// @file linear_solver.hpp
/// Sparse linear solvers behind one small interface (design notes
/// "Looking further": assembly separate from solving, backends behind one
/// interface), docs/solvers.md.
///
/// Backends: CHOLMOD (supernodal Cholesky, SPD), UMFPACK (LU with
/// SuiteSparse_long indices and METIS ordering, any square nonsingular
/// matrix), SPQR (QR, least squares, rank-deficient or rectangular; only
/// when asked), Eigen's SimplicialLDLT (the no-dependency direct
/// fallback, symmetric) and a preconditioned conjugate gradient (SPD).
///
/// Usage: `LinearSolver s(options); s.factor(A, MatrixKind::spd);` then
/// `s.solve(b)` (or `s.solve_many(B)`) any number of times. Every solve computes the relative
/// residual ‖Ax − b‖/‖b‖; a failed factorisation or a non-finite answer
/// is an exception (never a NaN result).
///
/// The header includes no SuiteSparse header: the backends live behind a
/// private implementation.

#include <dec/types.hpp>

#include <Eigen/Core>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dec::solvers {

/// A numerical failure: a matrix that is not positive definite, a singular
/// matrix, a CG run that did not converge, a non-finite answer. The
/// message names the method, the quantity and, where known, the column.
/// (Malformed input — NaN/Inf entries, size mismatches, unknown names —
/// is a dec::InputError instead.)
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Method {
  automatic,  ///< the documented rule, see `choose_method`
  cholmod,    ///< CHOLMOD supernodal LLᵀ (SPD only)
  umfpack,    ///< UMFPACK LU, SuiteSparse_long indices, METIS ordering
  spqr,       ///< SuiteSparseQR: least squares, rank-revealing; only when asked
  cg,         ///< preconditioned conjugate gradient (SPD only)
  ldlt,       ///< Eigen SimplicialLDLT, AMD ordering (symmetric, no pivoting)
};

/// What the caller knows about A. It selects the automatic method and
/// which methods are allowed: cholmod and cg need `spd`, ldlt a
/// symmetric kind; umfpack and spqr take any.
enum class MatrixKind { spd, symmetric_indefinite, general };

/// CG preconditioners: incomplete Cholesky (Eigen::IncompleteCholesky,
/// AMD ordering, diagonal shift when needed) or diagonal (Jacobi).
/// `lumped_schur` is reported only, by hodge_decomposition's matrix-free
/// Schur CG (a CHOLMOD factor of d_k diag(M_k)⁻¹ d_kᵀ, hodge.hpp); it
/// needs the operator's structure, so LinearSolver refuses it.
enum class Preconditioner { incomplete_cholesky, diagonal, lumped_schur };

/// "automatic", "cholmod", "umfpack", "spqr", "cg", "ldlt"; preconditioners
/// "incomplete_cholesky", "diagonal", "lumped_schur".
const char* to_string(Method method);
const char* to_string(MatrixKind kind);
const char* to_string(Preconditioner preconditioner);
/// Inverse of to_string(Method). @throws InputError listing the names.
Method method_from_name(const std::string& name);
/// The methods this build has (all six here), in to_string order.
std::vector<Method> available_methods();

struct SolverOptions {
  Method method = Method::automatic;
  /// CG stops when ‖r‖₂ ≤ cg_tolerance · ‖b‖₂.
  double cg_tolerance = 1e-10;
  /// CG gives up (SolverError) after this many iterations; ≤ 0 means 2n.
  int cg_max_iterations = 0;
  Preconditioner preconditioner = Preconditioner::diagonal;
  /// Fill SolveReport::condition_estimate (see there for what it is).
  bool estimate_condition = false;
  /// Automatic rule: an SPD matrix with at most this many rows is factored
  /// by CHOLMOD, a larger one is solved by CG. 0 = the measured defaults
  /// (see `choose_method`).
  Index direct_max_unknowns = 0;
  /// Before a factorisation that needs a nonsingular matrix (all methods
  /// but spqr), refuse a matrix with the constant in its kernel,
  /// ‖A·1‖∞ ≤ constant_kernel_tolerance · ‖A‖∞ (a pure-Neumann Laplacian),
  /// with a message saying how to fix it. ≤ 0 disables the check.
  double constant_kernel_tolerance = 1e-12;
  /// SPQR's rank tolerance; < 0 = SPQR's default (20·(m+n)·ε·max column norm).
  double spqr_tolerance = -1;
};

/// Defaults of the automatic rule (docs/solvers.md, "The automatic rule"):
/// the sizes up to which CHOLMOD's factor + solve took about a second or
/// less here, for volume-like sparsity (> 10 entries per row: 3D
/// Laplacians have ~14) and for surface-like sparsity (≤ 10: ~7 in 2D).
constexpr Index default_direct_max_unknowns_volume = 30000;
constexpr Index default_direct_max_unknowns_surface = 100000;
constexpr double surface_max_entries_per_row = 10;

/// The automatic rule: spd → cholmod when rows ≤ the threshold, else cg
/// (with SolverOptions::preconditioner, diagonal by default); the
/// threshold is direct_max_unknowns when > 0, else
/// default_direct_max_unknowns_surface when nnz/rows ≤ 10 and
/// default_direct_max_unknowns_volume otherwise. symmetric_indefinite and
/// general → umfpack. SPQR is never chosen automatically.
Method choose_method(MatrixKind kind, Index rows, long long nnz, Index direct_max_unknowns = 0);

struct SolveReport {
  Method method = Method::automatic;  ///< the method used (never automatic after factor)
  MatrixKind kind = MatrixKind::spd;
  Preconditioner preconditioner = Preconditioner::diagonal;  ///< CG only
  double factor_seconds = 0;  ///< symbolic + numeric factorisation (CG: preconditioner set-up)
  double solve_seconds = 0;   ///< the last solve() call
  Index rows = 0, cols = 0;
  long long nnz_A = 0;
  /// Stored entries of the factor(s): nnz(L) (CHOLMOD, LDLT incl. the
  /// diagonal), nnz(L) + nnz(U) (UMFPACK), nnz(R) (SPQR), nnz of the
  /// incomplete factor or n (CG).
  long long nnz_factor = 0;
  int iterations = 0;  ///< CG: the largest count over the last solve's columns
  /// ‖Ax − b‖₂/‖b‖₂ of the last solve (the largest over its columns; 0
  /// when b = 0). For SPQR on an inconsistent system this is the least-
  /// squares residual, not small.
  double relative_residual = 0;
  /// How the last solve converged: entry i is the relative residual after
  /// i steps, the last entry always equal to relative_residual.
  /// - cg: iterations + 1 entries, ‖r_i‖₂/‖b‖₂ from x₀ = 0 (so entry 0 is
  ///   1), r_i the recurrence residual CG updates (it drifts from b − A x_i
  ///   by round-off); the last entry is the true residual recomputed from
  ///   x. Several columns: per i the worst column, a column that stopped
  ///   earlier counting with its final value. Not monotonic in general (CG
  ///   minimises the A⁻¹-norm of the residual, not its 2-norm).
  /// - direct methods: one entry, the residual of the solve.
  /// A b = 0 column has residual 0 throughout. One double per iteration:
  /// always recorded.
  std::vector<double> residual_history;
  /// Only with SolverOptions::estimate_condition, else 0 (not counted in
  /// factor_seconds). Direct methods: κ₁ = ‖A‖₁ ‖A⁻¹‖₁, ‖A⁻¹‖₁ by the
  /// Hager–Higham estimator (LAPACK dlacon) with ≤ 6 solves by the new
  /// factor (Aᵀ solves for a general matrix; spqr on a general matrix, a
  /// rectangular or rank-deficient one: max |Rᵢᵢ| / min |Rᵢᵢ| over the
  /// rank instead). The factors' pivot ratios (CHOLMOD's rcond,
  /// UMFPACK_RCOND) were tried and were 13–19× below κ₂ on Poisson.
  /// cg: λmax/λmin of the Lanczos tridiagonal built from the CG
  /// coefficients of the first solve (Saad, Iterative Methods, §6.7.3):
  /// κ₂ of the *preconditioned* operator, estimated from inside.
  double condition_estimate = 0;
  /// SPQR: numerical rank; others: rows.
  Index rank = 0;
};

class LinearSolver {
 public:
  explicit LinearSolver(SolverOptions options = {});
  ~LinearSolver();
  LinearSolver(LinearSolver&&) noexcept;
  LinearSolver& operator=(LinearSolver&&) noexcept;

  /// Factors A (CG: builds the preconditioner and keeps a copy of A).
  /// A must be square (rectangular only with Method::spqr); for the
  /// symmetric kinds both triangles must be stored.
  /// @throws InputError on NaN/Inf entries, a non-square matrix, a method
  ///         that does not accept `kind` (cholmod/cg need spd).
  /// @throws SolverError when A is not positive definite (CHOLMOD: names
  ///         the column), singular (UMFPACK, LDLT), or has the constant in
  ///         its kernel (see SolverOptions::constant_kernel_tolerance).
  void factor(const SparseMatrix& A, MatrixKind kind);
  /// x with A x = b (SPQR: a basic least-squares solution).
  /// @throws InputError before factor(), on a size mismatch (naming both
  ///         sizes) or NaN/Inf in b. @throws SolverError when CG does not
  ///         converge (naming the residual reached and the iterations) or
  ///         the answer is not finite.
  Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& b);
  /// Several right-hand sides: one column of X per column of B.
  Eigen::MatrixXd solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B);

  bool factored() const;
  const SolveReport& report() const { return report_; }
  const SolverOptions& options() const { return options_; }

  struct Backend;  ///< implementation detail (lib/suitesparse/src)

 private:
  SolverOptions options_;
  SolveReport report_;
  SparseMatrix A_;  ///< kept for the residual
  std::unique_ptr<Backend> backend_;
};

}  // namespace dec::solvers
