#pragma once
/// @file eigen.hpp
/// The generalized symmetric eigenproblem K u = λ M u near a shift σ, by
/// shift-invert Lanczos (Spectra's SymGEigsShiftSolver, GEigsMode::
/// ShiftInvert: Lanczos on (K − σM)⁻¹M in the M-inner product, ν = 1/(λ − σ);
/// Ericsson & Ruhe, Math. Comp. 35 (1980)), with K − σM factored once by a
/// LinearSolver (docs/solvers.md, "Eigenproblems").
///
/// K: n × n symmetric positive semidefinite, e.g. the DEC stiffness
/// d0ᵀ ⋆1 d0 = Geometry::weak_laplacian(0). M: n × n symmetric positive
/// definite, e.g. Geometry::hodge_star_matrix(0) (lumped) or a Galerkin
/// mass matrix. Both triangles stored.
///
/// The shift decides the factorisation: σ < 0 makes K − σM SPD (K PSD, M
/// SPD), factored as MatrixKind::spd (CHOLMOD by default); σ ≥ 0 may lie
/// inside the spectrum, so K − σM is factored as
/// MatrixKind::symmetric_indefinite (UMFPACK by default, or LDLᵀ), never
/// CHOLMOD.
///
/// No inertia (Sylvester) count is made: the check against missed
/// eigenvalues is a deflated rerun (EigenOptions::max_deflation_rounds).

#include <dec/solvers/linear_solver.hpp>

#include <Eigen/Core>

#include <functional>
#include <optional>

namespace dec::solvers {

struct EigenOptions {
  /// σ. Unset: −0.01 · trace(K)/(trace(M)·n), slightly below the spectrum
  /// (for a surface mesh trace(K)/trace(M) ~ h⁻² ~ n, so this is O(1)·0.01
  /// in the units of λ; 1 if trace(K) = 0).
  std::optional<double> shift;
  /// Spectra's test on the transformed eigenvalue: a Ritz pair converges
  /// when its residual estimate ≤ tolerance · max(ε^⅔, |ν|).
  double tolerance = 1e-10;
  /// Implicit restarts of the Lanczos factorisation before giving up.
  int max_iterations = 1000;
  /// Lanczos basis size, count < ncv ≤ n; 0 = min(n, max(2·count + 1, 20)).
  Index ncv = 0;
  /// Factorisation of K − σM. automatic: cholmod for σ < 0, umfpack for
  /// σ ≥ 0. cholmod and cg are refused (InputError) for σ ≥ 0.
  Method method = Method::automatic;
  /// Single-vector Lanczos can miss copies of an exactly repeated
  /// eigenvalue (symmetric meshes have them). After the first run, up to
  /// this many further runs in the M-orthogonal complement of the pairs
  /// found check for eigenvalues nearer σ than the farthest one kept and
  /// merge them (Rayleigh–Ritz). A check asks for 1 pair, then twice as
  /// many after each round that found some; the last round finds none.
  /// 0 = no check (about half the solves for count 16 on an icosphere).
  int max_deflation_rounds = 8;
  /// A constraint on the eigenvectors: an M-orthogonal projector P onto
  /// the subspace searched, applied in place (x ← Px). When set, the
  /// start vector and every result of (K − σM)⁻¹ are projected, so the
  /// Lanczos run sees P(K − σM)⁻¹M on range(P), which is M-self-adjoint
  /// there; eigenpairs whose vectors are M-orthogonal to range(P) (a
  /// known null space, e.g. the gradients of a Maxwell cavity) never
  /// appear. In exact arithmetic (K − σM)⁻¹M keeps range(P) invariant
  /// when range(P)'s M-orthogonal complement is spanned by eigenvectors;
  /// projecting every step removes the roundoff that would leak back.
  /// Empty: no constraint.
  std::function<void(Eigen::Ref<Eigen::VectorXd>)> projector;
};

struct EigenResult {
  /// The `count` eigenvalues nearest σ, ascending (for the default σ: the
  /// smallest).
  Eigen::VectorXd eigenvalues;
  /// n × count, column j belongs to eigenvalue j; M-orthonormal
  /// (UᵀMU = I to roundoff: a final Rayleigh–Ritz step in the span of the
  /// Ritz vectors).
  Eigen::MatrixXd eigenvectors;
  /// Per pair ‖Ku − λMu‖₂ / ((‖K‖∞ + |λ|‖M‖∞) ‖u‖₂): the backward error of
  /// the pair (‖·‖∞ ≥ ‖·‖₂ for a symmetric matrix).
  Eigen::VectorXd relative_residuals;
  double shift = 0;  ///< σ used
  /// The factorisation of K − σM (method, kind, factor_seconds, nnz_factor,
  /// relative_residual of the last solve).
  SolveReport factorization;
  int iterations = 0;                   ///< Lanczos restarts, all runs
  long long operator_applications = 0;  ///< solves with K − σM, all runs
  double factor_seconds = 0;          ///< = factorization.factor_seconds
  double solve_seconds = 0;           ///< all solves with K − σM together
  double total_seconds = 0;           ///< the whole call
  /// Deflated check runs made, and whether the last one found nothing
  /// nearer σ (false when max_deflation_rounds ran out or is 0).
  int deflation_rounds = 0;
  bool verified = false;
  /// Set-up of a constraint that an external eigensolver applies itself
  /// (CavityOptions::eigensolver: dec::petsc forms and factors GᵀMG);
  /// 0 for smallest_eigenpairs, whose projector is the caller's.
  double constraint_seconds = 0;
  /// Counts among the *returned* eigenvalues below and above σ. No
  /// inertia (Sylvester) count of K − σM is made, so an eigenvalue the
  /// Lanczos run missed is not detected.
  Index count_below_shift = 0, count_above_shift = 0;
};

/// The default shift of smallest_eigenpairs: −0.01 · trace(K)/(trace(M)·n)
/// (−0.01 if trace(K) = 0), just below the spectrum.
double default_shift(const SparseMatrix& K, const SparseMatrix& M);

/// The `count` eigenpairs of K u = λ M u nearest the shift (by default the
/// smallest ones).
/// @param[in] K  n × n symmetric positive semidefinite
/// @param[in] M  n × n symmetric positive definite
/// @param[in] count  1 ≤ count < n
/// @throws InputError on count ≤ 0 or ≥ n, ncv outside (count, n] (naming
///         the sizes), non-square or differently sized K and M, NaN/Inf
///         entries, an asymmetric K or M, a non-positive diagonal of M, a
///         method that cannot factor K − σM (cholmod/cg with σ ≥ 0).
/// @throws SolverError when K − σM cannot be factored (naming σ) or fewer
///         than `count` pairs converge (naming those that did).
EigenResult smallest_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, Index count,
                                const EigenOptions& options = {});

}  // namespace dec::solvers
