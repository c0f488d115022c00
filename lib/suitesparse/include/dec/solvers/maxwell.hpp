#pragma once
/// @file maxwell.hpp
/// Discrete Maxwell equations in a perfectly conducting cavity (DEC paper,
/// Desbrun, Hirani, Leok & Marsden 2005, §12; docs/maxwell.md): E a primal
/// 1-form, B = −dE/dt's potential a primal 2-form, the Hodge stars carrying
/// the materials, ⋆1(ε) and ⋆2(1/μ).
///
///   resonances:  d1ᵀ ⋆2(1/μ) d1 e = ω² ⋆1(ε) e   on the edges not on the wall
///   time domain: b^{n+½} = b^{n−½} − Δt d1 e^n,
///                e^{n+1} = e^n + Δt ⋆1⁻¹ (d1ᵀ ⋆2 b^{n+½} − j^{n+½})
///
/// The perfectly conducting (PEC) wall sets the tangential E to zero: the
/// unknowns are the edges in no boundary face (an edge whose two vertices
/// are on the wall may still be interior). The wall is every boundary face
/// of the complex; a complex without boundary has no cavity and is refused.
///
/// Zero stars. On the right-triangle grid of a square and on both regular
/// box splits, ⋆1 vanishes on every diagonal edge and ⋆2 on every triangle
/// holding a cube diagonal, so (K, M) is a singular pencil. Edges with
/// zero ⋆1 that lie in no face with nonzero ⋆2 are zero rows of both K
/// and M: they are *removed*. The other zero-⋆1 edges are *condensed*:
/// with P the remaining edges and Z those, the second block row of the
/// pencil, K_zp e_p + K_zz e_z = 0, gives e_z = −K_zz⁻¹ K_zp e_p, and the
/// system on P is the Schur complement S = K_pp − K_pz K_zz⁻¹ K_zp with
/// the positive diagonal M_p. Writing T = [I; −K_zz⁻¹K_zp] (the
/// prolongation), S = Tᵀ d1ᵀ ⋆2 d1 T = Cᵀ ⋆2 C with the condensed curl
/// C = d1 T, so the leapfrog keeps its two-mat-vec form on P. K_zz is
/// block diagonal on the grids above (every face with nonzero ⋆2 holds one
/// zero-⋆1 edge at most) and factored block by block.
///
/// Null space. S e = 0 for every discrete gradient e = d0 φ, φ on the
/// interior vertices (T d0φ|_P = d0φ because K d0φ = 0), and for the
/// b_{n−1} harmonic fields tangential-free on the wall (H¹(M, ∂M) ≅
/// H_{n−1}(M), Lefschetz; a hollow cube has one). Its dimension is
/// null_space_dimension() = #interior vertices + b_{n−1}, b from the
/// homotopy operator's Morse complex (exact integers).

#include <dec/geometry.hpp>
#include <dec/solvers/eigen.hpp>
#include <dec/inner_product.hpp>
#include <dec/solvers/linear_solver.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dec::solvers {

/// The inner products are one InnerProduct kind (<dec/inner_product.hpp>):
/// the circumcentric diagonal stars (DEC), the Whitney mass matrices
/// (galerkin: lowest-order Nédélec elements), which stay positive definite
/// on any mesh, also where ⋆1 has negative entries, or automatic: the
/// diagonal stars unless one is negative where the cavity uses it
/// (negative_cavity_stars), then galerkin. Not intrinsic (a volume job).

/// Entries of ⋆1 off the wall and of ⋆2 off the wall that are negative (not
/// classified zero, Geometry::zero_star_entries): where the diagonal stars
/// would give the cavity an indefinite mass or curl-curl weight.
struct NegativeCavityStars {
  Index count = 0;
  std::string example;  ///< the first, e.g. "negative ⋆2 = -0.012 on triangle 17 [3 5 8]"
};
NegativeCavityStars negative_cavity_stars(const Geometry& geometry);

struct MaxwellOptions {
  /// ε per top simplex (> 0, finite); empty: 1 everywhere (units c = 1).
  Eigen::VectorXd permittivity;
  /// μ per top simplex (> 0, finite); empty: 1 everywhere.
  Eigen::VectorXd permeability;
  /// diagonal, galerkin or automatic (resolved once, recorded in MaxwellSystem::star).
  InnerProduct star = InnerProduct::automatic;
  /// Diagonal stars: |⋆_k entry| ≤ zero_tolerance · max |⋆_k| is zero
  /// (the exact zeros of the grids above come out as ±1e-17-ish).
  double zero_tolerance = 1e-10;
  /// K_zz blocks larger than this are refused (the Schur complement would
  /// fill in): use the Galerkin star on such meshes.
  Index max_condensed_block = 64;
};

/// The assembled cavity: everything the eigen solver and the leapfrog
/// need, on the unknown edges P (condensed system for the diagonal star).
struct MaxwellSystem {
  int dimension = 0;
  InnerProduct star = InnerProduct::diagonal;  ///< the kind used: diagonal or galerkin, never automatic
  Index num_edges = 0, num_faces = 0;  ///< of the complex
  /// Edge classes (complex edge ids, ascending): the unknowns in order,
  /// the condensed and removed zero-⋆1 edges, the edges on the wall.
  Eigen::VectorXi unknowns, condensed, removed, pec;
  Eigen::VectorXi interior_vertices;  ///< the gradients' potentials
  /// Faces of the curl's rows: not on the wall and (diagonal star) with
  /// nonzero ⋆2(1/μ).
  Eigen::VectorXi curl_faces;
  SparseMatrix curl;        ///< C = d1 T: curl_faces × unknowns
  SparseMatrix face_mass;   ///< ⋆2(1/μ) on curl_faces: diagonal, or the Whitney 2-form mass
  SparseMatrix mass;        ///< ⋆1(ε) on the unknowns: diagonal, or the Whitney 1-form mass
  SparseMatrix stiffness;   ///< S = Cᵀ face_mass C (unknowns × unknowns)
  SparseMatrix gradient;    ///< d0 on unknowns × interior_vertices
  /// num_edges × unknowns: the edge cochain of a state (zero on the wall
  /// and on removed edges, −K_zz⁻¹K_zp e_p on condensed ones).
  SparseMatrix prolongation;
  Index negative_mass = 0;       ///< diagonal star: unknowns with ⋆1 < 0
  std::string negative_mass_edge;  ///< the first of them, described (vertices, value)
  Index negative_face_star = 0;  ///< diagonal star: curl faces with ⋆2 < 0
  Index largest_condensed_block = 0;
  std::vector<int> betti;        ///< of the complex, exact
  int harmonic_dimension = 0;    ///< b_{n−1}
  double build_seconds = 0;
  Index null_space_dimension() const { return interior_vertices.size() + harmonic_dimension; }
  bool diagonal_mass() const { return star == InnerProduct::diagonal; }
};

/// Assembles the cavity of `geometry`'s complex (dimension 2 or 3, E in
/// the plane in 2D).
/// @throws InputError for a complex of another dimension, without
///         boundary (no wall) or with a connected component that does not
///         touch the wall, wrongly sized or non-positive materials (naming
///         the top simplex), no unknown edge, a condensed block larger than
///         max_condensed_block or a singular one (naming an edge).
MaxwellSystem maxwell_system(const Geometry& geometry, const MaxwellOptions& options = {});

/// Sylvester inertia of a symmetric matrix from an LDLᵀ factorisation
/// without pivoting (CHOLMOD simplicial, AMD or METIS ordering): A = P LDLᵀ Pᵀ
/// with L unit triangular is a congruence, so A and D have the same
/// numbers of negative, zero and positive eigenvalues.
struct Inertia {
  Index negative = 0, zero = 0, positive = 0;
  long long nnz_factor = 0;
  double seconds = 0;
};
/// @throws SolverError when the factorisation breaks down (an exactly
///         zero pivot: the shift is an eigenvalue or the ordering needs
///         pivoting), naming the column.
Inertia symmetric_inertia(const SparseMatrix& A);

/// Above this many unknowns the inertia counts of cavity_modes and
/// stability_bound are skipped by default (the LDLᵀ fills in like a 3D
/// direct factorisation).
constexpr Index default_inertia_max_unknowns = 400000;

struct CavityOptions {
  /// Passed to smallest_eigenpairs (its projector is set here).
  EigenOptions eigen;
  /// Count the eigenvalues below a shift above the last reported one by
  /// the inertia of S − σM and compare with the modes found.
  bool inertia_check = true;
  /// Above this many unknowns the inertia check is skipped (the LDLᵀ
  /// fills in like a 3D direct factorisation), and the result says so.
  Index inertia_max_unknowns = default_inertia_max_unknowns;
  /// The count used: empty, symmetric_inertia (CHOLMOD's simplicial
  /// LDLᵀ); else e.g. MUMPS's through dec::petsc (the CLI's default when
  /// that component is built), named by `inertia_method`.
  std::function<Inertia(const SparseMatrix&)> inertia_count;
  std::string inertia_method = "cholmod-ldlt";
  /// The eigensolver: empty, smallest_eigenpairs (Spectra's Lanczos, the
  /// projector's GᵀMG factored by CHOLMOD); else one given the pencil
  /// (S, M), the gradients G (the divergence constraint, which it applies
  /// itself: x ← x − G (GᵀMG)⁻¹ GᵀM x), the pairs wanted and the options
  /// with their shift set — e.g. SLEPc's Krylov–Schur through dec::petsc
  /// (the CLI's --solver slepc). The checks that follow are the same.
  std::function<EigenResult(const SparseMatrix& S, const SparseMatrix& M, const SparseMatrix& G, Index count,
                            const EigenOptions& options)>
      eigensolver;
};

struct CavityModes {
  /// The `count` smallest nonzero ω², ascending, and their modes
  /// (unknowns × count, M-orthonormal).
  Eigen::VectorXd omega2;
  Eigen::MatrixXd modes;
  Eigen::VectorXd relative_residuals;  ///< ‖Se − ω²Me‖ / ((‖S‖∞ + ω²‖M‖∞)‖e‖)
  /// ‖Gᵀ M e‖ / (‖G‖∞ ‖M e‖): discrete divergence of each mode relative to its size.
  Eigen::VectorXd divergence;
  /// The b_{n−1} near-zero eigenvalues of the projected problem (the
  /// harmonic fields), computed and dropped.
  Eigen::VectorXd harmonic_omega2;
  /// Eigenvalues computed after the reported ones (to place the inertia
  /// shift past the last multiplet).
  Eigen::VectorXd extra_omega2;
  struct InertiaCheck {
    bool done = false;
    double shift = 0;           ///< σ, between two distinct computed eigenvalues
    Index negative = 0;         ///< negative eigenvalues of S − σM
    Index null_space = 0;       ///< #interior vertices + b_{n−1}
    Index computed_below = 0;   ///< nonzero computed ω² below σ
    /// negative − null_space: the pencil's nonzero eigenvalues below σ.
    Index counted_below() const { return negative - null_space; }
    bool passed() const { return done && counted_below() == computed_below; }
    double seconds = 0;
    long long nnz_factor = 0;
    std::string method;         ///< CavityOptions::inertia_method
    std::string note;           ///< why it was not done, or what it found
  } inertia;
  EigenResult eigen;            ///< the Lanczos run (timings, factorisation, verified)
  double projector_seconds = 0; ///< factoring GᵀMG
  double total_seconds = 0;
};

/// The `count` smallest nonzero resonances ω² of the cavity. The null
/// space is kept out by projection: every Lanczos vector is made
/// M-orthogonal to the gradients (x ← x − G (GᵀMG)⁻¹ GᵀM x, the discrete
/// divergence constraint d0ᵀ ⋆1 e = 0, with GᵀMG the Dirichlet scalar
/// Laplacian factored once by CHOLMOD); the b_{n−1} harmonic fields are
/// divergence-free, so they come out as the first eigenvalues (≈ 0) and
/// are dropped after checking there are exactly b_{n−1} of them. Shift-
/// invert Lanczos with a negative shift (S − σM SPD).
/// @throws InputError when count < 1 or count exceeds the nonzero modes
///         the system has (naming both), when the diagonal mass has a
///         non-positive entry (naming the edge; the pencil is then not
///         definite: use InnerProduct::galerkin).
/// @throws SolverError when the harmonic fields are not where the topology
///         puts them, or Lanczos does not converge.
CavityModes cavity_modes(const MaxwellSystem& system, Index count, const CavityOptions& options = {});

/// A certified upper bound on λ_max(M⁻¹S), hence the leapfrog bound
/// Δt_max = 2/√λ_max. Lanczos from the top gives a Ritz pair (θ, x); some
/// eigenvalue lies within r = ‖Sx − θMx‖_{M⁻¹} (x M-normalised) of θ, so
/// τ = θ + r (+ 1e-9 θ of slack) bounds that eigenvalue. That it is the
/// largest is certified by the inertia of S − τM (no positive pivot) when
/// the system has at most inertia_max_unknowns unknowns; otherwise, or if
/// the inertia finds an eigenvalue above τ, the Gershgorin bound of
/// M^{−½}SM^{−½} (diagonal mass only) is used. A bare Lanczos or power
/// iteration estimate is a lower bound and never used on its own.
struct StabilityBound {
  double ritz_value = 0, residual = 0;  ///< θ and r
  double upper_bound = 0;               ///< certified λ_max ≤ upper_bound
  double gershgorin = 0;                ///< diagonal mass; 0 for Galerkin
  std::string certificate;              ///< "inertia" or "gershgorin"
  /// The unknown edge (complex edge id) where the fastest mode, the Ritz
  /// vector of λ_max, has the largest share of its energy (M-weighted): the
  /// element that sets Δt_max — a short edge or a sliver's, typically.
  Index dominant_edge = -1;
  double dominant_share = 0;            ///< that share, in (0, 1]
  double seconds = 0;
  double dt_max() const;                ///< 2/√upper_bound
};
/// @throws SolverError when no certificate is possible (Galerkin mass
///         above inertia_max_unknowns, or a failed inertia check with a
///         Galerkin mass), or the mass is not positive definite.
/// `inertia_count` replaces symmetric_inertia (CHOLMOD's simplicial LDLᵀ)
/// for the certificate, e.g. MUMPS's through dec::petsc (CavityOptions::
/// inertia_count).
StabilityBound stability_bound(const MaxwellSystem& system, Index inertia_max_unknowns = default_inertia_max_unknowns,
                               const std::function<Inertia(const SparseMatrix&)>& inertia_count = {});

/// The staggered leapfrog (Yee's scheme on a simplicial mesh): e on the
/// unknown edges at integer steps, b on the curl faces at half steps.
///   b^{n+½} = b^{n−½} − Δt C e^n
///   e^{n+1} = e^n + Δt M⁻¹ Cᵀ ⋆2 b^{n+½}
/// It conserves exactly (to roundoff) the staggered energy
///   W^{n+½} = ½ b^{n+½}ᵀ ⋆2 b^{n+½} + ½ e^nᵀ M e^{n+1},
/// positive definite for Δt < Δt_max; the naive energy at mixed time
/// levels ½ e^nᵀMe^n + ½ b^{n+½}ᵀ⋆2 b^{n+½} oscillates by O(Δt ω).
/// The diagonal mass steps with two fused CSR mat-vecs (Δt C and
/// Δt M⁻¹Cᵀ⋆2 prescaled); the Galerkin mass solves with M (CHOLMOD) each step.
class MaxwellLeapfrog {
 public:
  /// @throws InputError for Δt ≤ 0 or non-finite, a non-positive diagonal mass.
  MaxwellLeapfrog(const MaxwellSystem& system, double dt);
  ~MaxwellLeapfrog();
  MaxwellLeapfrog(MaxwellLeapfrog&&) noexcept;

  double dt() const { return dt_; }
  Index steps_taken() const { return steps_; }
  /// e^n (unknowns) and b^{n−½} (curl faces); sizes checked.
  void set_state(const Eigen::VectorXd& e, const Eigen::VectorXd& b);
  const Eigen::VectorXd& e() const { return e_; }
  const Eigen::VectorXd& b() const { return b_; }
  /// `count` steps.
  void step(Index count = 1);
  /// Split each half step's rows over this many threads (diagonal mass
  /// only; the Galerkin step stays on one): the same results bit for bit,
  /// since every row is summed as before. Threads are started per half
  /// step (tens of µs), so this pays only on large meshes. Default 1.
  /// @throws InputError outside 1..256.
  void set_threads(int threads);
  int threads() const;
  /// One step that also returns the staggered energy W^{n+½} of that step.
  double step_with_energy();
  /// ½ e^nᵀMe^n + ½ b^{n−½}ᵀ⋆2b^{n−½} of the current state.
  double naive_energy() const;
  /// A current source on the step just taken: e ← e − Δt M⁻¹ j (j on the
  /// unknowns, at n+½).
  void inject_current(const Eigen::VectorXd& j);
  /// Bytes the diagonal-mass step must move at least (matrix entries,
  /// indices and vectors once each), for the bandwidth figure.
  double bytes_per_step() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double dt_ = 0;
  Index steps_ = 0;
  Eigen::VectorXd e_, b_;
};

}  // namespace dec::solvers
