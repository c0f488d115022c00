// Harmonic forms and the Hodge decomposition (hodge.hpp; docs/solvers.md,
// "Harmonic forms and the Hodge decomposition").

#include <dec/solvers/hodge.hpp>

#include <dec/error.hpp>
#include <dec/whitney.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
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
SparseMatrix inner_product_matrix(const Geometry& geometry, int j, StarKind star, const CochainSpace& space) {
  const SparseMatrix W = star == StarKind::diagonal ? geometry.hodge_star_matrix(j) : whitney_mass_matrix(geometry, j);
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
// d_k: space → upper, and W_k on the space.
struct Operators {
  CochainSpace lower, space, upper;
  SparseMatrix d_lower, d_upper;  // |space| × |lower|, |upper| × |space| (0 × 0 when absent)
  SparseMatrix W;
};

Operators build_operators(const Geometry& geometry, int k, BoundaryCondition boundary, StarKind star) {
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
  if (star == StarKind::diagonal) {
    // Only the entries on the space are used, so only those need be positive.
    const Eigen::VectorXd w = op.space.restrict(geometry.hodge_star(k));
    op.W = diagonal_matrix(w);
  } else {
    op.W = inner_product_matrix(geometry, k, star, op.space);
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

[[noreturn]] void throw_too_many(const std::string& who, int max_forms, double threshold, Index unknowns) {
  std::ostringstream message;
  message << who << "more than max_forms = " << max_forms << " eigenvalues of L u = λ W u lie below kernel_tolerance · "
          << "scale = " << threshold << " (" << unknowns << " unknowns): raise HarmonicOptions::max_forms if the "
          << "complex really has that many (e.g. components), else check the mesh and the star";
  throw SolverError(message.str());
}

// One of the two singular, consistent normal equations A x = rhs (A = BᵀWB
// symmetric positive semidefinite, rhs in its range). `terms` = ‖t‖₂, t the
// terms of rhs in absolute value (|Bᵀ| |W| |ω|): rhs is known to round-off
// of t only (for an exact ω the coexact rhs d(dα) is pure round-off, whose
// kernel component CG cannot reduce: it broke down there), so the
// tolerance is absolute, ‖r‖₂ ≤ tol·‖t‖₂, and a rhs below it gives x = 0
// without a solve. Unknowns with an empty row of A (no coface in the
// space, e.g. an interior edge between two boundary vertices for
// dirichlet: its row of d is empty, and so is its value of rhs) are left
// out and set to 0.
Eigen::VectorXd solve_normal_equations(const SparseMatrix& A, const Eigen::VectorXd& rhs, double terms,
                                       SolverOptions options, const std::string& who, const std::string& what,
                                       SolveReport& report) {
  std::vector<Index> used;
  const Eigen::VectorXd diagonal = A.diagonal();
  for (Index i = 0; i < A.rows(); ++i)
    if (diagonal[i] != 0) used.push_back(i);
  const SparseMatrix S = selection_matrix(used, A.rows());
  const SparseMatrix A_used = symmetric_part(S * A * SparseMatrix(S.transpose()));
  const Eigen::VectorXd rhs_used = S * rhs;

  double tolerance = options.cg_tolerance;
  if (options.method == Method::automatic) {
    options.method = Method::cg;
    tolerance = std::min(tolerance, 1e-12);
  }
  options.constant_kernel_tolerance = 0;  // the kernel is expected: closed cochains
  const double rhs_norm = rhs_used.norm(), floor = tolerance * terms;
  report = SolveReport();
  report.method = options.method;
  report.rows = report.cols = report.rank = A_used.rows();
  report.nnz_A = A_used.nonZeros();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  if (rhs_norm <= floor) {  // round-off: the part is 0
    report.relative_residual = rhs_norm > 0 ? 1 : 0;
    return x;
  }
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
  constexpr double residual_limit = 1e-8;
  const double residual = report.relative_residual * rhs_norm / terms;
  if (!(residual <= residual_limit)) {
    std::ostringstream message;
    message << who << what << ": " << to_string(report.method) << " reached only the residual ‖r‖₂ = " << residual
            << " ‖t‖₂ > " << residual_limit << " ‖t‖₂ (t: the terms of the right-hand side) on a system that is "
            << "consistent in exact arithmetic (rank " << report.rank << " of " << report.rows
            << "); try the other method (cg, spqr) or a smaller cg_tolerance";
    throw SolverError(message.str());
  }
  return x;
}

}  // namespace

const char* to_string(BoundaryCondition boundary) {
  return boundary == BoundaryCondition::natural ? "natural" : "dirichlet";
}

const char* to_string(StarKind star) { return star == StarKind::diagonal ? "diagonal" : "galerkin"; }

BoundaryCondition boundary_condition_from_name(const std::string& name) {
  for (BoundaryCondition b : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
    if (name == to_string(b)) return b;
  throw InputError("unknown boundary condition \"" + name + "\" (boundary conditions: natural, dirichlet)");
}

StarKind star_kind_from_name(const std::string& name) {
  for (StarKind s : {StarKind::diagonal, StarKind::galerkin})
    if (name == to_string(s)) return s;
  throw InputError("unknown star kind \"" + name + "\" (star kinds: diagonal, galerkin)");
}

HarmonicForms harmonic_forms(const Geometry& geometry, int k, const HarmonicOptions& options) {
  const Clock::time_point start = Clock::now();
  const std::string who = "harmonic_forms(" + std::to_string(k) + "): ";
  check_degree(geometry, k, who);
  if (!(options.kernel_tolerance > 0 && options.kernel_tolerance < 1) || options.max_forms < 1 ||
      options.dense_max_unknowns < 0) {
    std::ostringstream message;
    message << who << "kernel_tolerance = " << options.kernel_tolerance << " must be in (0, 1), max_forms = "
            << options.max_forms << " ≥ 1 and dense_max_unknowns = " << options.dense_max_unknowns << " ≥ 0";
    throw InputError(message.str());
  }
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  const bool diagonal = options.star == StarKind::diagonal;
  HarmonicForms result;
  result.degree = k;
  result.boundary = options.boundary;
  result.star = options.star;
  const Operators op = build_operators(geometry, k, options.boundary, options.star);
  const Index unknowns = op.space.size();
  result.unknowns = unknowns;
  if (diagonal)
    require_positive_star(geometry, k, op.space, who,
                          "use StarKind::galerkin (the Whitney mass matrix, always positive definite)");
  if (unknowns == 0) {
    result.forms = Eigen::MatrixXd(op.space.full_size(), 0);
    result.dense = result.verified = true;
    result.seconds = seconds_since(start);
    return result;
  }

  // L = d_kᵀ E d_k + (W d_{k−1}) D (W d_{k−1})ᵀ: its kernel is ker d_k ∩
  // ker d_{k−1}ᵀW for every positive definite E and positive diagonal D.
  result.hodge_laplacian = diagonal;
  SparseMatrix L(unknowns, unknowns);
  if (k < n) {
    SparseMatrix E;
    if (!diagonal) {
      E = inner_product_matrix(geometry, k + 1, options.star, op.upper);
    } else {
      const Eigen::VectorXd star = op.upper.restrict(geometry.hodge_star(k + 1));
      if (non_positive_entries(geometry, k + 1, op.upper).none()) {
        E = diagonal_matrix(star);
      } else {  // ⋆_{k+1} with zeros would let d_k h ≠ 0 into the kernel
        E = diagonal_matrix(Eigen::VectorXd::Constant(star.size(), mean_absolute(star)));
        result.hodge_laplacian = false;
      }
    }
    L = SparseMatrix(op.d_upper.transpose()) * (E * op.d_upper);
  }
  if (k > 0) {
    Eigen::VectorXd D;
    if (!diagonal) {
      const Eigen::VectorXd mass_diagonal = whitney_mass_matrix(geometry, k - 1).diagonal();
      D = op.lower.restrict(mass_diagonal).col(0).cwiseInverse();
    } else {
      const Eigen::VectorXd star = op.lower.restrict(geometry.hodge_star(k - 1));
      if (non_positive_entries(geometry, k - 1, op.lower).none()) {
        D = star.cwiseInverse();
      } else {
        D = Eigen::VectorXd::Constant(star.size(), 1 / mean_absolute(star));
        result.hodge_laplacian = false;
      }
    }
    const SparseMatrix Wd = op.W * op.d_lower;
    L += Wd * diagonal_matrix(D) * SparseMatrix(Wd.transpose());
  }
  L = symmetric_part(L);
  const double W_trace = op.W.diagonal().sum();
  result.scale = W_trace > 0 ? L.diagonal().sum() / W_trace : 0;
  const double threshold = options.kernel_tolerance * result.scale;
  auto kernel_size = [&](const Eigen::VectorXd& ascending) {
    Index b = 0;
    while (b < ascending.size() && ascending[b] <= threshold) ++b;
    return b;
  };

  // The smallest eigenpairs: 4, then twice as many while all lie in the
  // kernel (at most max_forms + 1), by Lanczos or densely.
  Eigen::MatrixXd kernel;
  Index count = std::min<Index>(4, options.max_forms + 1);
  for (;;) {
    if (unknowns <= options.dense_max_unknowns || 2 * count + 1 > unknowns) {
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(L),
                                                                           Eigen::MatrixXd(op.W)};
      if (dense.info() != Eigen::Success)
        throw SolverError(who + "the dense generalized eigensolver failed (W_k not positive definite?)");
      const Index b = kernel_size(dense.eigenvalues());
      if (b > options.max_forms) throw_too_many(who, options.max_forms, threshold, unknowns);
      result.eigenvalues = dense.eigenvalues().head(std::min(unknowns, std::max(count, b + 1)));
      kernel = dense.eigenvectors().leftCols(b);
      result.dense = result.verified = true;
      break;
    }
    const EigenResult pairs = smallest_eigenpairs(L, op.W, count, options.eigen);
    if (options.eigen.max_deflation_rounds > 0 && !pairs.verified) {
      std::ostringstream message;
      message << who << "the Lanczos run's deflated check did not confirm that no eigenvalue was missed after "
              << pairs.deflation_rounds << " rounds (count " << count << "): raise eigen.max_deflation_rounds";
      throw SolverError(message.str());
    }
    const Index b = kernel_size(pairs.eigenvalues);
    if (b < count) {
      result.eigenvalues = pairs.eigenvalues;
      kernel = pairs.eigenvectors.leftCols(b);
      result.verified = pairs.verified;
      break;
    }
    if (count > options.max_forms) throw_too_many(who, options.max_forms, threshold, unknowns);
    count = std::min<Index>(2 * count, options.max_forms + 1);
  }

  const Index b = static_cast<Index>(kernel.cols());
  if (b > 0 && result.eigenvalues.size() > b)
    result.gap = result.eigenvalues.head(b).cwiseAbs().maxCoeff() / result.eigenvalues[b];
  result.forms = op.space.extend(kernel);
  // Closed: d_k h against |d_k| |h|; co-closed: d_{k−1}ᵀ (W h) against
  // |d_{k−1}ᵀ| |W| |h|, the terms of both products.
  const SparseMatrix d_lower_transpose = k > 0 ? SparseMatrix(op.d_lower.transpose()) : SparseMatrix();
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
  result.seconds = seconds_since(start);
  return result;
}

HodgeDecomposition hodge_decomposition(const Geometry& geometry, int k, const Eigen::VectorXd& omega,
                                       const HodgeOptions& options) {
  const Clock::time_point start = Clock::now();
  const std::string who = "hodge_decomposition(" + std::to_string(k) + "): ";
  check_degree(geometry, k, who);
  const SimplicialComplex& complex = geometry.complex();
  const int n = complex.dimension();
  if (omega.size() != complex.num_simplices(k)) {
    std::ostringstream message;
    message << who << "ω has " << omega.size() << " values, but the complex has " << complex.num_simplices(k) << ' '
            << k << "-simplices";
    throw InputError(message.str());
  }
  if (!omega.allFinite()) throw InputError(who + "ω has a non-finite value");
  if (options.star != StarKind::diagonal)
    throw InputError(who + "needs StarKind::diagonal: the coexact part ⋆_k⁻¹ d_kᵀ b needs W_k⁻¹, which is dense "
                           "for the Galerkin mass matrix (harmonic_forms takes StarKind::galerkin)");
  const Method method = options.solver.method;
  if (method != Method::automatic && method != Method::cg && method != Method::spqr)
    throw InputError(who + "the normal equations of the potentials are singular (their kernels are the closed "
                           "cochains), so " + to_string(method) + " cannot solve them: use cg, spqr or automatic");
  const Operators op = build_operators(geometry, k, options.boundary, options.star);
  require_positive_star(geometry, k, op.space, who,
                        "the decomposition needs a positive diagonal star (a well-centred or Delaunay mesh); "
                        "harmonic_forms alone works with StarKind::galerkin");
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
  result.harmonic_basis = harmonic_forms(geometry, k, options);
  const Eigen::VectorXd w = op.W.diagonal();  // ⋆_k on the unknowns
  const Eigen::VectorXd omega_r = op.space.restrict(omega);
  const Index size = op.space.size();
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(size), coexact = Eigen::VectorXd::Zero(size);

  if (k > 0) {  // d_{k−1}ᵀ ⋆_k d_{k−1} a = d_{k−1}ᵀ ⋆_k ω
    const SparseMatrix Wd = diagonal_matrix(w) * op.d_lower;
    const SparseMatrix A = SparseMatrix(op.d_lower.transpose()) * Wd;
    const double terms = (SparseMatrix(Wd.transpose()).cwiseAbs() * omega_r.cwiseAbs()).norm();
    const Eigen::VectorXd a = solve_normal_equations(A, Wd.transpose() * omega_r, terms, options.solver, who,
                                                     "the exact part", result.exact_solve);
    exact = op.d_lower * a;
    result.potential = op.lower.extend(a);
  }
  if (k < n) {  // d_k ⋆_k⁻¹ d_kᵀ b = d_k ω
    const Eigen::VectorXd w_inverse = w.cwiseInverse();
    const SparseMatrix dW = op.d_upper * diagonal_matrix(w_inverse);
    const SparseMatrix A = dW * SparseMatrix(op.d_upper.transpose());
    const double terms = (op.d_upper.cwiseAbs() * omega_r.cwiseAbs()).norm();
    const Eigen::VectorXd b = solve_normal_equations(A, op.d_upper * omega_r, terms, options.solver, who,
                                                     "the coexact part", result.coexact_solve);
    coexact = w_inverse.cwiseProduct(op.d_upper.transpose() * b);
    result.copotential = op.upper.extend(b);
  }
  const Eigen::MatrixXd forms = op.space.restrict(result.harmonic_basis.forms);
  result.harmonic_coefficients = forms.transpose() * w.cwiseProduct(omega_r);
  const Eigen::VectorXd harmonic = forms * result.harmonic_coefficients;

  auto inner = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return x.dot(w.cwiseProduct(y)); };
  const double omega_squared = inner(omega_r, omega_r);
  if (omega_squared > 0) {
    const Eigen::VectorXd remainder = omega_r - exact - coexact - harmonic;
    result.reconstruction_error = std::sqrt(inner(remainder, remainder) / omega_squared);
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

}  // namespace dec::solvers
