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
/// How many: the dimension of the kernel is not read off the spectrum (a
/// tolerance on λ follows whatever sets the operator's scale, e.g. one
/// sliver whose star entry is 10¹² times the others) but computed exactly
/// from the topology: b_k by integer ranks of a Morse complex
/// (HomotopyOperator::betti_numbers), and for dirichlet the relative Betti
/// number dim H^k(M, ∂M) (`relative_betti_numbers`). The spectrum then only
/// says how well the b computed vectors are separated from the rest
/// (`HarmonicForms::gap`, `reliable`).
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

#include <dec/complex.hpp>
#include <dec/geometry.hpp>
#include <dec/inner_product.hpp>
#include <dec/solvers/eigen.hpp>
#include <dec/solvers/linear_solver.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace dec::solvers {

enum class BoundaryCondition {
  natural,    ///< all k-cochains: absolute cohomology H^k(M)
  dirichlet,  ///< cochains vanishing on boundary k-simplices: relative H^k(M, ∂M)
};

// W_k is one kind of InnerProduct (<dec/inner_product.hpp>), on the
// geometry given: InnerProduct::diagonal (W_k = ⋆_k, the circumcentric
// diagonal star; needs every entry on the unknowns > 0),
// InnerProduct::galerkin (W_k = M_k, the Whitney mass matrix; symmetric
// positive definite in exact arithmetic), or InnerProduct::automatic: per
// degree k, diagonal when ⋆_k is positive on the unknowns of k (no zero,
// Geometry::zero_star_entries, and no negative entry), else galerkin.
// Results record the kind used, never automatic. InnerProduct::intrinsic
// is another complex: compute on Discretization::geometry() and pass the
// kind it chose per degree.

/// "natural", "dirichlet".
const char* to_string(BoundaryCondition boundary);
/// The inverse of to_string. @throws InputError listing the names.
BoundaryCondition boundary_condition_from_name(const std::string& name);

/// The kind W_k of degree k is built from: `star` itself unless automatic,
/// which is diagonal when ⋆_k has no zero and no negative entry on the
/// k-simplices the boundary condition keeps (all for natural, the interior
/// ones for dirichlet), else galerkin. @throws InputError for k outside 0..n
/// and for InnerProduct::intrinsic.
InnerProduct resolve_star(const Geometry& geometry, int k, InnerProduct star, BoundaryCondition boundary);

/// b_0 … b_n of the complex over Q, exactly (integer ranks of the Morse
/// complex of HomotopyOperator): dim H^k(M), the number of natural
/// harmonic k-forms.
std::vector<int> absolute_betti_numbers(const SimplicialComplex& complex);
/// dim H^k(M, ∂M) over Q, k = 0 … n, exactly: the number of dirichlet
/// harmonic k-forms. ∂M is the subcomplex of the boundary (n−1)-simplices
/// (those with one coface) and their faces, as in
/// SimplicialComplex::on_boundary. Computed as the reduced Betti numbers of
/// M ∪ cone(∂M) — one apex vertex a and, for each boundary (n−1)-simplex
/// σ, the n-simplex σ ∪ {a} — whose simplicial chain complex relative to
/// the (contractible) cone is that of (M, ∂M): b_k, minus 1 in degree 0.
/// Without a boundary (or for n = 0) these are the absolute numbers. For
/// an orientable n-manifold they are b_{n−k} (Lefschetz duality), but no
/// manifold or orientability is assumed here.
std::vector<int> relative_betti_numbers(const SimplicialComplex& complex);
/// absolute_betti_numbers (natural) or relative_betti_numbers (dirichlet).
std::vector<int> betti_numbers(const SimplicialComplex& complex, BoundaryCondition boundary);

/// How a harmonic basis is found (HarmonicOptions::method).
enum class HarmonicMethod {
  /// The b smallest eigenpairs of L u = λ W u (file comment), with the gap
  /// to λ_{b+1} as the measure of reliability. Every degree, both boundary
  /// conditions.
  spectral,
  /// Exact representatives of a basis of H^k (natural) or H^k(M, ∂M)
  /// (dirichlet), integer cochains from the homotopy operator's Morse
  /// complex (HomotopyOperator::cocycle_basis, cycle_basis; dirichlet through
  /// M ∪ cone(∂M) as in relative_betti_numbers), made W-co-closed: k = 0:
  /// they already are (the constants of each component; dirichlet: of each
  /// component without boundary); k = 1 < n: h = z − d_0 a with d_0ᵀ W d_0 a
  /// = d_0ᵀ W z (one grounded factor for all b forms); k = n: h = W⁻¹ c for
  /// the (relative) n-cycles c, co-closed exactly since ∂c = 0 (on the
  /// interior (n−1)-simplices). Then W-orthonormalised. No eigen-solve, so
  /// no gap and nothing a sliver's round-off can hide the kernel in:
  /// reliability is the residuals. k ∈ {0, 1, n} only.
  projection,
  /// projection where it applies (k ∈ {0, 1, n}), else spectral.
  automatic,
};

/// "spectral", "projection", "automatic"; and the inverse (InputError).
const char* to_string(HarmonicMethod method);
HarmonicMethod harmonic_method_from_name(const std::string& name);

struct HarmonicOptions {
  BoundaryCondition boundary = BoundaryCondition::natural;
  InnerProduct star = InnerProduct::automatic;
  HarmonicMethod method = HarmonicMethod::automatic;
  /// The computed basis is `reliable` when gap ≤ kernel_tolerance
  /// (HarmonicForms::gap: max|λ| over the b kernel values / λ_{b+1}). The
  /// kernel's computed eigenvalues are round-off of the size of the eigen-
  /// solve's backward error, and the angle between the computed basis and
  /// ℋ^k is about that error over the distance to the rest of the spectrum
  /// (Davis–Kahan), i.e. about `gap`: 1e-8 asks for 8 correct digits. The
  /// number of forms never depends on it (it is b_k, exactly).
  double kernel_tolerance = 1e-8;
  /// Refuse (SolverError, before any eigen-solve) when the Betti number
  /// b exceeds this: b + 1 eigenpairs are computed, densely or by Lanczos.
  int max_forms = 64;
  /// Problems with at most this many unknowns are solved densely
  /// (Eigen::GeneralizedSelfAdjointEigenSolver, every eigenpair; ~10 ms at
  /// 200), as are those too small for the Lanczos basis (2·(b + 1) + 1 >
  /// unknowns). 0: Lanczos whenever it fits.
  Index dense_max_unknowns = 200;
  /// The shift-invert Lanczos (smallest_eigenpairs) for larger problems;
  /// its default shift lies just below 0, so CHOLMOD factors L − σW.
  EigenOptions eigen;
};

struct HarmonicForms {
  int degree = 0;
  BoundaryCondition boundary = BoundaryCondition::natural;
  /// The kind W_k was built from (diagonal or galerkin: automatic resolved,
  /// `resolve_star`).
  InnerProduct star = InnerProduct::diagonal;
  /// #F_k × b: a W_k-orthonormal basis of ℋ^k (formsᵀ W_k forms = I), one
  /// k-cochain a column, in the complex's k-simplex numbering; rows of
  /// boundary simplices are exactly zero for dirichlet.
  Eigen::MatrixXd forms;
  /// b: the exact Betti number the count comes from (b_k natural,
  /// dim H^k(M, ∂M) dirichlet; `betti_numbers`); = count().
  int betti = 0;
  /// spectral or projection (automatic resolved). For projection,
  /// `eigenvalues` is empty, `gap` and `scale` are 0, `dense` false, and
  /// `reliable` means the residuals below are ≤ kernel_tolerance.
  HarmonicMethod method = HarmonicMethod::spectral;
  /// The smallest eigenvalues of L u = λ W u computed, ascending: the b
  /// taken as the kernel and λ_{b+1} above it (b + 1 in all, or b when
  /// every unknown is harmonic).
  Eigen::VectorXd eigenvalues;
  /// trace(L) / trace(W_k): the unit of the eigenvalues (0 when L = 0), for
  /// reports (λ_{b+1}/scale); no count depends on it.
  double scale = 0;
  /// max |λ| over the b kernel values / λ_{b+1} (0 when b = 0 or nothing lies
  /// above; +∞ when λ_{b+1} ≤ 0): the basis's angle to ℋ^k is about this.
  double gap = 0;
  /// gap ≤ HarmonicOptions::kernel_tolerance: the b vectors are the kernel
  /// to that accuracy. False: the spectrum does not separate the kernel
  /// (e.g. round-off from a sliver whose star entries dwarf the others):
  /// the count is still exact, the basis is not to be trusted.
  bool reliable = true;
  /// Only when !reliable (else −1): the k-simplex (complex numbering; for
  /// k = n a top simplex) to look at. Every computed eigenvalue carries
  /// round-off ≥ ε·max_σ L_σσ/W_σσ (the Rayleigh quotient of the unit
  /// cochain on σ). If that floor reaches kernel_tolerance·λ_{b+1}, no
  /// double-precision solve separates the kernel, and this is the stiffest
  /// unknown, argmax L_σσ/W_σσ (on a sliver's vertex, edge, face or the
  /// sliver itself: its entries are ~10¹² times the median). Otherwise λ_{b+1}
  /// is genuinely that small: a non-harmonic vector nearly in the kernel, and
  /// this is where its eigenvector has the largest W-weighted magnitude
  /// W_σσ v_σ².
  Index gap_simplex = -1;
  /// Only when !reliable: one line naming gap, threshold and gap_simplex
  /// (SimplicialComplex::describe), and what to do.
  std::string diagnostic;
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

/// The harmonic k-cochains of `geometry`'s complex, 0 ≤ k ≤ n: the b
/// eigenvectors of L u = λ W u (file comment) of smallest λ, b the exact
/// Betti number (`betti_numbers(complex, boundary)[k]`), computed with one
/// more pair (λ_{b+1}) to measure the gap. k = 0 has no second term, k = n
/// no first term. No unknown (every k-simplex on the boundary, dirichlet)
/// gives b = 0.
/// @throws InputError for k outside 0..n, bad options, or, for
///         InnerProduct::diagonal, entries of ⋆_k on the unknowns that are zero
///         or negative (naming the counts and a simplex; ⋆_k is then no
///         inner product: use InnerProduct::galerkin or automatic). Zeros in
///         ⋆_{k±1} are not refused (the stand-ins above).
/// @throws SolverError when b > max_forms (before any eigen-solve), when a
///         Whitney mass matrix M_{k−1}, M_k, M_{k+1} has a non-positive
///         diagonal entry on the unknowns (positive definiteness lost to
///         round-off on a degenerate simplex, which the message names), when
///         the eigen-solve fails, or when the Lanczos' deflated check ran
///         out of rounds before confirming that no eigenvalue was missed.
HarmonicForms harmonic_forms(const Geometry& geometry, int k, const HarmonicOptions& options = {});

/// The harmonic options choose the boundary condition and the inner
/// product W_k of the whole decomposition (any kind; automatic resolves per
/// `resolve_star`); `solver` solves the potentials.
struct HodgeOptions : HarmonicOptions {
  /// The normal equations of the exact part (and, for a diagonal W_k, of
  /// the coexact part) are singular but consistent: only Method::automatic,
  /// Method::cg and Method::spqr (a basic least-squares solution) are
  /// accepted. Automatic *grounds* a system whose kernel is known exactly —
  /// the constants per component for the exact part of 1-forms (d_0's rows
  /// have two entries), the oriented all-±1 n-cochain per closed orientable
  /// component for the diagonal coexact part of (n−1)-forms (an (n−1)-face
  /// of a pseudomanifold has ≤ 2 cofaces) —: one unknown per kernel vector
  /// is fixed to 0, CHOLMOD factors the rest (SPD), and the kernel part is
  /// projected out, so the potential is the minimum-norm one (zero mean on
  /// each such component); SolveReport: method cholmod, rank = rows − the
  /// kernel's dimension. It does so while the factor fits: on a surface
  /// (n ≤ 2) up to 10⁶ rows, in a volume the automatic rule as it is
  /// (choose_method; direct_max_unknowns > 0 overrides both). Otherwise
  /// (other degrees, larger systems, an explicit cg) CG with Jacobi,
  /// cg_tolerance ≤ 1e-12 for automatic. The
  /// constant-kernel check is switched off for them (their kernels are the
  /// closed cochains).
  /// A right-hand side r = Bᵀ W ω is known only to round-off of its terms
  /// t = |Bᵀ| |W| |ω|, so CG stops at ‖residual‖₂ ≤ cg_tolerance · ‖t‖₂ (not
  /// · ‖r‖₂), a solve reaching only > 1e-8 · ‖t‖₂ is an error, and
  /// ‖r‖₂ ≤ cg_tolerance · ‖t‖₂ (e.g. the coexact part of an exact ω) is
  /// round-off: that part is 0 without a solve. With a Whitney W_k = M_k
  /// the coexact part's Schur system d_k M_k⁻¹ d_kᵀ y = d_k ω is dense and
  /// is solved matrix-free by CG only (same tolerances, t = |d_k| |ω|;
  /// cg_max_iterations ≤ 0: 2 × its unknowns), each product applying M_k⁻¹
  /// by one CHOLMOD solve with M_k factored once; spqr is refused there.
  /// Its preconditioner (automatic) is the lumped Schur complement
  /// P = d_k diag(M_k)⁻¹ d_kᵀ factored once by CHOLMOD — grounded as above
  /// where ker d_kᵀ is known (k = n − 1), shifted by 1e-8 · mean diag(P) on
  /// a surface where it is not (k = 0) — (Preconditioner::lumped_schur), or
  /// P's diagonal (Jacobi) in a volume where the kernel is unknown (there
  /// the factor cost more than it saved), for an explicit cg, and where the
  /// factor does not fit.
  SolverOptions solver;
};

struct HodgeDecomposition {
  /// #F_k each, ω = exact + coexact + harmonic, mutually W_k-orthogonal.
  Eigen::VectorXd exact, coexact, harmonic;
  /// (k−1)-cochain a with exact = d_{k−1} a (#F_{k−1}; empty for k = 0),
  /// a W-least-squares solution: unique up to closed (k−1)-cochains; when
  /// grounded (HodgeOptions::solver) the one of least norm.
  Eigen::VectorXd potential;
  /// (k+1)-cochain b with coexact = W_k⁻¹ d_kᵀ b (#F_{k+1}; empty for k = n);
  /// for dirichlet on the interior k-simplices (the relative complex's
  /// adjoint, W_k restricted to them), coexact being 0 on the boundary ones.
  Eigen::VectorXd copotential;
  /// harmonic = forms · harmonic_coefficients, the coefficients ⟨h_i, ω⟩_W.
  Eigen::VectorXd harmonic_coefficients;
  /// The basis used, with the same W_k; its `star` is the kind the whole
  /// decomposition used. Not refused when !reliable: check it (and its
  /// `diagnostic`) before trusting the harmonic part.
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
  /// round-off and not solved (HodgeOptions::solver); a grounded solve is
  /// method cholmod, iterations 0, rank = rows − dim ker. For a Whitney W_k
  /// the coexact report is the Schur CG's: A = d_k M_k⁻¹ d_kᵀ (never formed:
  /// nnz_A = nnz(d_k)), iterations, the true residual recomputed after the
  /// last iteration, its preconditioner (lumped_schur or diagonal; rank =
  /// rows − the kernel grounded in P), factor_seconds/nnz_factor of M_k's
  /// CHOLMOD factor plus P's, solve_seconds of the whole CG.
  /// residual_history (SolveReport): CG's, iterations + 1 entries from 1
  /// (the Schur CG's too, relative to ‖d_k ω‖); a grounded solve's is the
  /// residual after the CHOLMOD solve and after each step of iterative
  /// refinement (at most 2), the last on the returned x (kernel removed);
  /// empty when r was round-off and not solved. Its last entry is
  /// relative_residual.
  SolveReport exact_solve, coexact_solve;
  /// The whole call, the harmonic basis included unless it was given.
  double seconds = 0;
};

/// ω = d a + W_k⁻¹ d_kᵀ b + h, each part computed on its own, in the inner
/// product ⟨x, y⟩_W = xᵀ W_k y of the resolved star (harmonic_basis.star):
/// - exact = d_{k−1} a, a minimising ‖ω − d a‖_W:
///   d_{k−1}ᵀ W_k d_{k−1} a = d_{k−1}ᵀ W_k ω;
/// - coexact = W_k⁻¹ d_kᵀ b, with d_k W_k⁻¹ d_kᵀ b = d_k ω. Diagonal W_k:
///   as a sparse normal equation. Whitney W_k = M_k: the mixed (saddle-
///   point) form of the discrete Hodge decomposition of Arnold–Falk–Winther
///   FEEC (Acta Numerica 15 (2006), whitney.hpp): σ = coexact solves
///   M_k σ − d_kᵀ b = 0, d_k σ = d_k ω; eliminating σ leaves the singular,
///   consistent Schur system above, solved by CG on its range with M_k⁻¹
///   applied by sparse Cholesky solves, never formed (it is dense);
/// - harmonic = Σ_i h_i ⟨h_i, ω⟩_W over harmonic_forms(geometry, k, options)
///   with the same W_k.
/// For dirichlet every cochain is relative: ω must vanish on the boundary
/// k-simplices, and a, b vanish on boundary (k∓1)-simplices.
/// @param[in] omega  #F_k values of a primal k-cochain
/// @throws InputError for k outside 0..n, a wrong length or a non-finite ω,
///         ω nonzero on a boundary simplex (dirichlet), InnerProduct::diagonal
///         with zero/negative entries of ⋆_k on the unknowns, a method
///         other than automatic, cg, spqr, or spqr for a Whitney coexact
///         part.
/// @throws SolverError when a solve fails or leaves a residual above
///         1e-8 · ‖t‖₂ (HodgeOptions::solver), when M_k cannot be factored;
///         and whatever harmonic_forms throws.
HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HodgeOptions& options = {});

/// The same with the harmonic basis given, not computed: `basis` =
/// harmonic_forms(geometry, k, options) for this geometry and options (e.g.
/// one already computed for a report). Its shift-invert Lanczos is most of
/// a large surface's decomposition (13.9 s of 15.9 s on ogre.obj's
/// intrinsic triangulation, 186,162 edges, Whitney M_1); a caller that has
/// it should not pay twice. It is used as it is (copied to
/// harmonic_basis), after checks of what can be checked cheaply: its
/// degree, boundary condition and star equal k, options.boundary and the
/// star options resolve to, one row per k-simplex, count = betti, and the
/// forms W_k-orthonormal on the unknowns to 1e-8 in this geometry.
/// @throws InputError when the basis does not fit (naming what differs),
///         and whatever the other overload throws.
HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HarmonicForms& basis, const HodgeOptions& options = {});

}  // namespace dec::solvers
