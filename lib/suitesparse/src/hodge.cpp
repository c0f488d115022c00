// Harmonic forms and the Hodge decomposition (hodge.hpp; docs/solvers.md,
// "Harmonic forms and the Hodge decomposition").

#include <dec/solvers/hodge.hpp>

#include <dec/error.hpp>
#include <dec/homotopy.hpp>
#include <dec/whitney.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace dec::solvers {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Every sparse matrix this file builds goes through setFromTriplets: Eigen
// 3.4's reserve(sizes) and makeCompressed() index m_outerIndex[outerSize − 1]
// and [1], past the one-entry allocation of a matrix with no columns (ASan:
// heap-buffer-overflow), and restricted cochain spaces are empty whenever
// every simplex of a degree is on the boundary (a single triangle or
// tetrahedron with dirichlet). setFromTriplets touches no storage when
// there are no triplets.
SparseMatrix from_triplets(Index rows, Index columns, const std::vector<Eigen::Triplet<double>>& triplets) {
  SparseMatrix A(rows, columns);
  A.setFromTriplets(triplets.begin(), triplets.end());
  return A;
}

// The rows `rows` of the identity of size `columns`: S x picks x[rows], Sᵀ y
// extends y by zero.
SparseMatrix selection_matrix(const std::vector<Index>& rows, Index columns) {
  std::vector<Eigen::Triplet<double>> ones;
  ones.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) ones.emplace_back(static_cast<Index>(r), rows[r], 1.0);
  return from_triplets(static_cast<Index>(rows.size()), columns, ones);
}

// The k-cochains a boundary condition admits, as the rows of a selection
// matrix S (size × #F_k, one 1 a row): every k-simplex (natural, S = I) or
// the interior ones (dirichlet: relative cochains). Sᵀ extends by zero.
class CochainSpace {
 public:
  CochainSpace() = default;  // a degree that does not exist (k − 1 < 0, k + 1 > n)
  CochainSpace(const SimplicialComplex& complex, int degree, BoundaryCondition boundary)
      : full_(complex.num_simplices(degree)) {
    const auto& on_boundary = complex.on_boundary(degree);
    for (Index i = 0; i < full_; ++i)
      if (boundary == BoundaryCondition::natural || !on_boundary[i]) ids_.push_back(i);
    selection_ = selection_matrix(ids_, full_);
  }
  Index size() const { return static_cast<Index>(ids_.size()); }
  Index full_size() const { return full_; }
  bool everything() const { return size() == full_; }
  const std::vector<Index>& ids() const { return ids_; }
  const SparseMatrix& selection() const { return selection_; }
  Eigen::MatrixXd restrict(const Eigen::MatrixXd& x) const { return everything() ? x : Eigen::MatrixXd(selection_ * x); }
  Eigen::MatrixXd extend(const Eigen::MatrixXd& y) const {
    return everything() ? y : Eigen::MatrixXd(selection_.transpose() * y);
  }

 private:
  Index full_ = 0;
  std::vector<Index> ids_;
  SparseMatrix selection_;
};

// A (rows.full × cols.full) restricted to the rows and columns of the spaces.
SparseMatrix restrict(const SparseMatrix& A, const CochainSpace& rows, const CochainSpace& cols) {
  if (rows.everything() && cols.everything()) return A;
  return rows.selection() * A * SparseMatrix(cols.selection().transpose());
}

SparseMatrix symmetric_part(const SparseMatrix& A) { return 0.5 * (A + SparseMatrix(A.transpose())); }

// diag(values) (not SparseMatrix(values.asDiagonal()): Eigen 3.4's
// assignDiagonal writes through a null pointer for size 0).
SparseMatrix diagonal_matrix(const Eigen::VectorXd& values) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(values.size()));
  for (Index i = 0; i < values.size(); ++i) entries.emplace_back(i, i, values[i]);
  return from_triplets(values.size(), values.size(), entries);
}

// W_j = ⋆_j or M_j on its space.
SparseMatrix inner_product_matrix(const Geometry& geometry, int j, InnerProduct star, const CochainSpace& space) {
  const SparseMatrix W = star == InnerProduct::diagonal ? geometry.hodge_star_matrix(j) : whitney_mass_matrix(geometry, j);
  return restrict(W, space, space);
}

// Entries of the diagonal star ⋆_j on the space that are classified zero
// (Geometry::zero_star_entries) or are negative.
struct NonPositive {
  Index zero = 0, negative = 0;
  Index example = -1;  // a simplex with such an entry
  bool none() const { return zero + negative == 0; }
};

NonPositive non_positive_entries(const Geometry& geometry, int j, const CochainSpace& space) {
  const Eigen::VectorXd& star = geometry.hodge_star(j);
  std::vector<char> is_zero(static_cast<std::size_t>(star.size()), 0);
  const Eigen::VectorXi zero = geometry.zero_star_entries(j);
  for (Index i = 0; i < zero.size(); ++i) is_zero[static_cast<std::size_t>(zero[i])] = 1;
  NonPositive found;
  for (Index id : space.ids()) {
    const bool z = is_zero[static_cast<std::size_t>(id)] != 0, negative = !z && star[id] < 0;
    found.zero += z;
    found.negative += negative;
    if ((z || negative) && found.example < 0) found.example = id;
  }
  return found;
}

// ⋆_k must be an inner product on the unknowns.
void require_positive_star(const Geometry& geometry, int k, const CochainSpace& space, const std::string& who,
                           const char* remedy) {
  const NonPositive found = non_positive_entries(geometry, k, space);
  if (found.none()) return;
  std::ostringstream message;
  message << who << "the diagonal star ⋆_" << k << " is not an inner product on the " << space.size()
          << " unknown " << k << "-cochain values: " << found.zero << " entries are zero (circumcenters on faces) and "
          << found.negative << " negative (non-Delaunay), e.g. at " << geometry.complex().describe(k, found.example)
          << "; " << remedy;
  throw InputError(message.str());
}

void check_degree(const Geometry& geometry, int k, const std::string& who) {
  const int n = geometry.complex().dimension();
  if (k < 0 || k > n) {
    std::ostringstream message;
    message << who << "degree k = " << k << " is outside 0..n = " << n;
    throw InputError(message.str());
  }
}

// The restricted operators of degree k: d_{k−1}: lower → space,
// d_k: space → upper, and W_k on the space; W_k d_{k−1} and d_{k−1}ᵀ, which
// the harmonic forms' L, their co-closed check and the exact part all use,
// built once here.
struct Operators {
  CochainSpace lower, space, upper;
  SparseMatrix d_lower, d_upper;  // |space| × |lower|, |upper| × |space| (0 × 0 when absent)
  SparseMatrix W;
  SparseMatrix W_d_lower, d_lower_transpose;  // W_k d_{k−1}, d_{k−1}ᵀ (0 × 0 for k = 0)
};

Operators build_operators(const Geometry& geometry, int k, BoundaryCondition boundary, InnerProduct star) {
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  Operators op;
  op.space = CochainSpace(complex, k, boundary);
  if (k > 0) {
    op.lower = CochainSpace(complex, k - 1, boundary);
    op.d_lower = restrict(SparseMatrix(complex.coboundary(k - 1)), op.space, op.lower);
  }
  if (k < n) {
    op.upper = CochainSpace(complex, k + 1, boundary);
    op.d_upper = restrict(SparseMatrix(complex.coboundary(k)), op.upper, op.space);
  }
  if (star == InnerProduct::diagonal) {
    // Only the entries on the space are used, so only those need be positive.
    const Eigen::VectorXd w = op.space.restrict(geometry.hodge_star(k));
    op.W = diagonal_matrix(w);
  } else {
    op.W = inner_product_matrix(geometry, k, star, op.space);
  }
  if (k > 0) {
    op.W_d_lower = op.W * op.d_lower;
    op.d_lower_transpose = SparseMatrix(op.d_lower.transpose());
  }
  return op;
}

// ‖sums‖∞ / ‖terms‖∞: how far sums cancel, `terms` the sums of their terms'
// absolute values (0 when there is nothing to sum).
double cancellation(const Eigen::VectorXd& sums, const Eigen::VectorXd& terms) {
  const double size = terms.size() ? terms.lpNorm<Eigen::Infinity>() : 0;
  return size > 0 ? sums.lpNorm<Eigen::Infinity>() / size : 0;
}

double mean_absolute(const Eigen::VectorXd& values) {
  const double mean = values.size() ? values.cwiseAbs().mean() : 0;
  return mean > 0 ? mean : 1;
}

[[noreturn]] void throw_too_many(const std::string& who, int k, BoundaryCondition boundary, int betti, int max_forms) {
  std::ostringstream message;
  message << who << "the complex has " << betti << " harmonic " << k << "-forms ("
          << (boundary == BoundaryCondition::natural ? "b_" + std::to_string(k)
                                                     : "dim H^" + std::to_string(k) + "(M, ∂M)")
          << ", exact), more than max_forms = " << max_forms << ": raise HarmonicOptions::max_forms to compute "
          << "them (b + 1 eigenpairs; e.g. many components)";
  throw SolverError(message.str());
}

// A Whitney mass matrix is positive definite in exact arithmetic, but its
// entries on a degenerate simplex come from Gram determinants of
// barycentric gradients ~1/height that cancel catastrophically: a
// non-positive diagonal entry proves it lost definiteness to round-off.
// Checked on the unknowns before any factorisation, to name the simplex.
void require_positive_mass_diagonal(const Geometry& geometry, int j, const SparseMatrix& M, const CochainSpace& space,
                                    const std::string& who) {
  const Eigen::VectorXd diagonal = M.diagonal();
  Index bad = 0, example = -1;
  for (Index i = 0; i < diagonal.size(); ++i)
    if (!(diagonal[i] > 0) && bad++ == 0) example = i;
  if (bad == 0) return;
  std::ostringstream message;
  message << who << "the Whitney mass matrix M_" << j << " has " << bad << " non-positive diagonal entries on its "
          << space.size() << " unknowns, e.g. " << diagonal[example] << " at "
          << geometry.complex().describe(j, space.ids()[static_cast<std::size_t>(example)])
          << ": positive definiteness lost to round-off on a nearly degenerate top simplex around it; repair that "
          << "element (or use InnerProduct::diagonal where ⋆_" << j << " is positive)";
  throw SolverError(message.str());
}

// Automatic CG means CG to at most 1e-12 (HodgeOptions::solver).
double cg_tolerance(const SolverOptions& options) {
  return options.method == Method::automatic ? std::min(options.cg_tolerance, 1e-12) : options.cg_tolerance;
}

constexpr double residual_limit = 1e-8;  // of ‖t‖₂, for every singular consistent solve here

// --- known kernels: grounding ------------------------------------------------

// The kernel of a matrix B each of whose rows has at most two nonzero
// entries, each ±1: the incidence matrix of a signed graph on B's columns.
// Two of the coboundaries here are such: d_0 (an edge has two vertices; the
// exact part's d_{k−1} for k = 1, in any dimension) and d_{n−1}ᵀ on a
// pseudomanifold (an (n−1)-face has at most two cofaces; the coexact
// systems' d_kᵀ for k = n − 1). A row with one entry says x_i = 0 (an
// anchor: an edge from an unknown vertex to a boundary one for dirichlet, a
// boundary edge for natural k = 1 coexact); a row (i, c_i), (j, c_j) says
// c_i x_i + c_j x_j = 0, x_j = −c_i c_j x_i. On a connected component of the
// graph x is therefore x_root · s, s = ±1 read along a spanning tree, and the
// component carries exactly one kernel vector, s, unless it holds an anchor
// or a cycle whose signs disagree with s (for d_{n−1}ᵀ a non-orientable
// component; never for d_0, where every relation is x_j = x_i) — then none.
// So ker B is spanned by the s of the free components, exactly, with no
// tolerance: for d_0 the locally constant 0-cochains, for d_{n−1}ᵀ the
// consistently oriented all-±1 n-cochain of each closed orientable
// component (its fundamental class). Any other row (three entries: a
// triangle's edges, a non-manifold face) leaves the kernel unknown here.
struct SignedGraphKernel {
  bool known = false;            // every row had ≤ 2 entries, each ±1
  std::vector<Index> grounded;   // per kernel vector: the column fixed to 0
  std::vector<Index> sizes;      // per kernel vector: its number of columns
  std::vector<Index> component;  // per column: its kernel vector, or −1 (none: anchored or frustrated)
  Eigen::VectorXd sign;          // per column: its entry in that kernel vector (±1; 0 for −1)
  Index dimension() const { return static_cast<Index>(grounded.size()); }
};

SignedGraphKernel signed_graph_kernel(const SparseMatrix& B) {
  SignedGraphKernel kernel;
  const Index columns = B.cols();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = B;
  // Union–find with parity: x_c = parity[c] · x_parent[c].
  std::vector<Index> parent(static_cast<std::size_t>(columns)), rank(static_cast<std::size_t>(columns), 0);
  for (Index c = 0; c < columns; ++c) parent[static_cast<std::size_t>(c)] = c;
  std::vector<signed char> parity(static_cast<std::size_t>(columns), 1);
  std::vector<char> anchored(static_cast<std::size_t>(columns), 0), frustrated(static_cast<std::size_t>(columns), 0);
  const auto find = [&](Index c) {  // (root, p) with x_c = p · x_root; compresses the path
    Index root = c;
    int p = 1;
    while (parent[static_cast<std::size_t>(root)] != root) {
      p *= parity[static_cast<std::size_t>(root)];
      root = parent[static_cast<std::size_t>(root)];
    }
    for (Index v = c, pv = p; parent[static_cast<std::size_t>(v)] != root && v != root;) {
      const Index next = parent[static_cast<std::size_t>(v)];
      const Index p_next = pv * parity[static_cast<std::size_t>(v)];
      parent[static_cast<std::size_t>(v)] = root;
      parity[static_cast<std::size_t>(v)] = static_cast<signed char>(pv);
      v = next;
      pv = p_next;
    }
    return std::pair<Index, int>{root, p};
  };
  for (Index r = 0; r < rows.outerSize(); ++r) {
    Index column[2] = {-1, -1};
    int value[2] = {0, 0}, count = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, r); it; ++it) {
      if (it.value() == 0) continue;
      if (count == 2 || std::abs(it.value()) != 1) return kernel;  // not a signed graph: unknown
      column[count] = it.col();
      value[count++] = it.value() > 0 ? 1 : -1;
    }
    if (count == 0) continue;
    auto [root_i, p_i] = find(column[0]);
    if (count == 1) {
      anchored[static_cast<std::size_t>(root_i)] = 1;
      continue;
    }
    auto [root_j, p_j] = find(column[1]);
    const int relation = -value[0] * value[1];  // x_j = relation · x_i
    if (root_i == root_j) {
      if (p_i * p_j != relation) frustrated[static_cast<std::size_t>(root_i)] = 1;
      continue;
    }
    // x_root_j = q · x_root_i (and, q being ±1, the other way round).
    const int q = relation * p_i * p_j;
    if (rank[static_cast<std::size_t>(root_i)] < rank[static_cast<std::size_t>(root_j)]) std::swap(root_i, root_j);
    parent[static_cast<std::size_t>(root_j)] = root_i;
    parity[static_cast<std::size_t>(root_j)] = static_cast<signed char>(q);
    if (rank[static_cast<std::size_t>(root_i)] == rank[static_cast<std::size_t>(root_j)])
      ++rank[static_cast<std::size_t>(root_i)];
    anchored[static_cast<std::size_t>(root_i)] |= anchored[static_cast<std::size_t>(root_j)];
    frustrated[static_cast<std::size_t>(root_i)] |= frustrated[static_cast<std::size_t>(root_j)];
  }
  kernel.known = true;
  kernel.component.assign(static_cast<std::size_t>(columns), -1);
  kernel.sign = Eigen::VectorXd::Zero(columns);
  std::vector<Index> vector_of_root(static_cast<std::size_t>(columns), -1);
  for (Index c = 0; c < columns; ++c) {
    const auto [root, p] = find(c);
    if (anchored[static_cast<std::size_t>(root)] || frustrated[static_cast<std::size_t>(root)]) continue;
    Index& id = vector_of_root[static_cast<std::size_t>(root)];
    if (id < 0) {
      id = kernel.dimension();
      kernel.grounded.push_back(root);
      kernel.sizes.push_back(0);
    }
    kernel.component[static_cast<std::size_t>(c)] = id;
    kernel.sign[c] = p;
    ++kernel.sizes[static_cast<std::size_t>(id)];
  }
  return kernel;
}

// x minus its Euclidean projection on the kernel: the representative of
// x + ker B of least norm (for d_0: zero mean on each free component).
void remove_kernel(const SignedGraphKernel& kernel, Eigen::VectorXd& x) {
  if (kernel.dimension() == 0) return;
  std::vector<double> along(static_cast<std::size_t>(kernel.dimension()), 0.0);
  for (Index c = 0; c < x.size(); ++c)
    if (kernel.component[static_cast<std::size_t>(c)] >= 0)
      along[static_cast<std::size_t>(kernel.component[static_cast<std::size_t>(c)])] += kernel.sign[c] * x[c];
  for (std::size_t v = 0; v < along.size(); ++v) along[v] /= static_cast<double>(kernel.sizes[v]);
  for (Index c = 0; c < x.size(); ++c)
    if (kernel.component[static_cast<std::size_t>(c)] >= 0)
      x[c] -= along[static_cast<std::size_t>(kernel.component[static_cast<std::size_t>(c)])] * kernel.sign[c];
}

// The rows and columns of a matrix on the kernel's columns that stay after
// grounding: S_keep (|kept| × columns) selects them, its transpose puts the
// grounded values to 0.
SparseMatrix kept_selection(const SignedGraphKernel& kernel, Index columns) {
  std::vector<char> grounded(static_cast<std::size_t>(columns), 0);
  for (Index g : kernel.grounded) grounded[static_cast<std::size_t>(g)] = 1;
  std::vector<Index> kept;
  kept.reserve(static_cast<std::size_t>(columns - kernel.dimension()));
  for (Index c = 0; c < columns; ++c)
    if (!grounded[static_cast<std::size_t>(c)]) kept.push_back(c);
  return selection_matrix(kept, columns);
}

// Whether a direct factor of an SPD matrix of this size, sparsity and
// complex dimension n is practical. What decides is the matrix's graph:
// every operator here lives on the simplices of the complex, so on a
// surface (n ≤ 2) its graph has the O(√rows) separators of a planar mesh
// whatever its entries per row (d_0 diag(M_0)⁻¹ d_0ᵀ on edges has ~11), and
// a nested-dissection factor fills as rows·log(rows); in a volume the fill
// grows as rows^{4/3} and memory becomes the limit. Volumes (n = 3) take the
// automatic rule of LinearSolver as it is (choose_method: 30,000 rows at
// > 10 entries a row, where CHOLMOD costs about a second). Surfaces are
// factored up to grounded_direct_max_unknowns_surface instead of the rule's
// 100,000 (which weighs one factor against one well-conditioned CG solve):
// here the alternative is a singular system whose CG needs O(1/h)
// iterations on a scan's needles (1,643 on ogre.obj's 62k vertices, 4,818
// on beetle-alt.obj's 39k triangles). Measured (docs/solvers.md,
// "Grounding"): the grounded dual Laplacian of icosphere(7), 327,679 rows,
// factors in 1.4 s (nnz(L) 12M) where CG + Jacobi takes 2,716 iterations,
// 3.9 s; the vertex Laplacian of icosphere(8), 655,361 rows, in 8.0 s
// (nnz(L) 39M, 0.3 GB). Past 10⁶ rows the factor's memory, not its time,
// is the limit. SolverOptions::direct_max_unknowns > 0 overrides both.
constexpr Index grounded_direct_max_unknowns_surface = 1000000;

bool direct_factor_fits(Index rows, long long nnz, int dimension, const SolverOptions& options) {
  const Index threshold = options.direct_max_unknowns > 0 ? options.direct_max_unknowns
                          : dimension <= 2                ? grounded_direct_max_unknowns_surface
                                                          : 0;  // choose_method's own defaults
  return choose_method(MatrixKind::spd, rows, nnz, threshold) == Method::cholmod;
}

// A x = rhs (A symmetric positive semidefinite on the used unknowns, rhs in
// its range) with ker A = ker B the signed-graph kernel `kernel`: fixing
// x = 0 on one column per kernel vector leaves the rows and columns of the
// others positive definite (a vector in its kernel would extend by the 0s to
// one of ker A vanishing on each free component's grounded column, hence on
// the component), so CHOLMOD factors it. Its solution satisfies every kept
// equation; each dropped one is then s_Cᵀ-combination of the kept ones
// minus s_Cᵀ rhs (sᵀA = 0), i.e. its residual is −s_Cᵀ rhs, zero in exact
// arithmetic because rhs ∈ range A ⊥ s_C — and in floating point round-off
// of rhs's terms, which the caller's residual check over *all* rows
// (A x − rhs, not the grounded system's) confirms. Up to two steps of
// iterative refinement bring the residual to the CG floor where round-off
// of the factor leaves it above; the kernel component is then removed
// (remove_kernel), so x is the minimum-norm solution. Throws SolverError
// when CHOLMOD refuses (definiteness lost to round-off). GroundedSystem
// factors once for any number of right-hand sides; solve_grounded is one.
class GroundedSystem {
 public:
  GroundedSystem(const SparseMatrix& A, const SignedGraphKernel& kernel) : A_(A), kernel_(kernel) {
    const Clock::time_point start = Clock::now();
    keep_ = kept_selection(kernel, A.rows());
    keep_transpose_ = SparseMatrix(keep_.transpose());
    SolverOptions direct;
    direct.method = Method::cholmod;
    direct.constant_kernel_tolerance = 0;  // grounded: nonsingular by construction; the residual below checks it
    solver_ = LinearSolver(direct);
    solver_.factor(SparseMatrix(keep_ * A * keep_transpose_), MatrixKind::spd);
    factor_seconds_ = seconds_since(start);
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs, double floor, SolveReport& report) {
    const Clock::time_point start = Clock::now();
    const double rhs_norm = rhs.norm();
    const auto relative = [&](const Eigen::VectorXd& r) { return rhs_norm > 0 ? r.norm() / rhs_norm : 0.0; };
    Eigen::VectorXd x = keep_transpose_ * solver_.solve(keep_ * rhs);
    Eigen::VectorXd residual = rhs - A_ * x;
    std::vector<double> history;  // after the solve and each refinement step; the last on the x returned
    for (int step = 0; step < 2 && residual.norm() > floor; ++step) {
      history.push_back(relative(residual));
      x += keep_transpose_ * solver_.solve(keep_ * residual);
      residual = rhs - A_ * x;
    }
    remove_kernel(kernel_, x);
    residual = rhs - A_ * x;
    report.method = Method::cholmod;
    report.kind = MatrixKind::spd;
    report.rows = report.cols = A_.rows();
    report.rank = A_.rows() - kernel_.dimension();
    report.nnz_A = A_.nonZeros();
    report.nnz_factor = solver_.report().nnz_factor;
    report.factor_seconds = factor_seconds_;
    report.solve_seconds = seconds_since(start);
    report.iterations = 0;
    report.relative_residual = relative(residual);
    history.push_back(report.relative_residual);
    report.residual_history = std::move(history);
    return x;
  }

 private:
  const SparseMatrix& A_;
  const SignedGraphKernel& kernel_;
  SparseMatrix keep_, keep_transpose_;
  LinearSolver solver_;
  double factor_seconds_ = 0;
};

Eigen::VectorXd solve_grounded(const SparseMatrix& A, const Eigen::VectorXd& rhs, const SignedGraphKernel& kernel,
                               double floor, SolveReport& report) {
  return GroundedSystem(A, kernel).solve(rhs, floor, report);
}

// One of the two singular, consistent normal equations A x = rhs, A = BᵀWB
// (W symmetric positive definite, so ker A = ker B; B is given for its
// kernel only), rhs in its range. `terms` = ‖t‖₂, t the terms of rhs in
// absolute value (|Bᵀ| |W| |ω|): rhs is known to round-off of t only (for
// an exact ω the coexact rhs d(dα) is pure round-off, whose kernel
// component CG cannot reduce: it broke down there), so the tolerance is
// absolute, ‖r‖₂ ≤ tol·‖t‖₂, and a rhs below it gives x = 0 without a
// solve. Unknowns with an empty row of A (no coface in the space, e.g. an
// interior edge between two boundary vertices for dirichlet: its row of d
// is empty, and so is its value of rhs) are left out and set to 0.
// Method::automatic grounds where ker B is a signed-graph kernel and a
// direct factor fits (solve_grounded: CHOLMOD, no iterations), else — and
// for an explicit cg — CG with Jacobi; spqr as asked.
Eigen::VectorXd solve_normal_equations(const SparseMatrix& A, const SparseMatrix& B, const Eigen::VectorXd& rhs,
                                       double terms, int dimension, SolverOptions options, const std::string& who,
                                       const std::string& what, SolveReport& report) {
  std::vector<Index> used;
  const Eigen::VectorXd diagonal = A.diagonal();
  for (Index i = 0; i < A.rows(); ++i)
    if (diagonal[i] != 0) used.push_back(i);
  const SparseMatrix S = selection_matrix(used, A.rows());
  const SparseMatrix A_used = symmetric_part(S * A * SparseMatrix(S.transpose()));
  const Eigen::VectorXd rhs_used = S * rhs;

  const double tolerance = cg_tolerance(options);
  const double rhs_norm = rhs_used.norm(), floor = tolerance * terms;
  report = SolveReport();
  report.method = options.method == Method::automatic ? Method::cg : options.method;
  report.rows = report.cols = report.rank = A_used.rows();
  report.nnz_A = A_used.nonZeros();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  if (rhs_norm <= floor) {  // round-off: the part is 0
    report.relative_residual = rhs_norm > 0 ? 1 : 0;
    return x;
  }
  const auto check = [&](const SolveReport& solved) {
    const double residual = solved.relative_residual * rhs_norm / terms;
    if (residual <= residual_limit) return;
    std::ostringstream message;
    message << who << what << ": " << to_string(solved.method) << " reached only the residual ‖r‖₂ = " << residual
            << " ‖t‖₂ > " << residual_limit << " ‖t‖₂ (t: the terms of the right-hand side) on a system that is "
            << "consistent in exact arithmetic (rank " << solved.rank << " of " << solved.rows
            << "); try the other method (cg, spqr) or a smaller cg_tolerance";
    throw SolverError(message.str());
  };

  if (options.method == Method::automatic) {
    const SignedGraphKernel kernel = signed_graph_kernel(B * SparseMatrix(S.transpose()));
    const Index grounded_rows = A_used.rows() - (kernel.known ? kernel.dimension() : 0);
    if (kernel.known && grounded_rows > 0 && direct_factor_fits(grounded_rows, A_used.nonZeros(), dimension, options)) {
      SolveReport grounded;
      Eigen::VectorXd x_used;
      bool factored = true;
      try {
        x_used = solve_grounded(A_used, rhs_used, kernel, floor, grounded);
      } catch (const SolverError&) {
        // CHOLMOD's "not positive definite" on a grounded matrix is
        // definiteness lost to round-off (a near-zero weight): CG needs
        // only semidefiniteness on the range.
        factored = false;
      }
      if (factored) {
        check(grounded);  // a direct solve's residual above the limit is the system's, not CG's to fix
        report = grounded;
        return S.transpose() * x_used;
      }
    }
    options.method = Method::cg;
  }
  options.constant_kernel_tolerance = 0;  // the kernel is expected: closed cochains
  options.cg_tolerance = floor / rhs_norm;
  LinearSolver solver(options);
  try {
    solver.factor(A_used, options.method == Method::cg ? MatrixKind::spd : MatrixKind::general);
    x = S.transpose() * solver.solve(rhs_used);
  } catch (const SolverError& e) {
    throw SolverError(who + what + " (" + std::to_string(A_used.rows()) + " unknowns, " +
                      to_string(options.method) + "): " + e.what());
  }
  report = solver.report();
  check(report);
  return x;
}

// The coexact part for a Whitney W_k = M_k in mixed form (hodge.hpp): y
// with S y = B ω, S = B M⁻¹ Bᵀ (B = d_k on the spaces), coexact = M⁻¹ Bᵀ y.
// S is dense (M⁻¹ is), so CG applies it matrix-free, each product one
// CHOLMOD solve with M factored once. S is symmetric positive
// semidefinite and B ω lies in its range (range S = range B, M⁻¹ being
// SPD), so CG from y₀ = 0 stays in the range and converges there, as for
// the normal equations above; the same absolute tolerance and the same
// "rhs at round-off: the part is 0" rule apply, t = |B| |ω|. Rows of B
// without an entry (no k-face in the space) are left out and get y = 0.
//
// Preconditioner: S with M lumped to its diagonal, P = B diag(M)⁻¹ Bᵀ
// (S's own diagonal needs M⁻¹'s, dense). M and diag(M) are spectrally
// equivalent with constants set by the elements' shapes, not by h, so
// uᵀSu / uᵀPu is bounded above and below for u ⊥ ker Bᵀ and the condition
// number of P⁺S does not grow with refinement — the Jacobi diagonal of P
// alone leaves the O(1/h) iterations of a Laplacian (3,145 on ogre.obj's
// intrinsic triangulation, 124k triangles). ker P = ker Bᵀ = ker S, so P is
// as singular as S:
// - automatic, ker Bᵀ a signed-graph kernel (k = n − 1 on a pseudomanifold:
//   per closed orientable component its oriented all-±1 n-cochain): P
//   grounded (one n-simplex per kernel vector) and factored once by
//   CHOLMOD; it is applied as the pseudo-inverse P⁺ = Π P_g⁻¹ Π (Π the
//   Euclidean projector off the known kernel; P_g⁻¹ r for r ∈ range P is a
//   solution of P z = r, and Π makes it the minimum-norm one). P⁺ is SPD on
//   range S and zero on ker S, so the preconditioned CG is CG on the
//   nonsingular restriction of S to its range, and y (the copotential) stays
//   ⊥ ker S;
// - automatic, kernel unknown (k < n − 1: ker d_kᵀ contains all of
//   d_{k+1}ᵀ's range, far too large to ground), on a surface (k = 0; in a
//   volume the factor did not pay, below: Jacobi): P + εI factored, ε =
//   1e-8 · mean diag(P). On range P, (P + εI)⁻¹ is P⁻¹ to a relative 1e-8
//   of P's scale — against eigenvalues ≥ ~h² of it, a preconditioner error
//   well below what CG notices —, and the pivots of kernel directions are ε,
//   10⁸ above CHOLMOD's round-off of P's scale, so the factor exists. Round-
//   off kernel components of r are amplified by ≤ 1/ε but are in ker S:
//   they add to y a part that S, and so the coexact part, never sees;
// - when the kernel is unknown in a volume, the factor does not fit
//   (direct_factor_fits), CHOLMOD refuses it, or for an explicit cg: the
//   inverse diagonal of P (Jacobi), as before.
struct MixedSolution {
  Eigen::VectorXd coexact, copotential;
};

// The preconditioner of the Schur CG (solve_coexact_mixed): z = P⁺ r by a
// grounded factor, (P + εI)⁻¹ r by a shifted one, or diag(P)⁻¹ r.
class SchurPreconditioner {
 public:
  SchurPreconditioner(const SparseMatrix& B, const SparseMatrix& B_transpose, const Eigen::VectorXd& mass_inverse,
                      int dimension, const SolverOptions& options)
      : factor_(factor_options()) {
    const SparseMatrix P = symmetric_part(B * diagonal_matrix(mass_inverse) * B_transpose);
    jacobi_ = P.diagonal().cwiseInverse();
    if (options.method != Method::automatic || P.rows() == 0) return;
    const SignedGraphKernel kernel = signed_graph_kernel(B_transpose);
    try {
      if (kernel.known) {
        if (P.rows() - kernel.dimension() == 0 ||
            !direct_factor_fits(P.rows() - kernel.dimension(), P.nonZeros(), dimension, options))
          return;
        keep_ = kept_selection(kernel, P.rows());
        keep_transpose_ = SparseMatrix(keep_.transpose());
        factor_.factor(keep_ * P * keep_transpose_, MatrixKind::spd);
        kernel_ = kernel;
        kind_ = Kind::grounded;
      } else {
        // In a volume the shifted factor did not pay (hollow-ball.mesh,
        // k = 1: 158 → 29 iterations but 0.055 → 0.064 s; solid-torus-lloyd
        // 0.36 → 0.43 s): P on triangles fills like a 3D Laplacian and
        // each of its solves costs about one of M_k's.
        if (dimension > 2 || !direct_factor_fits(P.rows(), P.nonZeros(), dimension, options)) return;
        const double shift = 1e-8 * P.diagonal().mean();
        factor_.factor(P + shift * identity(P.rows()), MatrixKind::spd);
        kind_ = Kind::shifted;
      }
    } catch (const SolverError&) {  // definiteness lost to round-off: Jacobi still applies
      kind_ = Kind::jacobi;
    }
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r) {
    switch (kind_) {
      case Kind::grounded: {
        Eigen::VectorXd projected = r;
        remove_kernel(kernel_, projected);
        Eigen::VectorXd z = keep_transpose_ * factor_.solve(keep_ * projected);
        remove_kernel(kernel_, z);
        return z;
      }
      case Kind::shifted: return factor_.solve(r);
      case Kind::jacobi: break;
    }
    return jacobi_.cwiseProduct(r);
  }

  bool factored() const { return kind_ != Kind::jacobi; }
  bool grounded() const { return kind_ == Kind::grounded; }
  Index kernel_dimension() const { return kernel_.dimension(); }
  const SolveReport& factor_report() const { return factor_.report(); }

 private:
  enum class Kind { jacobi, grounded, shifted };
  static SolverOptions factor_options() {
    SolverOptions o;
    o.method = Method::cholmod;
    o.constant_kernel_tolerance = 0;  // grounded or shifted: nonsingular by construction
    return o;
  }
  static SparseMatrix identity(Index size) { return diagonal_matrix(Eigen::VectorXd::Ones(size)); }

  Kind kind_ = Kind::jacobi;
  Eigen::VectorXd jacobi_;
  SignedGraphKernel kernel_;
  SparseMatrix keep_, keep_transpose_;
  LinearSolver factor_;
};

MixedSolution solve_coexact_mixed(const SparseMatrix& M, const SparseMatrix& B, const Eigen::VectorXd& omega,
                                  int dimension, const SolverOptions& options, const std::string& who,
                                  SolveReport& report) {
  const Clock::time_point start = Clock::now();
  MixedSolution result{Eigen::VectorXd::Zero(B.cols()), Eigen::VectorXd::Zero(B.rows())};
  const Eigen::VectorXd row_sizes = B.cwiseAbs() * Eigen::VectorXd::Ones(B.cols());
  std::vector<Index> used;
  for (Index i = 0; i < B.rows(); ++i)
    if (row_sizes[i] != 0) used.push_back(i);
  const SparseMatrix S = selection_matrix(used, B.rows());
  const SparseMatrix B_used = S * B, B_used_transpose = SparseMatrix(B_used.transpose());
  const Eigen::VectorXd rhs = B_used * omega;
  const double terms = (B_used.cwiseAbs() * omega.cwiseAbs()).norm(), tolerance = cg_tolerance(options);
  const double rhs_norm = rhs.norm(), floor = tolerance * terms;
  report = SolveReport();
  report.method = Method::cg;
  report.kind = MatrixKind::spd;
  report.preconditioner = Preconditioner::diagonal;
  report.rows = report.cols = report.rank = static_cast<Index>(used.size());
  report.nnz_A = B_used.nonZeros();
  if (rhs_norm <= floor) {  // round-off: the part is 0
    report.relative_residual = rhs_norm > 0 ? 1 : 0;
    return result;
  }

  SolverOptions mass_options;
  mass_options.method = Method::cholmod;
  mass_options.constant_kernel_tolerance = 0;  // M is SPD; its constant vector means nothing
  LinearSolver mass(mass_options);
  try {
    mass.factor(M, MatrixKind::spd);
  } catch (const SolverError& e) {
    throw SolverError(who + "the coexact part needs M⁻¹, but the Whitney mass matrix (" + std::to_string(M.rows()) +
                      " unknowns) could not be factored: " + e.what());
  }
  const auto schur = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    return B_used * mass.solve(B_used_transpose * y);
  };
  SchurPreconditioner preconditioner(B_used, B_used_transpose, M.diagonal().cwiseInverse(), dimension, options);
  report.factor_seconds = mass.report().factor_seconds;
  report.nnz_factor = mass.report().nnz_factor;
  if (preconditioner.factored()) {
    report.preconditioner = Preconditioner::lumped_schur;
    report.factor_seconds += preconditioner.factor_report().factor_seconds;
    report.nnz_factor += preconditioner.factor_report().nnz_factor;
    if (preconditioner.grounded()) report.rank -= preconditioner.kernel_dimension();
  }

  // Preconditioned CG (Saad, Iterative Methods, Alg. 9.1) to ‖r‖₂ ≤ floor.
  const int max_iterations =
      options.cg_max_iterations > 0 ? options.cg_max_iterations : 2 * static_cast<int>(used.size());
  Eigen::VectorXd y = Eigen::VectorXd::Zero(B_used.rows()), r = rhs, z = preconditioner.apply(r), p = z;
  double rz = r.dot(z);
  int iterations = 0;
  report.residual_history.assign(1, 1.0);  // y₀ = 0: r₀ = rhs
  while (r.norm() > floor && iterations < max_iterations) {
    const Eigen::VectorXd q = schur(p);
    const double curvature = p.dot(q);
    if (!(curvature > 0)) break;  // p in the kernel to round-off: nothing more to gain
    const double alpha = rz / curvature;
    y += alpha * p;
    r -= alpha * q;
    z = preconditioner.apply(r);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
    ++iterations;
    report.residual_history.push_back(r.norm() / rhs_norm);
  }
  const double residual_norm = (rhs - schur(y)).norm();  // the true residual, not CG's recurrence
  report.iterations = iterations;
  report.relative_residual = residual_norm / rhs_norm;
  report.residual_history.back() = report.relative_residual;
  report.solve_seconds = seconds_since(start) - report.factor_seconds;
  const double residual = residual_norm / terms;
  if (!(residual <= residual_limit)) {
    std::ostringstream message;
    message << who << "the coexact part (mixed form, d_k M_k⁻¹ d_kᵀ y = d_k ω, " << used.size()
            << " unknowns): CG reached only the residual ‖r‖₂ = " << residual << " ‖t‖₂ > " << residual_limit
            << " ‖t‖₂ after " << iterations << " iterations (t: the terms of d_k ω) on a system that is consistent "
            << "in exact arithmetic; raise solver.cg_max_iterations, or repair degenerate simplices (M_k's "
            << "condition number enters every product)";
    throw SolverError(message.str());
  }
  result.copotential = S.transpose() * y;
  result.coexact = mass.solve(B_used_transpose * y);
  return result;
}

// Where an unreliable basis goes wrong (HarmonicForms::gap_simplex), from
// the b + 1 computed pairs (λ_j, u_j) of L u = λ W u, b ≥ 1 (`values`
// ascending, `vectors` the matching columns). Every computed eigenvalue
// carries round-off of about ε‖W^{-½} L W^{-½}‖ ≥ ε·max_σ L_σσ/W_σσ (the
// Rayleigh quotient of the unit cochain on σ; a backward-stable solve,
// Parlett, The Symmetric Eigenvalue Problem, ch. 15). If that floor is
// within kernel_tolerance of λ_{b+1}, no solve in double precision can
// separate the kernel: blame the stiffest unknown, which sets the floor (a
// sliver's star entries make it 10¹² times the median). Otherwise the
// floor allows the gap, and λ_{b+1} is really that small next to the
// kernel's values: a non-harmonic vector nearly in the kernel: blame the
// k-simplex of largest W-weighted magnitude W_σσ v_σ² of its eigenvector v.
struct GapLocation {
  Index local = -1;        // in the space's numbering
  bool round_off = false;  // blamed on the stiffest unknown (else on λ_{b+1}'s eigenvector)
  double measure = 0;      // L_σσ/W_σσ over its median, or the share of ‖v‖²_W at σ
};

GapLocation locate_gap(const SparseMatrix& L, const SparseMatrix& W, const Eigen::VectorXd& values,
                       const Eigen::MatrixXd& vectors, Index b, double tolerance) {
  const Eigen::VectorXd w = W.diagonal();
  const Eigen::VectorXd stiffness = L.diagonal().cwiseQuotient(w);
  GapLocation found;
  const double stiffest = stiffness.maxCoeff(&found.local);
  const double floor = std::numeric_limits<double>::epsilon() * stiffest;
  found.round_off = !(values[b] > 0) || floor >= tolerance * values[b];
  if (found.round_off) {
    std::vector<double> sorted(stiffness.data(), stiffness.data() + stiffness.size());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    found.measure = median > 0 ? stiffest / median : std::numeric_limits<double>::infinity();
    return found;
  }
  const Eigen::VectorXd weight = vectors.col(b).cwiseAbs2().cwiseProduct(w);
  const double total = weight.sum();
  weight.maxCoeff(&found.local);
  found.measure = total > 0 ? weight[found.local] / total : 0;
  return found;
}

void check_options(const HarmonicOptions& options, const std::string& who) {
  if (!(options.kernel_tolerance > 0 && options.kernel_tolerance < 1) || options.max_forms < 1 ||
      options.dense_max_unknowns < 0) {
    std::ostringstream message;
    message << who << "kernel_tolerance = " << options.kernel_tolerance << " must be in (0, 1), max_forms = "
            << options.max_forms << " ≥ 1 and dense_max_unknowns = " << options.dense_max_unknowns << " ≥ 0";
    throw InputError(message.str());
  }
}

InnerProduct resolve_on(const Geometry& geometry, int k, InnerProduct star, const CochainSpace& space) {
  if (star == InnerProduct::intrinsic)
    throw InputError("InnerProduct::intrinsic is the diagonal star of another complex (the intrinsic Delaunay "
                     "triangulation): compute on Discretization::geometry() with the kind it chose per degree");
  if (star != InnerProduct::automatic) return star;
  return non_positive_entries(geometry, k, space).none() ? InnerProduct::diagonal : InnerProduct::galerkin;
}

// W_k must be an inner product on the unknowns: a positive diagonal star,
// or a Whitney mass matrix with a positive diagonal. Each public entry
// checks this once, with its own remedy for the diagonal case.
void require_inner_product(const Geometry& geometry, int k, InnerProduct star, const Operators& op,
                           const std::string& who, const char* diagonal_remedy) {
  if (star == InnerProduct::diagonal)
    require_positive_star(geometry, k, op.space, who, diagonal_remedy);
  else
    require_positive_mass_diagonal(geometry, k, op.W, op.space, who);
}

bool projection_applies(int k, int n) { return k == 0 || k == 1 || k == n; }

HarmonicMethod resolve_method(int k, int n, const HarmonicOptions& options, const std::string& who) {
  const bool applies = projection_applies(k, n);
  if (options.method == HarmonicMethod::automatic) return applies ? HarmonicMethod::projection : HarmonicMethod::spectral;
  if (options.method == HarmonicMethod::projection && !applies) {
    std::ostringstream message;
    message << who << "HarmonicMethod::projection needs k ∈ {0, 1, n = " << n << "}, not k = " << k
            << ": use spectral or automatic";
    throw InputError(message.str());
  }
  return options.method;
}

// M ∪ cone(∂M) (relative_betti_numbers): the top simplices of M first, in
// their order, then facet ∪ {apex} per boundary facet; the vertices of M
// keep their numbers, the apex is #V. Purely combinatorial.
SimplicialComplex coned_complex(const SimplicialComplex& complex) {
  const int n = complex.dimension();
  const Eigen::VectorXi facets = complex.boundary_simplices(n - 1);
  const IndexMatrixView top = complex.simplices(n), faces = complex.simplices(n - 1);
  const Index apex = complex.num_vertices(), T = top.rows();
  IndexMatrix coned(T + facets.size(), n + 1);
  coned.topRows(T) = top;
  for (Index f = 0; f < facets.size(); ++f) {
    coned.block(T + f, 0, 1, n) = faces.row(facets[f]);
    coned(T + f, n) = static_cast<int>(apex);
  }
  return SimplicialComplex(coned, apex + 1);
}

// Exact representatives of a basis of the cohomology the boundary
// condition asks for, on all k-simplices (#F_k × b; rows of boundary
// simplices zero for dirichlet): cocycles for k < n, cycles for k = n (the
// caller applies W⁻¹). natural: the homotopy operator's (cocycle_basis,
// cycle_basis). dirichlet, H^k(M, ∂M), through K' = M ∪ cone(∂M), whose
// reduced (co)homology it is:
// - k = 0: the indicator of each component without boundary (a closed
//   relative 0-cochain is locally constant and vanishes on ∂M);
// - k = n: the n-cycles of K' restricted to M (∂ of the restriction is
//   minus that of the cone part, which lies in ∂M: relative cycles; no
//   relative boundaries exist in degree n);
// - k = 1 < n: a 1-cocycle z' of K' minus dc, c(v) the value that makes dc
//   = z' on the cone edge [v, apex] (c = 0 at the apex and off ∂M): z' − dc
//   then vanishes on every cone edge (on [u, v] ⊂ ∂M by closedness on the
//   cone triangle [u, v, apex]), so its restriction to M is a relative
//   cocycle; cohomologous in K', it keeps the class.
Eigen::MatrixXd class_representatives(const SimplicialComplex& complex, int k, BoundaryCondition boundary,
                                      const std::string& who) {
  const int n = complex.dimension();
  Eigen::MatrixXd R;
  const Eigen::VectorXi facets = n > 0 ? complex.boundary_simplices(n - 1) : Eigen::VectorXi();
  if (boundary == BoundaryCondition::natural || facets.size() == 0) {
    const HomotopyOperator homotopy(complex);
    R = k == n && n > 0 ? homotopy.cycle_basis(n) : homotopy.cocycle_basis(k);
  } else if (k == 0) {
    const Components components = complex.vertex_components();
    std::vector<char> bounded(static_cast<std::size_t>(components.count), 0);
    const auto& on_boundary = complex.on_boundary(0);
    for (Index v = 0; v < complex.num_vertices(); ++v)
      if (on_boundary[v]) bounded[static_cast<std::size_t>(components.label[v])] = 1;
    std::vector<Index> column(static_cast<std::size_t>(components.count), -1);
    Index columns = 0;
    for (Index c = 0; c < components.count; ++c)
      if (!bounded[static_cast<std::size_t>(c)]) column[static_cast<std::size_t>(c)] = columns++;
    R = Eigen::MatrixXd::Zero(complex.num_vertices(), columns);
    for (Index v = 0; v < complex.num_vertices(); ++v)
      if (column[static_cast<std::size_t>(components.label[v])] >= 0) R(v, column[static_cast<std::size_t>(components.label[v])]) = 1;
  } else {
    const SimplicialComplex coned = coned_complex(complex);
    const HomotopyOperator homotopy(coned);
    if (k == n) {
      R = homotopy.cycle_basis(n).topRows(complex.num_simplices(n));
    } else {  // k == 1
      const Eigen::MatrixXd Z = homotopy.cocycle_basis(1);
      const Index apex = complex.num_vertices();
      const SparseMatrix d0 = SparseMatrix(coned.coboundary(0));
      const auto& on_boundary = complex.on_boundary(0);
      std::vector<Index> cone_edge(static_cast<std::size_t>(apex), -1);
      for (Index v = 0; v < apex; ++v)
        if (on_boundary[v]) cone_edge[static_cast<std::size_t>(v)] = coned.find_simplex({static_cast<int>(v), static_cast<int>(apex)});
      const Index edges = complex.num_simplices(1);
      std::vector<Index> edge_in_cone(static_cast<std::size_t>(edges));
      const IndexMatrixView e = complex.simplices(1);
      for (Index i = 0; i < edges; ++i) edge_in_cone[static_cast<std::size_t>(i)] = coned.find_simplex({e(i, 0), e(i, 1)});
      R.resize(edges, Z.cols());
      for (Index j = 0; j < Z.cols(); ++j) {
        Eigen::VectorXd c = Eigen::VectorXd::Zero(apex + 1);
        for (Index v = 0; v < apex; ++v) {
          const Index edge = cone_edge[static_cast<std::size_t>(v)];
          if (edge >= 0) c[v] = Z(edge, j) / d0.coeff(edge, v);
        }
        const Eigen::VectorXd relative = Z.col(j) - d0 * c;
        for (Index i = 0; i < edges; ++i) R(i, j) = relative[edge_in_cone[static_cast<std::size_t>(i)]];
      }
      // Zero on ∂M: exactly where the representatives are integers (a
      // matching without excess critical cells), to round-off where the
      // Morse complex's SVD made them real; the unknowns exclude those rows.
      const auto& edge_on_boundary = complex.on_boundary(1);
      const double scale = R.size() > 0 ? R.cwiseAbs().maxCoeff() : 0;
      for (Index i = 0; i < edges; ++i) {
        if (!edge_on_boundary[i] || R.cols() == 0) continue;
        if (R.row(i).cwiseAbs().maxCoeff() > 1e-10 * scale)
          throw SolverError(who + "a relative cocycle representative is nonzero on the boundary (internal error)");
        R.row(i).setZero();
      }
    }
  }
  return R;  // as many as the Betti number: cocycle_basis and cycle_basis check it
}

// The basis of HarmonicMethod::projection (hodge.hpp) on the unknowns:
// the class representatives made co-closed, W-orthonormalised; W_k checked
// by the caller.
Eigen::MatrixXd project_cocycles(const Geometry& geometry, int k, const Eigen::MatrixXd& representatives,
                                 const Operators& op, const std::string& who) {
  const int n = geometry.complex().dimension();
  const Index b = representatives.cols();
  const SolverOptions solver_options;  // automatic: grounded CHOLMOD where it fits, else CG
  Eigen::MatrixXd H = op.space.restrict(representatives);
  if (k == n && n > 0) {
    // ℋ^n = W⁻¹ ker d_{n−1}ᵀ (rows of the unknowns): W⁻¹ of the (relative) n-cycles.
    if (op.W.nonZeros() == op.W.rows()) {  // diagonal (⋆_n, or M_n = diag(1/|τ|))
      H = op.W.diagonal().cwiseInverse().asDiagonal() * H;
    } else {
      SolverOptions direct;
      direct.method = Method::cholmod;
      LinearSolver solver(direct);
      solver.factor(op.W, MatrixKind::spd);
      for (Index j = 0; j < b; ++j) H.col(j) = solver.solve(Eigen::VectorXd(H.col(j)));
    }
  } else if (k == 1) {
    // h = z − d_0 a, d_0ᵀ W d_0 a = d_0ᵀ W z: one grounded factor (ker d_0 on
    // the unknowns: the constants of components without boundary, a
    // signed-graph kernel) for all b.
    const SparseMatrix A = op.d_lower_transpose * op.W_d_lower;
    const SignedGraphKernel kernel = signed_graph_kernel(op.d_lower);
    const double tolerance = cg_tolerance(solver_options);
    const bool direct = kernel.known && A.rows() > kernel.dimension() &&
                        direct_factor_fits(A.rows() - kernel.dimension(), A.nonZeros(), n, solver_options);
    std::optional<GroundedSystem> grounded;
    SolverOptions fallback = solver_options;
    if (direct) {
      try {
        grounded.emplace(A, kernel);
      } catch (const SolverError&) {
        // As in solve_normal_equations: CHOLMOD's "not positive definite"
        // on the grounded matrix is definiteness lost to round-off (a
        // near-zero weight); CG needs only semidefiniteness on the range.
        fallback.method = Method::cg;
      }
    }
    for (Index j = 0; j < b; ++j) {
      const Eigen::VectorXd z = H.col(j);
      const Eigen::VectorXd rhs = op.d_lower_transpose * (op.W * z);
      const double terms = (op.d_lower_transpose.cwiseAbs() * (op.W.cwiseAbs() * z.cwiseAbs())).norm();
      SolveReport report;
      const Eigen::VectorXd a =
          grounded ? grounded->solve(rhs, tolerance * terms, report)
                   : solve_normal_equations(A, op.d_lower, rhs, terms, n, fallback, who,
                                            "the exact part of a cocycle representative", report);
      H.col(j) = z - op.d_lower * a;
    }
  }
  // W-orthonormal: H ← H R⁻¹ with RᵀR = HᵀWH, twice (the second pass
  // removes what round-off of the first left).
  for (int pass = 0; pass < 2 && b > 0; ++pass) {
    const Eigen::MatrixXd gram = H.transpose() * (op.W * H);
    const Eigen::LLT<Eigen::MatrixXd> cholesky(gram);
    if (cholesky.info() != Eigen::Success)
      throw SolverError(who + "the cocycle representatives are not independent in W_k (internal error: their "
                              "classes are a basis of H^k)");
    H = cholesky.matrixU().solve<Eigen::OnTheRight>(H);
  }
  return H;
}

Eigen::MatrixXd spectral_kernel(const Geometry& geometry, int k, const HarmonicOptions& options, InnerProduct star,
                                const Operators& op, Index b, const std::string& who, HarmonicForms& result);

// harmonic_forms on operators built for the resolved star `star`, W_k
// already checked (require_inner_product; hodge_decomposition shares them).
HarmonicForms harmonic_forms_on(const Geometry& geometry, int k, const HarmonicOptions& options, InnerProduct star,
                                const Operators& op, const std::string& who) {
  const Clock::time_point start = Clock::now();
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  HarmonicForms result;
  result.degree = k;
  result.boundary = options.boundary;
  result.star = star;
  const Index unknowns = op.space.size();
  result.unknowns = unknowns;
  // The count is topology, exact: never a threshold on the spectrum.
  result.method = resolve_method(k, n, options, who);
  const bool projection = result.method == HarmonicMethod::projection;
  // Projection: the representatives of a basis, as many as the exact Betti
  // number (the homotopy operator's); spectral: the number alone.
  Eigen::MatrixXd representatives;
  if (projection) representatives = class_representatives(complex, k, options.boundary, who);
  const int b = projection ? static_cast<int>(representatives.cols())
                           : betti_numbers(complex, options.boundary)[static_cast<std::size_t>(k)];
  result.betti = b;
  if (b > options.max_forms) throw_too_many(who, k, options.boundary, b, options.max_forms);
  if (b > unknowns) {  // ℋ^k is a subspace of the unknowns: a broken invariant, not bad input
    std::ostringstream message;
    message << who << "the Betti number " << b << " exceeds the " << unknowns << " unknowns (internal error)";
    throw SolverError(message.str());
  }
  if (unknowns == 0) {
    result.forms = Eigen::MatrixXd(op.space.full_size(), 0);
    result.dense = result.verified = true;
    result.seconds = seconds_since(start);
    return result;
  }

  const Eigen::MatrixXd kernel = projection ? project_cocycles(geometry, k, representatives, op, who)
                                            : spectral_kernel(geometry, k, options, star, op, b, who, result);
  result.forms = op.space.extend(kernel);
  // Closed: d_k h against |d_k| |h|; co-closed: d_{k−1}ᵀ (W h) against
  // |d_{k−1}ᵀ| |W| |h|, the terms of both products.
  const SparseMatrix& d_lower_transpose = op.d_lower_transpose;
  for (Index j = 0; j < b; ++j) {
    const Eigen::VectorXd h = kernel.col(j), size = h.cwiseAbs();
    if (k < n)
      result.closed_residual =
          std::max(result.closed_residual, cancellation(op.d_upper * h, op.d_upper.cwiseAbs() * size));
    if (k > 0)
      result.coclosed_residual =
          std::max(result.coclosed_residual, cancellation(d_lower_transpose * (op.W * h),
                                                          d_lower_transpose.cwiseAbs() * (op.W.cwiseAbs() * size)));
  }
  if (projection) {
    result.verified = true;  // nothing to miss: the count is exact and no spectrum was searched
    const double residual = std::max(result.closed_residual, result.coclosed_residual);
    result.reliable = residual <= options.kernel_tolerance;
    if (!result.reliable) {
      std::ostringstream message;
      message << who << "the basis is unreliable: the " << b << " harmonic " << k << "-form(s) (an exact count, "
              << "projected cocycle representatives) keep a residual " << residual << " > kernel_tolerance = "
              << options.kernel_tolerance << " (closed " << result.closed_residual << ", co-closed "
              << result.coclosed_residual << "): the exact part's solve lost accuracy; try HarmonicMethod::spectral";
      result.diagnostic = message.str();
    }
  }
  result.seconds = seconds_since(start);
  return result;
}

// The spectral kernel (HarmonicMethod::spectral): the b eigenvectors of
// smallest λ of L u = λ W u on the unknowns; fills the spectral fields of
// `result` (eigenvalues, scale, gap, reliable, gap_simplex, diagnostic,
// dense, verified, hodge_laplacian).
Eigen::MatrixXd spectral_kernel(const Geometry& geometry, int k, const HarmonicOptions& options, InnerProduct star,
                                const Operators& op, Index b, const std::string& who, HarmonicForms& result) {
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  const bool diagonal = star == InnerProduct::diagonal;
  const Index unknowns = op.space.size();
  // L = d_kᵀ E d_k + (W d_{k−1}) D (W d_{k−1})ᵀ: its kernel is ker d_k ∩
  // ker d_{k−1}ᵀW for every positive definite E and positive diagonal D.
  result.hodge_laplacian = diagonal;
  SparseMatrix L(unknowns, unknowns);
  if (k < n) {
    SparseMatrix E;
    if (!diagonal) {
      E = inner_product_matrix(geometry, k + 1, star, op.upper);
      require_positive_mass_diagonal(geometry, k + 1, E, op.upper, who);
    } else {
      const Eigen::VectorXd star_upper = op.upper.restrict(geometry.hodge_star(k + 1));
      if (non_positive_entries(geometry, k + 1, op.upper).none()) {
        E = diagonal_matrix(star_upper);
      } else {  // ⋆_{k+1} with zeros would let d_k h ≠ 0 into the kernel
        E = diagonal_matrix(Eigen::VectorXd::Constant(star_upper.size(), mean_absolute(star_upper)));
        result.hodge_laplacian = false;
      }
    }
    L = SparseMatrix(op.d_upper.transpose()) * (E * op.d_upper);
  }
  if (k > 0) {
    Eigen::VectorXd D;
    if (!diagonal) {
      const SparseMatrix lower_mass = inner_product_matrix(geometry, k - 1, star, op.lower);
      require_positive_mass_diagonal(geometry, k - 1, lower_mass, op.lower, who);
      D = lower_mass.diagonal().cwiseInverse();
    } else {
      const Eigen::VectorXd star_lower = op.lower.restrict(geometry.hodge_star(k - 1));
      if (non_positive_entries(geometry, k - 1, op.lower).none()) {
        D = star_lower.cwiseInverse();
      } else {
        D = Eigen::VectorXd::Constant(star_lower.size(), 1 / mean_absolute(star_lower));
        result.hodge_laplacian = false;
      }
    }
    const SparseMatrix& Wd = op.W_d_lower;
    L += Wd * diagonal_matrix(D) * SparseMatrix(Wd.transpose());
  }
  L = symmetric_part(L);
  const double W_trace = op.W.diagonal().sum();
  result.scale = W_trace > 0 ? L.diagonal().sum() / W_trace : 0;

  // The b + 1 smallest eigenpairs (b when every unknown is harmonic), by
  // Lanczos or densely.
  const Index count = std::min<Index>(unknowns, b + 1);
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  if (unknowns <= options.dense_max_unknowns || 2 * count + 1 > unknowns) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(L), Eigen::MatrixXd(op.W)};
    if (dense.info() != Eigen::Success)
      throw SolverError(who + "the dense generalized eigensolver failed (W_k not positive definite to round-off?)");
    values = dense.eigenvalues().head(count);
    vectors = dense.eigenvectors().leftCols(count);
    result.dense = result.verified = true;
  } else {
    const EigenResult pairs = smallest_eigenpairs(L, op.W, count, options.eigen);
    if (options.eigen.max_deflation_rounds > 0 && !pairs.verified) {
      std::ostringstream message;
      message << who << "the Lanczos run's deflated check did not confirm that no eigenvalue was missed after "
              << pairs.deflation_rounds << " rounds (count " << count << "): raise eigen.max_deflation_rounds";
      throw SolverError(message.str());
    }
    values = pairs.eigenvalues;
    vectors = pairs.eigenvectors;
    result.verified = pairs.verified;
  }
  result.eigenvalues = values;
  const Eigen::MatrixXd kernel = vectors.leftCols(b);
  if (b > 0 && count > b) {
    const double largest = values.head(b).cwiseAbs().maxCoeff();
    result.gap = values[b] > 0 ? largest / values[b] : std::numeric_limits<double>::infinity();
  }
  result.reliable = result.gap <= options.kernel_tolerance;
  if (!result.reliable) {
    const GapLocation where = locate_gap(L, op.W, values, vectors, b, options.kernel_tolerance);
    result.gap_simplex = op.space.ids()[static_cast<std::size_t>(where.local)];
    std::ostringstream message;
    message << who << "the basis is unreliable: the " << b << " harmonic " << k << "-form(s) (an exact count) are "
            << "not separated from the rest of the spectrum, gap = max|λ_kernel|/λ_{b+1} = " << result.gap
            << " > kernel_tolerance = " << options.kernel_tolerance << "; ";
    if (where.round_off)
      message << "λ_{b+1} is within that tolerance of the round-off floor set by the stiffest unknown, "
              << complex.describe(k, result.gap_simplex) << " (L_σσ/W_σσ = " << where.measure
              << " × the median): repair the degenerate simplices around it";
    else
      message << "a non-harmonic eigenvector nearly in the kernel has its largest W-weighted magnitude at "
              << complex.describe(k, result.gap_simplex) << " (" << 100 * where.measure
              << " % of it): check the simplices around it (a near-zero weight, a bottleneck)";
    result.diagnostic = message.str();
  }
  return kernel;
}

}  // namespace

const char* to_string(BoundaryCondition boundary) {
  return boundary == BoundaryCondition::natural ? "natural" : "dirichlet";
}

const char* to_string(HarmonicMethod method) {
  switch (method) {
    case HarmonicMethod::spectral: return "spectral";
    case HarmonicMethod::projection: return "projection";
    case HarmonicMethod::automatic: return "automatic";
  }
  return "?";
}

HarmonicMethod harmonic_method_from_name(const std::string& name) {
  for (HarmonicMethod m : {HarmonicMethod::spectral, HarmonicMethod::projection, HarmonicMethod::automatic})
    if (name == to_string(m)) return m;
  throw InputError("unknown harmonic method \"" + name + "\" (methods: spectral, projection, automatic)");
}

BoundaryCondition boundary_condition_from_name(const std::string& name) {
  for (BoundaryCondition b : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
    if (name == to_string(b)) return b;
  throw InputError("unknown boundary condition \"" + name + "\" (boundary conditions: natural, dirichlet)");
}

InnerProduct resolve_star(const Geometry& geometry, int k, InnerProduct star, BoundaryCondition boundary) {
  check_degree(geometry, k, "resolve_star(" + std::to_string(k) + "): ");
  return resolve_on(geometry, k, star, CochainSpace(geometry.complex(), k, boundary));
}

std::vector<int> absolute_betti_numbers(const SimplicialComplex& complex) {
  return HomotopyOperator(complex).betti_numbers();
}

std::vector<int> relative_betti_numbers(const SimplicialComplex& complex) {
  const int n = complex.dimension();
  if (n == 0) return absolute_betti_numbers(complex);
  const Eigen::VectorXi facets = complex.boundary_simplices(n - 1);
  if (facets.size() == 0) return absolute_betti_numbers(complex);
  std::vector<int> betti = absolute_betti_numbers(coned_complex(complex));
  betti[0] -= 1;  // reduced: the cone point joins every bounded component into one
  return betti;
}

std::vector<int> betti_numbers(const SimplicialComplex& complex, BoundaryCondition boundary) {
  return boundary == BoundaryCondition::natural ? absolute_betti_numbers(complex) : relative_betti_numbers(complex);
}

HarmonicForms harmonic_forms(const Geometry& geometry, int k, const HarmonicOptions& options) {
  const std::string who = "harmonic_forms(" + std::to_string(k) + "): ";
  check_degree(geometry, k, who);
  check_options(options, who);
  const Clock::time_point start = Clock::now();
  const InnerProduct star = resolve_on(geometry, k, options.star, CochainSpace(geometry.complex(), k, options.boundary));
  const Operators op = build_operators(geometry, k, options.boundary, star);
  require_inner_product(geometry, k, star, op, who,
                        "use InnerProduct::galerkin or automatic (the Whitney mass matrix, positive definite)");
  HarmonicForms result = harmonic_forms_on(geometry, k, options, star, op, who);
  result.seconds = seconds_since(start);
  return result;
}

namespace {

// A harmonic basis handed to hodge_decomposition must be one that
// harmonic_forms would give for the same geometry, degree and options: it
// is used as it is (its Lanczos is what the caller saves), so what can be
// checked cheaply is: the degree, boundary condition and resolved star it
// records, one row per k-simplex, as many columns as its exact Betti
// number, and W-orthonormality on the unknowns in this geometry's W_k (a
// basis of another geometry, or another star's, is not: ‖HᵀWH − I‖ ≫ 1e-8;
// every basis harmonic_forms returns is, to ~1e-12, by its final
// Rayleigh–Ritz or dense step, reliable or not).
void require_fitting_basis(const HarmonicForms& basis, int k, BoundaryCondition boundary, InnerProduct star,
                           const Operators& op, const std::string& who) {
  std::ostringstream message;
  message << who << "the harmonic basis given does not fit: ";
  if (basis.degree != k || basis.boundary != boundary || basis.star != star) {
    message << "it is of " << basis.degree << "-forms, " << to_string(basis.boundary) << ", star "
            << to_string(basis.star) << ", the decomposition of " << k << "-forms, " << to_string(boundary)
            << ", star " << to_string(star) << " (resolved); compute it with harmonic_forms(geometry, k, options) "
            << "and the same options";
    throw InputError(message.str());
  }
  if (basis.forms.rows() != op.space.full_size() || basis.count() != basis.betti) {
    message << "it has " << basis.forms.rows() << " rows and " << basis.count() << " forms (Betti number "
            << basis.betti << "), the complex " << op.space.full_size() << ' ' << k
            << "-simplices: a basis of another complex?";
    throw InputError(message.str());
  }
  if (basis.count() == 0) return;
  const Eigen::MatrixXd H = op.space.restrict(basis.forms), magnitude = H.cwiseAbs();
  const Eigen::MatrixXd gram = H.transpose() * (op.W * H);
  // Against 1e-8 plus the round-off of the products themselves, whose terms
  // |H|ᵀ|W||H| a sliver's entries make large next to HᵀWH.
  const Eigen::MatrixXd terms = magnitude.transpose() * (op.W.cwiseAbs() * magnitude);
  const Eigen::MatrixXd excess = (gram - Eigen::MatrixXd::Identity(basis.count(), basis.count())).cwiseAbs() -
                                 1e-12 * terms;
  const double error = (gram - Eigen::MatrixXd::Identity(basis.count(), basis.count())).cwiseAbs().maxCoeff();
  if (!(excess.maxCoeff() <= 1e-8)) {
    message << "its forms are not W_" << k << "-orthonormal in this geometry (max |HᵀWH − I| = " << error
            << " > 1e-8): a basis of another geometry (other positions, another star)?";
    throw InputError(message.str());
  }
}

// hodge_decomposition, computing the harmonic basis, or using `given`.
HodgeDecomposition decompose(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                             const HodgeOptions& options, const HarmonicForms* given) {

  const Clock::time_point start = Clock::now();
  const std::string who = "hodge_decomposition(" + std::to_string(k) + "): ";
  check_degree(geometry, k, who);
  check_options(options, who);
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  if (omega.size() != complex.num_simplices(k)) {
    std::ostringstream message;
    message << who << "ω has " << omega.size() << " values, but the complex has " << complex.num_simplices(k) << ' '
            << k << "-simplices";
    throw InputError(message.str());
  }
  if (!omega.allFinite()) throw InputError(who + "ω has a non-finite value");
  const Method method = options.solver.method;
  if (method != Method::automatic && method != Method::cg && method != Method::spqr)
    throw InputError(who + "the normal equations of the potentials are singular (their kernels are the closed "
                           "cochains), so " + to_string(method) + " cannot solve them: use cg, spqr or automatic");
  const InnerProduct star = resolve_on(geometry, k, options.star, CochainSpace(complex, k, options.boundary));
  const bool diagonal = star == InnerProduct::diagonal;
  if (!diagonal && k < n && method == Method::spqr)
    throw InputError(who +
                     "with the Whitney mass matrix W_k = M_k the coexact part's system d_k M_k⁻¹ d_kᵀ y = "
                     "d_k ω is dense (M_k⁻¹ is) and is solved matrix-free by CG: use cg or automatic (spqr "
                     "needs the matrix)");
  const Operators op = build_operators(geometry, k, options.boundary, star);
  require_inner_product(geometry, k, star, op, who,
                        "the diagonal decomposition needs a positive diagonal star (a well-centred or Delaunay "
                        "mesh); use InnerProduct::galerkin or automatic (the Whitney mass matrix) otherwise");
  if (given) require_fitting_basis(*given, k, options.boundary, star, op, who);
  if (options.boundary == BoundaryCondition::dirichlet) {
    const auto& on_boundary = complex.on_boundary(k);
    Index nonzero = 0, example = -1;
    for (Index i = 0; i < omega.size(); ++i) {
      if (!on_boundary[i] || omega[i] == 0) continue;
      if (nonzero++ == 0) example = i;
    }
    if (nonzero > 0) {
      std::ostringstream message;
      message << who << "dirichlet decomposes relative cochains, but ω is nonzero on " << nonzero << " boundary "
              << k << "-simplices, e.g. " << omega[example] << " on " << complex.describe(k, example)
              << "; set those values to 0 (or use BoundaryCondition::natural)";
      throw InputError(message.str());
    }
  }

  HodgeDecomposition result;
  result.harmonic_basis = given ? *given : harmonic_forms_on(geometry, k, options, star, op, who);
  const SparseMatrix& W = op.W;  // W_k on the unknowns: ⋆_k or M_k
  const Eigen::VectorXd omega_r = op.space.restrict(omega);
  const Index size = op.space.size();
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(size), coexact = Eigen::VectorXd::Zero(size);

  if (k > 0) {  // d_{k−1}ᵀ W_k d_{k−1} a = d_{k−1}ᵀ W_k ω, the same for both kinds
    const SparseMatrix& d_lower_transpose = op.d_lower_transpose;
    const SparseMatrix A = d_lower_transpose * op.W_d_lower;
    const double terms = (d_lower_transpose.cwiseAbs() * (W.cwiseAbs() * omega_r.cwiseAbs())).norm();
    const Eigen::VectorXd a = solve_normal_equations(A, op.d_lower, d_lower_transpose * (W * omega_r), terms, n, options.solver, who,
                                                     "the exact part", result.exact_solve);
    exact = op.d_lower * a;
    result.potential = op.lower.extend(a);
  }
  if (k < n && diagonal) {  // d_k ⋆_k⁻¹ d_kᵀ b = d_k ω
    const Eigen::VectorXd w_inverse = W.diagonal().cwiseInverse();
    const SparseMatrix dW = op.d_upper * diagonal_matrix(w_inverse);
    const SparseMatrix A = dW * SparseMatrix(op.d_upper.transpose());
    const double terms = (op.d_upper.cwiseAbs() * omega_r.cwiseAbs()).norm();
    const Eigen::VectorXd b = solve_normal_equations(A, SparseMatrix(op.d_upper.transpose()), op.d_upper * omega_r, terms, n, options.solver, who,
                                                     "the coexact part", result.coexact_solve);
    coexact = w_inverse.cwiseProduct(op.d_upper.transpose() * b);
    result.copotential = op.upper.extend(b);
  } else if (k < n) {  // mixed form: coexact = M_k⁻¹ d_kᵀ y, d_k M_k⁻¹ d_kᵀ y = d_k ω
    const MixedSolution mixed = solve_coexact_mixed(W, op.d_upper, omega_r, n, options.solver, who, result.coexact_solve);
    coexact = mixed.coexact;
    result.copotential = op.upper.extend(mixed.copotential);
  }
  const Eigen::MatrixXd forms = op.space.restrict(result.harmonic_basis.forms);
  result.harmonic_coefficients = forms.transpose() * (W * omega_r);
  const Eigen::VectorXd harmonic = forms * result.harmonic_coefficients;

  auto inner = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return x.dot(W * y); };
  const double omega_squared = inner(omega_r, omega_r);
  if (omega_squared > 0) {
    const Eigen::VectorXd remainder = omega_r - exact - coexact - harmonic;
    result.reconstruction_error = std::sqrt(std::max(0.0, inner(remainder, remainder)) / omega_squared);
    result.orthogonality_exact_coexact = std::abs(inner(exact, coexact)) / omega_squared;
    result.orthogonality_exact_harmonic = std::abs(inner(exact, harmonic)) / omega_squared;
    result.orthogonality_coexact_harmonic = std::abs(inner(coexact, harmonic)) / omega_squared;
  }
  result.exact = op.space.extend(exact);
  result.coexact = op.space.extend(coexact);
  result.harmonic = op.space.extend(harmonic);
  result.seconds = seconds_since(start);
  return result;
}

}  // namespace

HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HodgeOptions& options) {
  return decompose(geometry, k, omega, options, nullptr);
}

HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HarmonicForms& basis, const HodgeOptions& options) {
  return decompose(geometry, k, omega, options, &basis);
}

}  // namespace dec::solvers
