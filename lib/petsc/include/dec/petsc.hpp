#pragma once
/// @file petsc.hpp
/// DEC operators assembled per partition and solved with PETSc under MPI
/// (docs/petsc.md). First stage: every rank holds the whole complex and
/// its Geometry (memory per rank as for a serial run); each rank adds the
/// contributions of the top simplices it owns, and PETSc's MPIAIJ
/// assembly sums them across ranks.
///
/// Ownership: the top simplices are partitioned (PT-Scotch through PETSc's
/// MatPartitioning on their facet-adjacency graph, or contiguous blocks);
/// a k-simplex belongs to the rank of the lowest-numbered top simplex that
/// contains it. Each degree is numbered for PETSc so that every rank's
/// simplices are contiguous, in complex order within the rank
/// (`Layout::global`).

#include <dec/geometry.hpp>

#include <petscksp.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace dec::petsc {

/// A PETSc call failed: its error message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// SlepcInitialize / SlepcFinalize (PETSc's and SLEPc's) around a program;
/// the options in argv (-ksp_type, -pc_type, -eps_monitor, -log_view, …)
/// pass through.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const;
  int size() const;
};

/// For programs that do not own main (the `dec` CLI): SlepcInitialize
/// once, with no arguments (PETSc reads its options from the PETSC_OPTIONS
/// environment variable), and SlepcFinalize at exit. A Session, if there
/// is one, has already done it.
void initialize_once();

/// This process's rank in MPI_COMM_WORLD, before or after initialisation
/// (read from the launcher's environment before it: OMPI_COMM_WORLD_RANK,
/// PMI_RANK; 0 when not launched by mpirun).
int launch_rank();

/// A Mat / Vec owned (destroyed with the object).
class Matrix {
 public:
  explicit Matrix(Mat m = nullptr) : m_(m) {}
  ~Matrix();
  Matrix(Matrix&& o) noexcept : m_(o.m_) { o.m_ = nullptr; }
  Matrix& operator=(Matrix&& o) noexcept;
  Matrix(const Matrix&) = delete;
  Matrix& operator=(const Matrix&) = delete;
  Mat get() const { return m_; }

 private:
  Mat m_;
};

class Vector {
 public:
  explicit Vector(Vec v = nullptr) : v_(v) {}
  ~Vector();
  Vector(Vector&& o) noexcept : v_(o.v_) { o.v_ = nullptr; }
  Vector& operator=(Vector&& o) noexcept;
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  Vec get() const { return v_; }

 private:
  Vec v_;
};

enum class Partitioner {
  ptscotch,  ///< PT-Scotch on the top simplices' facet-adjacency graph
  blocks,    ///< contiguous blocks of the complex's top-simplex order
};

class Layout {
 public:
  /// @throws Error if the partitioner fails.
  Layout(const SimplicialComplex& complex, MPI_Comm comm = PETSC_COMM_WORLD,
         Partitioner partitioner = Partitioner::ptscotch);
  const SimplicialComplex& complex() const { return *complex_; }
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// The rank of each top simplex.
  const Eigen::VectorXi& top_owner() const { return top_owner_; }
  /// The rank of each k-simplex (complex numbering).
  const Eigen::VectorXi& owner(int k) const { return owner_.at(static_cast<std::size_t>(k)); }
  /// The PETSc index of each k-simplex.
  const Eigen::VectorXi& global(int k) const { return global_.at(static_cast<std::size_t>(k)); }
  /// This rank's PETSc rows of degree k: [begin(k), end(k)).
  PetscInt begin(int k) const { return begin_.at(static_cast<std::size_t>(k)); }
  PetscInt end(int k) const { return end_.at(static_cast<std::size_t>(k)); }
  /// Top simplices owned by this rank, ascending.
  const std::vector<Index>& own_top() const { return own_top_; }
  /// A k-cochain (complex numbering; every rank passes the whole vector)
  /// as a PETSc vector, and back (every rank gets the whole vector).
  Vector vector(int k, const Eigen::VectorXd& x) const;
  Eigen::VectorXd gather(int k, Vec v) const;
  /// A matrix on the k-cochains assembled elsewhere (e.g. serially, or on
  /// a Discretization's complex) as MPIAIJ: each rank inserts its rows.
  /// @throws InputError unless A is #F_k × #F_k.
  Matrix distribute(int k, const SparseMatrix& A) const;

 private:
  const SimplicialComplex* complex_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  Eigen::VectorXi top_owner_;
  std::vector<Eigen::VectorXi> owner_, global_;
  std::vector<PetscInt> begin_, end_;
  std::vector<Index> own_top_;
};

/// The circumcentric operators of `geometry` on `layout`'s numbering.
class Assembly {
 public:
  /// Both must outlive the assembly.
  Assembly(const Geometry& geometry, const Layout& layout);
  const Layout& layout() const { return *layout_; }
  /// d_k (#F_{k+1} × #F_k): each rank inserts the rows it owns.
  Matrix exterior_derivative(int k) const;
  /// ⋆_k as a vector and as a diagonal matrix: Σ over the owned top
  /// simplices t of |⋆σ ∩ t| / |σ| (dual_pieces), summed across ranks —
  /// Geometry::hodge_star(k) to round-off.
  Vector hodge_star(int k) const;
  Matrix hodge_star_matrix(int k) const;
  /// The Whitney (Galerkin) star, the k-form mass matrix: each rank adds
  /// the element matrices of its top simplices (whitney_mass_element) —
  /// whitney_mass_matrix(G, k) to round-off. Positive definite on any mesh,
  /// also where the circumcentric ⋆_k has negative entries.
  Matrix whitney_mass(int k) const;
  /// d_kᵀ ⋆_{k+1} d_k summed per top simplex (each contributes its pieces
  /// of ⋆_{k+1}): k = 0 the weak Laplacian d_0ᵀ ⋆_1 d_0 (the cotan
  /// stiffness), k = 1 the curl-curl operator d_1ᵀ ⋆_2 d_1.
  Matrix stiffness(int k) const;
  Vector vector(int k, const Eigen::VectorXd& x) const { return layout_->vector(k, x); }
  Eigen::VectorXd gather(int k, Vec v) const { return layout_->gather(k, v); }

 private:
  const Geometry* geometry_;
  const Layout* layout_;
};

struct SolveOptions {
  /// KSP's relative tolerance on the preconditioned residual norm.
  double relative_tolerance = 1e-10;
  int max_iterations = 10000;
  /// "boomeramg" (hypre; 0-forms), "ams" (hypre's auxiliary-space Maxwell
  /// solver for curl-curl + mass on 1-forms: given d_0 as the discrete
  /// gradient and the vertex coordinates), "jacobi" or "none"; PETSc's
  /// options (-ksp_type, -pc_type, …) override after these are set.
  std::string preconditioner = "boomeramg";
};

struct SolveReport {
  Eigen::VectorXd x;          ///< the full solution, complex numbering, on every rank
  PetscInt iterations = 0;
  std::string reason;         ///< KSPConvergedReason
  bool converged = false;
  double relative_residual = 0;  ///< ‖b − A x‖ / ‖b‖ of the reduced system, unpreconditioned
  double seconds = 0;         ///< set-up (preconditioner included) and solve
  /// ‖r_i‖ / ‖r_0‖ per iteration, as KSP records it (the preconditioned
  /// norm for CG), entry 0 being 1.
  std::vector<double> residual_history;
};

/// A x = b on the k-cochains with x_B = g: the constrained rows and
/// columns eliminated symmetrically (MatZeroRowsColumns: the reduced
/// system A_II x_I = b_I − A_IB g_B of dec::solvers::DirichletProblem),
/// solved by CG with `options.preconditioner`. `A` is not changed.
/// @throws InputError on sizes or indices out of range; Error on PETSc failures.
SolveReport solve_dirichlet(const Layout& layout, int k, const Matrix& A, const Eigen::VectorXd& b,
                            const std::vector<Index>& constrained, const Eigen::VectorXd& values,
                            const SolveOptions& options = {});

/// The Sylvester inertia of a symmetric matrix from MUMPS's LDLᵀ (with
/// pivoting; PETSc's MatGetInertia, ICNTL(13) = 1 so that the count is
/// exact, ICNTL(24) = 1 so that null pivots are counted), on `comm`
/// (MPI_COMM_NULL: this process alone, PETSC_COMM_SELF; else every rank
/// passes the same matrix and MUMPS factors it in parallel). Initialises
/// PETSc if needed (initialize_once). A symmetric matrix with its full
/// pattern.
struct Inertia {
  Index negative = 0, zero = 0, positive = 0;
  long long factor_entries = 0;  ///< MUMPS's INFOG(29): entries in the factors
  double seconds = 0;
};
/// @throws InputError for a non-square matrix; Error when MUMPS fails
///         (naming its INFOG(1)).
Inertia symmetric_inertia(const SparseMatrix& A, MPI_Comm comm = MPI_COMM_NULL);

/// K u = λ M u near a shift σ by SLEPc's Krylov–Schur with shift-and-
/// invert (EPSKRYLOVSCHUR on the GHEP (K, M), STSINVERT: the eigenvalues
/// ν = 1/(λ − σ) of (K − σM)⁻¹M in the M-inner product; Stewart, SIAM J.
/// Matrix Anal. Appl. 23 (2001); Hernandez, Roman & Vidal, ACM TOMS 31
/// (2005)), K − σM factored once: by MUMPS (LDLᵀ with pivoting for σ ≥ 0,
/// Cholesky for σ < 0, where K − σM is SPD), or on one rank with σ < 0 by
/// CHOLMOD through PETSc (whose solves are faster; PETSc's options with
/// the prefix dec_shift_ choose another, e.g. -dec_shift_pc_factor_mat_
/// solver_type mumps, and dec_projector_ for GᵀMG). The serial reference
/// is dec::solvers::smallest_eigenpairs (Spectra's Lanczos, CHOLMOD or
/// UMFPACK), with the same options and checks.
struct EigenOptions {
  /// σ, finite. dec::solvers::default_shift(K, M) is the serial default.
  double shift = 0;
  /// SLEPc's convergence test (EPS_CONV_REL on the transformed problem).
  double tolerance = 1e-10;
  int max_iterations = 1000;  ///< Krylov–Schur restarts
  /// Basis size, count < ncv ≤ n; 0 = min(n, max(2·count + 1, 20)), the serial rule.
  Index ncv = 0;
  /// A constraint on the eigenvectors (the Maxwell cavity's divergence
  /// constraint d0ᵀ⋆1 e = 0): with G (n × m, full column rank), the start
  /// vector and every result of (K − σM)⁻¹ are projected, x ← x −
  /// G (GᵀMG)⁻¹ GᵀM x (GᵀMG formed by PETSc and factored once as K − σM is),
  /// so eigenvectors in range(G) never appear. Null: no constraint.
  const SparseMatrix* constraint = nullptr;
  /// After the run, up to this many runs deflated against the pairs found
  /// (EPSSetDeflationSpace, the same factorisation) look for eigenvalues
  /// nearer σ than the farthest kept and merge them, as the serial
  /// solver's check (dec::solvers::EigenOptions::max_deflation_rounds).
  int max_deflation_rounds = 8;
};

struct EigenReport {
  Eigen::VectorXd eigenvalues;   ///< the `count` nearest σ, ascending
  /// n × count, on every rank; M-orthonormal (a final Rayleigh–Ritz step).
  Eigen::MatrixXd eigenvectors;
  /// ‖Ku − λMu‖₂ / ((‖K‖∞ + |λ|‖M‖∞) ‖u‖₂) per pair.
  Eigen::VectorXd relative_residuals;
  double shift = 0;
  int ranks = 1;
  int restarts = 0;                     ///< Krylov–Schur restarts, all runs
  long long operator_applications = 0;  ///< solves with K − σM, all runs
  int factorizations = 0;               ///< of K − σM (1: the checks reuse it)
  std::string factorization;            ///< PETSc's solver type used for it: "cholmod", "mumps"
  long long factor_entries = 0;         ///< MUMPS's INFOG(29) (0 for another solver)
  double factor_seconds = 0;            ///< analysis + factorisation of K − σM
  double projector_seconds = 0;         ///< forming and factoring GᵀMG
  double solve_seconds = 0;             ///< the solves with K − σM and the projections
  double total_seconds = 0;
  int deflation_rounds = 0;
  bool verified = false;  ///< the last deflated run found nothing nearer σ
  Index count_below_shift = 0, count_above_shift = 0;
};

/// The `count` eigenpairs of K u = λ M u nearest `options.shift`, on
/// `comm` (MPI_COMM_NULL: PETSC_COMM_WORLD; every rank passes the same K
/// and M, their rows distributed in contiguous blocks). Initialises PETSc
/// and SLEPc if needed (initialize_once).
/// @param[in] K  n × n symmetric
/// @param[in] M  n × n symmetric positive definite
/// @throws InputError on sizes, count outside [1, n), ncv outside
///         (count, n], a non-finite shift, or a constraint of n rows.
/// @throws Error when MUMPS or SLEPc fail, or fewer than `count` pairs
///         converge (naming how many did).
EigenReport eigenpairs(const SparseMatrix& K, const SparseMatrix& M, Index count, const EigenOptions& options,
                       MPI_Comm comm = MPI_COMM_NULL);

}  // namespace dec::petsc
