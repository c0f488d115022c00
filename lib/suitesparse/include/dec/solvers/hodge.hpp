#pragma once
/// @file hodge.hpp
/// Discrete harmonic forms and the Hodge decomposition of primal
/// k-cochains (docs/solvers.md, "Harmonic forms and the Hodge
/// decomposition").
///
/// Inner product on k-cochains: ⟨α, β⟩_W = αᵀ W_k β, with W_k either the
/// diagonal circumcentric star ⋆_k (Geometry::hodge_star_matrix) or the
/// Whitney mass matrix M_k (whitney_mass_matrix). Harmonic k-cochains are
///
///   ℋ^k = ker d_k ∩ ker(d_{k−1}ᵀ W_k),
///
/// closed and W-co-closed; ℋ^k ≅ H^k (de Rham / simplicial cohomology), so
/// dim ℋ^k is the Betti number b_k. They are computed as the kernel of
///
///   L = d_kᵀ E d_k + (W_k d_{k−1}) D (W_k d_{k−1})ᵀ,   L u = λ W_k u,
///
/// which is ℋ^k for any positive definite E and positive diagonal D. With
/// E = ⋆_{k+1}, D = ⋆_{k−1}⁻¹ (both positive) L is exactly the weak Hodge
/// Laplacian ⋆_k Δ_k; where a star has zero or negative entries, or for the
/// Galerkin star, a positive stand-in with the same scaling is used (see
/// `HarmonicForms::hodge_laplacian`): the kernel does not change, only the
/// eigenvalues above it.
///
/// Boundary conditions: `natural` works on all cochains, the absolute
/// cohomology H^k(M) (harmonic fields with zero normal component, weakly);
/// `dirichlet` on relative cochains, those vanishing on the boundary
/// simplices (SimplicialComplex::on_boundary), i.e. H^k(M, ∂M), which for an
/// orientable n-manifold with boundary has dimension b_{n−k} (Lefschetz
/// duality). The boundary subcomplex is closed under faces, so d maps
/// relative cochains to relative cochains: rows and columns of every
/// operator are restricted to the interior simplices of their degree. On a
/// complex without boundary the two agree.

#include <dec/geometry.hpp>
#include <dec/solvers/eigen.hpp>
#include <dec/solvers/linear_solver.hpp>

#include <Eigen/Core>

#include <string>

namespace dec::solvers {

enum class BoundaryCondition {
  natural,    ///< all k-cochains: absolute cohomology H^k(M)
  dirichlet,  ///< cochains vanishing on boundary k-simplices: relative H^k(M, ∂M)
};

enum class StarKind {
  diagonal,  ///< W_k = ⋆_k, the circumcentric diagonal star; needs every entry on the unknowns > 0
  galerkin,  ///< W_k = M_k, the Whitney mass matrix; always symmetric positive definite
};

/// "natural", "dirichlet".
const char* to_string(BoundaryCondition boundary);
/// "diagonal", "galerkin".
const char* to_string(StarKind star);
/// Inverses of to_string. @throws InputError listing the names.
BoundaryCondition boundary_condition_from_name(const std::string& name);
StarKind star_kind_from_name(const std::string& name);

struct HarmonicOptions {
  BoundaryCondition boundary = BoundaryCondition::natural;
  StarKind star = StarKind::diagonal;
  /// An eigenvalue λ of L u = λ W u is in the kernel when
  /// λ ≤ kernel_tolerance · scale, scale = trace(L)/trace(W) (the mean
  /// eigenvalue: ~h⁻² for a mesh of size h).
  double kernel_tolerance = 1e-8;
  /// Refuse (SolverError) more harmonic forms than this: the number of
  /// eigenpairs asked for doubles from 4 until one lies above the
  /// threshold, at most max_forms + 1.
  int max_forms = 64;
  /// Problems with at most this many unknowns are solved densely
  /// (Eigen::GeneralizedSelfAdjointEigenSolver, every eigenpair; ~10 ms at
  /// 200), as are those too small for the Lanczos basis (2·count + 1 >
  /// unknowns). 0: Lanczos whenever it fits.
  Index dense_max_unknowns = 200;
  /// The shift-invert Lanczos (smallest_eigenpairs) for larger problems;
  /// its default shift lies just below 0, so CHOLMOD factors L − σW.
  EigenOptions eigen;
};

struct HarmonicForms {
  int degree = 0;
  BoundaryCondition boundary = BoundaryCondition::natural;
  StarKind star = StarKind::diagonal;
  /// #F_k × b: a W_k-orthonormal basis of ℋ^k (formsᵀ W_k forms = I), one
  /// k-cochain a column, in the complex's k-simplex numbering; rows of
  /// boundary simplices are exactly zero for dirichlet.
  Eigen::MatrixXd forms;
  /// The smallest eigenvalues of L u = λ W u computed, ascending: the b in
  /// the kernel (≈ 0) and at least one above it (unless every unknown is
  /// harmonic).
  Eigen::VectorXd eigenvalues;
  /// trace(L) / trace(W_k): the unit of the eigenvalues (0 when L = 0).
  double scale = 0;
  /// max |λ| over the kernel / the smallest eigenvalue above it (0 when b = 0
  /// or nothing lies above): ≪ 1 when the count is trustworthy.
  double gap = 0;
  /// max over the forms of ‖d_k h‖∞ / ‖|d_k| |h|‖∞: the largest sum of a
  /// (k+1)-simplex's boundary values relative to the sum of their sizes
  /// (0 exactly closed, ~1e-16 round-off, 1 no cancellation at all);
  /// 0 for k = n.
  double closed_residual = 0;
  /// The same for d_{k−1}ᵀ W_k h (rows of interior (k−1)-simplices only for
  /// dirichlet): ‖d_{k−1}ᵀ W_k h‖∞ / ‖|d_{k−1}ᵀ| |W_k| |h|‖∞; 0 for k = 0.
  double coclosed_residual = 0;
  /// Size of the eigenproblem: #F_k (natural) or the interior k-simplices.
  Index unknowns = 0;
  /// Solved densely (else by shift-invert Lanczos).
  bool dense = false;
  /// L is exactly the weak Hodge Laplacian ⋆_k Δ_k (diagonal star, ⋆_{k+1}
  /// and ⋆_{k−1} positive on the unknowns), so `eigenvalues` are Δ_k's.
  /// False when a stand-in was used: E = mean|⋆_{k+1}|·I or
  /// D = I / mean|⋆_{k−1}| where that star has zero/negative entries;
  /// for galerkin E = M_{k+1}, D = diag(M_{k−1})⁻¹ (M_{k−1}⁻¹ is dense).
  bool hodge_laplacian = false;
  /// Dense, or the Lanczos' deflated check found no missed eigenvalue
  /// (EigenResult::verified); false only with eigen.max_deflation_rounds = 0.
  bool verified = false;
  double seconds = 0;

  Index count() const { return static_cast<Index>(forms.cols()); }  ///< b
};

/// The harmonic k-cochains of `geometry`'s complex, 0 ≤ k ≤ n, as the kernel
/// of L (file comment). k = 0 has no second term, k = n no first term.
/// No unknown (every k-simplex on the boundary, dirichlet) gives b = 0.
/// @throws InputError for k outside 0..n, bad options, or, for the diagonal
///         star, entries of ⋆_k on the unknowns that are zero or negative
///         (naming the counts and a simplex; ⋆_k is then no inner product:
///         use StarKind::galerkin). Zeros in ⋆_{k±1} are not refused (the
///         stand-ins above).
/// @throws SolverError when more than max_forms eigenvalues are below the
///         threshold, when the Lanczos run fails, or when its deflated check
///         ran out of rounds before confirming the count.
HarmonicForms harmonic_forms(const Geometry& geometry, int k, const HarmonicOptions& options = {});

/// The harmonic options choose the boundary condition and the inner
/// product of the whole decomposition (star must be diagonal); `solver`
/// solves the two potentials.
struct HodgeOptions : HarmonicOptions {
  /// The normal equations are singular but consistent: only Method::cg
  /// (automatic: cg with cg_tolerance ≤ 1e-12) and Method::spqr (a basic
  /// least-squares solution) are accepted. The constant-kernel check is
  /// switched off for them (their kernels are the closed cochains).
  /// A right-hand side r = Bᵀ W ω is known only to round-off of its terms
  /// t = |Bᵀ| |W| |ω|, so CG stops at ‖residual‖₂ ≤ cg_tolerance · ‖t‖₂ (not
  /// · ‖r‖₂), a solve reaching only > 1e-8 · ‖t‖₂ is an error, and
  /// ‖r‖₂ ≤ cg_tolerance · ‖t‖₂ (e.g. the coexact part of an exact ω) is
  /// round-off: that part is 0 without a solve.
  SolverOptions solver;
};

struct HodgeDecomposition {
  /// #F_k each, ω = exact + coexact + harmonic, mutually W_k-orthogonal.
  Eigen::VectorXd exact, coexact, harmonic;
  /// (k−1)-cochain a with exact = d_{k−1} a (#F_{k−1}; empty for k = 0),
  /// a W-least-squares solution: unique up to closed (k−1)-cochains.
  Eigen::VectorXd potential;
  /// (k+1)-cochain b with coexact = ⋆_k⁻¹ d_kᵀ b (#F_{k+1}; empty for k = n);
  /// for dirichlet on the interior k-simplices (the relative complex's
  /// adjoint), coexact being 0 on the boundary ones.
  Eigen::VectorXd copotential;
  /// harmonic = forms · harmonic_coefficients, the coefficients ⟨h_i, ω⟩_W.
  Eigen::VectorXd harmonic_coefficients;
  HarmonicForms harmonic_basis;
  /// ‖ω − (exact + coexact + harmonic)‖_W / ‖ω‖_W (0 for ω = 0).
  double reconstruction_error = 0;
  /// |⟨x, y⟩_W| / ‖ω‖²_W for each pair of parts: relative to the input, not
  /// to ‖x‖‖y‖, since a part at solver-noise level (the coexact part of an
  /// exact ω) has no meaningful angle; bounded by the solvers' accuracy.
  double orthogonality_exact_coexact = 0, orthogonality_exact_harmonic = 0, orthogonality_coexact_harmonic = 0;
  /// The two singular solves (method, iterations, relative_residual
  /// ‖Ax − r‖₂/‖r‖₂); default-constructed when a part has no potential
  /// (k = 0, k = n); iterations 0 and relative_residual 1 when r was
  /// round-off and not solved (HodgeOptions::solver).
  SolveReport exact_solve, coexact_solve;
  double seconds = 0;
};

/// ω = d a + ⋆_k⁻¹ d_kᵀ b + h, each part computed on its own:
/// - exact = d_{k−1} a, a minimising ‖ω − d a‖_W:
///   d_{k−1}ᵀ ⋆_k d_{k−1} a = d_{k−1}ᵀ ⋆_k ω;
/// - coexact = ⋆_k⁻¹ d_kᵀ b, with d_k ⋆_k⁻¹ d_kᵀ b = d_k ω;
/// - harmonic = Σ_i h_i ⟨h_i, ω⟩_W over harmonic_forms(geometry, k, options).
/// For dirichlet every cochain is relative: ω must vanish on the boundary
/// k-simplices, and a, b vanish on boundary (k∓1)-simplices.
/// @param[in] omega  #F_k values of a primal k-cochain
/// @throws InputError for k outside 0..n, a wrong length or a non-finite ω,
///         ω nonzero on a boundary simplex (dirichlet), StarKind::galerkin
///         (the coexact part needs W_k⁻¹, dense for a mass matrix), a ⋆_k
///         with zero/negative entries on the unknowns, or a method other
///         than automatic, cg, spqr.
/// @throws SolverError when a solve fails or leaves a residual above
///         1e-8 · ‖t‖₂ (HodgeOptions::solver); and whatever harmonic_forms
///         throws.
HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HodgeOptions& options = {});

}  // namespace dec::solvers
