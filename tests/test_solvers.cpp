// dec::suitesparse linear solvers (docs/solvers.md): every method agrees
// on Dirichlet Poisson on a Kuhn box (manufactured, non-eigenfunction
// solution and a random solution vector), the automatic rule, factor once
// / solve many, indefinite and singular systems, bad input, CG failure.
//
// The operator is the DEC weak Laplacian K = d0ᵀ ⋆1 d0 (docs/geometry.md)
// with the lumped mass M = ⋆0.

#include <dec/error.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/solvers/dirichlet.hpp>
#include <dec/solvers/linear_solver.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

using namespace dec;
using namespace dec::solvers;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double eps = std::numeric_limits<double>::epsilon();

struct Poisson {
  SparseMatrix K, M;                // weak Laplacian, lumped mass (n × n)
  std::vector<Index> boundary;      // boundary vertices, ascending
  Eigen::MatrixXd positions;        // n × 3
};

Poisson poisson(int cells) {
  const Mesh mesh = box(cells, CubeSplit::kuhn);
  const SimplicialComplex complex(mesh.simplices, mesh.vertices);
  const Geometry geometry(complex);
  Poisson p;
  p.K = geometry.weak_laplacian(0);
  p.M = geometry.hodge_star_matrix(0);
  const Eigen::VectorXi b = complex.boundary_simplices(0);
  p.boundary.assign(b.data(), b.data() + b.size());
  p.positions = complex.positions();
  return p;
}

const Poisson& box8() {
  static const Poisson p = poisson(8);
  return p;
}

// u = e^x sin(πy)(z − z²): not an eigenfunction of the Laplacian;
// f = −Δu = (π² − 1) u + 2 e^x sin(πy).
double exact(const Eigen::Ref<const Eigen::RowVectorXd>& x) {
  return std::exp(x[0]) * std::sin(pi * x[1]) * (x[2] - x[2] * x[2]);
}
double source(const Eigen::Ref<const Eigen::RowVectorXd>& x) {
  return (pi * pi - 1) * exact(x) + 2 * std::exp(x[0]) * std::sin(pi * x[1]);
}

Eigen::VectorXd sample(const Poisson& p, double (*f)(const Eigen::Ref<const Eigen::RowVectorXd>&)) {
  Eigen::VectorXd v(p.positions.rows());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = f(p.positions.row(i));
  return v;
}

Eigen::VectorXd restrict_to(const Eigen::VectorXd& v, const std::vector<Index>& indices) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(indices.size()));
  for (std::size_t i = 0; i < indices.size(); ++i) r[static_cast<Eigen::Index>(i)] = v[indices[i]];
  return r;
}

Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = uniform(rng);
  return v;
}

// A_II: the rows and columns `free` of A, as the elimination forms it
// (with zero boundary values), built here by triplets.
SparseMatrix interior_block(const SparseMatrix& A, const std::vector<Index>& free) {
  const auto n = static_cast<Eigen::Index>(free.size());
  std::vector<Index> map(static_cast<std::size_t>(A.rows()), -1);
  for (Eigen::Index i = 0; i < n; ++i) map[static_cast<std::size_t>(free[static_cast<std::size_t>(i)])] = static_cast<Index>(i);
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index c = 0; c < A.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(A, c); it; ++it)
      if (map[static_cast<std::size_t>(it.row())] >= 0 && map[static_cast<std::size_t>(it.col())] >= 0)
        t.emplace_back(map[static_cast<std::size_t>(it.row())], map[static_cast<std::size_t>(it.col())], it.value());
  SparseMatrix block(n, n);
  block.setFromTriplets(t.begin(), t.end());
  return block;
}

SolverOptions with(Method method, Preconditioner preconditioner = Preconditioner::diagonal) {
  SolverOptions o;
  o.method = method;
  o.preconditioner = preconditioner;
  o.estimate_condition = true;
  return o;
}

// The methods for an SPD system, CG with both preconditioners.
std::vector<SolverOptions> spd_methods() {
  return {with(Method::cholmod), with(Method::umfpack), with(Method::ldlt), with(Method::spqr),
          with(Method::cg, Preconditioner::diagonal), with(Method::cg, Preconditioner::incomplete_cholesky)};
}

std::string label(const SolverOptions& o) {
  return std::string(to_string(o.method)) + (o.method == Method::cg ? std::string("/") + to_string(o.preconditioner) : "");
}

// Forward-error bound of a method: κ · (backward error), the backward error
// being ~ε·(fill growth) for the direct methods and the stopping tolerance
// for CG; a safety factor of 100.
double forward_tolerance(const SolverOptions& o, double condition) {
  const double backward = o.method == Method::cg ? o.cg_tolerance : 1e3 * eps;
  return 100 * condition * backward;
}

// --- agreement ----------------------------------------------------------

TEST(Solvers, EveryMethodSolvesManufacturedDirichletPoisson) {
  const Poisson& p = box8();
  const Eigen::VectorXd u = sample(p, exact);
  const Eigen::VectorXd b = p.M * sample(p, source);  // lumped load ⋆0 f
  const Eigen::VectorXd g = restrict_to(u, p.boundary);
  Eigen::VectorXd reference;
  double reference_condition = 0;
  for (const SolverOptions& o : spd_methods()) {
    SCOPED_TRACE(label(o));
    DirichletOptions d;
    d.solver = o;
    DirichletProblem problem(p.K, p.boundary, d);
    const Eigen::VectorXd x = problem.solve(b, g);
    EXPECT_EQ(problem.report().method, o.method);
    EXPECT_LT(problem.report().relative_residual, o.method == Method::cg ? 1e-9 : 1e-12);
    EXPECT_GT(problem.report().condition_estimate, 1);
    // Boundary values are imposed exactly.
    EXPECT_EQ(restrict_to(x, p.boundary), g);
    // Discretisation error at h = 1/8 (O(h²): see the next test).
    EXPECT_LT((x - u).lpNorm<Eigen::Infinity>(), 2e-2 * u.lpNorm<Eigen::Infinity>());
    if (reference.size() == 0) {
      reference = x;
      reference_condition = problem.report().condition_estimate;
      continue;
    }
    const double condition = std::max(reference_condition, problem.report().condition_estimate);
    EXPECT_LT((x - reference).norm(), forward_tolerance(o, condition) * reference.norm());
  }
}

TEST(Solvers, ManufacturedErrorFallsAsHSquared) {
  double previous = 0;
  for (int cells : {8, 16}) {
    const Poisson p = poisson(cells);
    const Eigen::VectorXd u = sample(p, exact);
    DirichletProblem problem(p.K, p.boundary);
    const Eigen::VectorXd x = problem.solve(p.M * sample(p, source), restrict_to(u, p.boundary));
    const double error = (x - u).lpNorm<Eigen::Infinity>();
    if (previous > 0) EXPECT_NEAR(previous / error, 4.0, 0.8);
    previous = error;
  }
}

TEST(Solvers, EveryMethodRecoversRandomSolution) {
  // b = K x*, g = x*_B: every method returns x* up to κ·(backward error).
  const Poisson& p = box8();
  const Eigen::VectorXd x_star = random_vector(p.K.rows(), 7);
  const Eigen::VectorXd b = p.K * x_star;
  for (const SolverOptions& o : spd_methods()) {
    SCOPED_TRACE(label(o));
    DirichletOptions d;
    d.solver = o;
    DirichletProblem problem(p.K, p.boundary, d);
    const Eigen::VectorXd x = problem.solve(b, restrict_to(x_star, p.boundary));
    const double condition = problem.report().condition_estimate;
    EXPECT_LT((x - x_star).norm(), forward_tolerance(o, condition) * x_star.norm())
        << "condition estimate " << condition;
  }
}

TEST(Solvers, ConditionEstimatesAreWithinAnOrderOfMagnitude) {
  // Against κ₂ of the reduced matrix from a dense eigensolver (343 unknowns);
  // CG's estimate is of the preconditioned operator, so it is checked
  // against κ(D^{-1/2} A D^{-1/2}) for the diagonal preconditioner.
  const Poisson& p = box8();
  DirichletProblem probe(p.K, p.boundary);
  const Eigen::Index n = probe.report().rows;
  std::vector<Index> free = probe.free_indices();
  Eigen::MatrixXd A(n, n);
  const Eigen::MatrixXd K = Eigen::MatrixXd(p.K);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) = K(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(j)]);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(A, Eigen::EigenvaluesOnly);
  const double kappa = eigen.eigenvalues().maxCoeff() / eigen.eigenvalues().minCoeff();
  const Eigen::VectorXd d = A.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> scaled(d.asDiagonal() * A * d.asDiagonal(),
                                                              Eigen::EigenvaluesOnly);
  const double kappa_jacobi = scaled.eigenvalues().maxCoeff() / scaled.eigenvalues().minCoeff();
  const SparseMatrix As = A.sparseView();
  const Eigen::VectorXd b = A * random_vector(n, 3);
  for (const SolverOptions& o : spd_methods()) {
    SCOPED_TRACE(label(o));
    LinearSolver solver(o);
    solver.factor(As, MatrixKind::spd);
    solver.solve(b);
    const double reference =
        o.method == Method::cg && o.preconditioner == Preconditioner::diagonal ? kappa_jacobi : kappa;
    const double estimate = solver.report().condition_estimate;
    if (o.method == Method::cg && o.preconditioner == Preconditioner::incomplete_cholesky) {
      EXPECT_GT(estimate, 1);
      EXPECT_LT(estimate, kappa);  // IC improves on A itself
      continue;
    }
    EXPECT_GT(estimate, reference / 10) << "κ = " << reference;
    EXPECT_LT(estimate, reference * 10) << "κ = " << reference;
  }
}

// --- the automatic rule -------------------------------------------------

TEST(Solvers, AutomaticChoiceFollowsDocumentedRule) {
  // Volume-like sparsity (14 entries per row) and surface-like (7).
  const Index volume = default_direct_max_unknowns_volume, surface = default_direct_max_unknowns_surface;
  EXPECT_EQ(choose_method(MatrixKind::spd, volume, 14LL * volume), Method::cholmod);
  EXPECT_EQ(choose_method(MatrixKind::spd, volume + 1, 14LL * (volume + 1)), Method::cg);
  EXPECT_EQ(choose_method(MatrixKind::spd, surface, 7LL * surface), Method::cholmod);
  EXPECT_EQ(choose_method(MatrixKind::spd, surface + 1, 7LL * (surface + 1)), Method::cg);
  EXPECT_EQ(choose_method(MatrixKind::spd, 50000, 10LL * 50000), Method::cholmod);  // 10 per row: surface-like
  EXPECT_EQ(choose_method(MatrixKind::spd, 50000, 10LL * 50000 + 1), Method::cg);
  // An explicit threshold overrides both.
  EXPECT_EQ(choose_method(MatrixKind::spd, 1000, 14000, 999), Method::cg);
  EXPECT_EQ(choose_method(MatrixKind::spd, 1000, 7000, 1000), Method::cholmod);
  EXPECT_EQ(choose_method(MatrixKind::symmetric_indefinite, 10, 30), Method::umfpack);
  EXPECT_EQ(choose_method(MatrixKind::general, 10'000'000, 140'000'000), Method::umfpack);  // never spqr

  const Poisson& p = box8();
  const Eigen::VectorXd b = p.M * sample(p, source);
  const Eigen::VectorXd g = restrict_to(sample(p, exact), p.boundary);
  DirichletProblem small(p.K, p.boundary);  // 343 unknowns: direct
  EXPECT_EQ(small.report().method, Method::cholmod);
  DirichletOptions large;
  large.solver.direct_max_unknowns = 100;  // stands in for a mesh beyond the threshold
  DirichletProblem big(p.K, p.boundary, large);
  EXPECT_EQ(big.report().method, Method::cg);
  EXPECT_LT((big.solve(b, g) - small.solve(b, g)).norm(), 1e-7 * small.solve(b, g).norm());
  DirichletOptions indefinite;
  indefinite.kind = MatrixKind::symmetric_indefinite;
  EXPECT_EQ(DirichletProblem(p.K, p.boundary, indefinite).report().method, Method::umfpack);
}

TEST(Solvers, MethodNamesRoundTripAndUnknownNameListsThem) {
  for (Method m : available_methods()) EXPECT_EQ(method_from_name(to_string(m)), m);
  try {
    method_from_name("foo");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\"foo\""), std::string::npos) << what;
    for (const char* name : {"automatic", "cholmod", "umfpack", "spqr", "cg", "ldlt"})
      EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

// --- factor once, solve many ----------------------------------------------

TEST(Solvers, FactorOnceSolveManyMatchesRefactoring) {
  const Poisson& p = box8();
  DirichletProblem probe(p.K, p.boundary);
  const std::vector<Index>& free = probe.free_indices();
  const auto n = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd B(n, 3);
  for (int j = 0; j < 3; ++j) B.col(j) = random_vector(n, 11 + j);
  const SparseMatrix A = interior_block(p.K, free);
  for (SolverOptions o : spd_methods()) {
    SCOPED_TRACE(label(o));
    o.estimate_condition = false;
    LinearSolver once(o);
    once.factor(A, MatrixKind::spd);
    const Eigen::MatrixXd all = once.solve_many(B);
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXd again = once.solve(B.col(j));
      LinearSolver fresh(o);
      fresh.factor(A, MatrixKind::spd);
      const Eigen::VectorXd refactored = fresh.solve(B.col(j));
      EXPECT_EQ(again, refactored) << "column " << j;  // same factor, same arithmetic
      // Several columns at once may take other BLAS kernels: roundoff only.
      EXPECT_LT((all.col(j) - again).norm(), 1e-12 * again.norm()) << "column " << j;
    }
  }
}

TEST(Solvers, DirichletProblemSolvesManyRightHandSidesAndValues) {
  const Poisson& p = box8();
  const Eigen::Index n = p.K.rows();
  const auto nb = static_cast<Eigen::Index>(p.boundary.size());
  Eigen::MatrixXd B(n, 2), G(nb, 2);
  B.col(0) = p.M * sample(p, source);
  B.col(1) = random_vector(n, 5);
  G.col(0) = restrict_to(sample(p, exact), p.boundary);
  G.col(1) = random_vector(nb, 6);
  DirichletProblem problem(p.K, p.boundary);
  const Eigen::MatrixXd X = problem.solve_many(B, G);
  for (int j = 0; j < 2; ++j) {
    DirichletProblem single(p.K, p.boundary);
    EXPECT_LT((X.col(j) - single.solve(B.col(j), G.col(j))).norm(), 1e-12 * X.col(j).norm());
  }
  // The same values for every column (|B| × 1).
  const Eigen::MatrixXd shared = problem.solve_many(B, G.col(0));
  EXPECT_LT((shared.col(0) - X.col(0)).norm(), 1e-12 * X.col(0).norm());
  EXPECT_THROW(problem.solve_many(B, Eigen::MatrixXd(nb - 1, 2)), InputError);
}

// --- residual histories (SolveReport::residual_history) ------------------

// CG from x₀ = 0: one entry per iteration and the start, from 1 down to the
// reported (true) residual, every entry before the last above the tolerance
// (CG stops at the first below it). Not asserted: monotonic decrease.
void expect_cg_history(const SolveReport& r, double tolerance) {
  const std::vector<double>& h = r.residual_history;
  ASSERT_EQ(h.size(), static_cast<std::size_t>(r.iterations) + 1);
  EXPECT_EQ(h.front(), 1.0);
  EXPECT_EQ(h.back(), r.relative_residual);
  EXPECT_LE(h.back(), tolerance);
  for (std::size_t i = 0; i + 1 < h.size(); ++i) {
    EXPECT_TRUE(std::isfinite(h[i])) << "entry " << i;
    EXPECT_GT(h[i], tolerance) << "entry " << i;
  }
}

TEST(Solvers, CgResidualHistoryRunsFromOneToTheReportedResidual) {
  const Poisson& p = box8();
  const Eigen::VectorXd b = p.M * sample(p, source);
  const Eigen::VectorXd g = restrict_to(sample(p, exact), p.boundary);
  for (const Preconditioner preconditioner : {Preconditioner::diagonal, Preconditioner::incomplete_cholesky}) {
    SCOPED_TRACE(to_string(preconditioner));
    DirichletOptions d;
    d.solver = with(Method::cg, preconditioner);
    DirichletProblem problem(p.K, p.boundary, d);
    problem.solve(b, g);
    EXPECT_GT(problem.report().iterations, 5);
    expect_cg_history(problem.report(), d.solver.cg_tolerance);
    // A tighter tolerance takes more iterations and ends lower.
    DirichletOptions tight = d;
    tight.solver.cg_tolerance = 1e-13;
    DirichletProblem tighter(p.K, p.boundary, tight);
    tighter.solve(b, g);
    EXPECT_GT(tighter.report().iterations, problem.report().iterations);
    expect_cg_history(tighter.report(), tight.solver.cg_tolerance);
  }
}

TEST(Solvers, CgResidualHistoryOfSeveralColumnsIsTheWorstColumn) {
  const Poisson& p = box8();
  DirichletProblem probe(p.K, p.boundary);
  const auto n = static_cast<Eigen::Index>(probe.free_indices().size());
  // A smooth load converges faster than random ones: columns of different lengths.
  Eigen::MatrixXd B(n, 3);
  B.col(0) = Eigen::VectorXd::Ones(n);
  B.col(1) = random_vector(n, 31);
  B.col(2) = Eigen::VectorXd::Zero(n);  // residual 0 throughout
  const SparseMatrix A_II = interior_block(p.K, probe.free_indices());
  LinearSolver several(with(Method::cg));
  several.factor(A_II, MatrixKind::spd);
  several.solve_many(B);
  const SolveReport all = several.report();
  expect_cg_history(all, 1e-10);
  std::size_t longest = 0, shortest_nonzero = 0;
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE("column " + std::to_string(j));
    LinearSolver single(with(Method::cg));
    single.factor(A_II, MatrixKind::spd);
    single.solve(B.col(j));
    const std::vector<double>& h = single.report().residual_history;
    longest = std::max(longest, h.size());
    if (j < 2) shortest_nonzero = shortest_nonzero ? std::min(shortest_nonzero, h.size()) : h.size();
    if (j == 2) {
      EXPECT_EQ(h, std::vector<double>{0.0});
      continue;
    }
    // The same arithmetic per column: the worst column's entries bound each
    // column's (CG's recurrence; the last entry is the true residual).
    for (std::size_t i = 0; i + 1 < h.size(); ++i) EXPECT_GE(all.residual_history[i], h[i]) << "entry " << i;
  }
  EXPECT_EQ(all.residual_history.size(), longest);
  EXPECT_LT(shortest_nonzero, longest) << "the columns stop at different iterations";
}

TEST(Solvers, DirectResidualHistoryIsTheOneResidual) {
  const Poisson& p = box8();
  const Eigen::VectorXd b = p.M * sample(p, source);
  const Eigen::VectorXd g = restrict_to(sample(p, exact), p.boundary);
  for (const Method method : {Method::cholmod, Method::umfpack, Method::ldlt, Method::spqr}) {
    SCOPED_TRACE(to_string(method));
    DirichletOptions d;
    d.solver.method = method;
    DirichletProblem problem(p.K, p.boundary, d);
    problem.solve(b, g);
    EXPECT_EQ(problem.report().residual_history, std::vector<double>{problem.report().relative_residual});
    EXPECT_LT(problem.report().relative_residual, 1e-12);
  }
}

TEST(Solvers, PureNeumannResidualHistoryEndsAtTheResidualOfEveryRow) {
  const Poisson& p = box8();
  const Eigen::VectorXd load = p.K * random_vector(p.K.rows(), 41) + Eigen::VectorXd::Constant(p.K.rows(), 0.3);
  DirichletOptions d;
  d.solver.method = Method::cg;
  d.constant_kernel = ConstantKernel::mean_zero;
  DirichletProblem problem(p.K, {}, d);
  problem.solve(load);
  expect_cg_history(problem.report(), 1e-10);
}

// --- indefinite and singular systems --------------------------------------

TEST(Solvers, IndefiniteShiftedLaplacianFailsCholmodAndSolvesWithUmfpackAndLdlt) {
  // K − σM with σ = 45 between the first two Dirichlet eigenvalues of the
  // unit cube (3π² ≈ 29.6 and 6π² ≈ 59.2): symmetric, indefinite, nonsingular.
  const Poisson& p = box8();
  const SparseMatrix shifted = p.K - 45.0 * p.M;
  const Eigen::VectorXd x_star = random_vector(p.K.rows(), 9);
  const Eigen::VectorXd b = shifted * x_star;
  const Eigen::VectorXd g = restrict_to(x_star, p.boundary);
  DirichletOptions chol;
  chol.solver.method = Method::cholmod;
  try {
    DirichletProblem problem(shifted, p.boundary, chol);
    FAIL() << "no exception";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not positive definite"), std::string::npos) << what;
    EXPECT_NE(what.find("column"), std::string::npos) << what;
  }
  for (Method m : {Method::umfpack, Method::ldlt}) {
    SCOPED_TRACE(to_string(m));
    DirichletOptions d;
    d.kind = MatrixKind::symmetric_indefinite;
    d.solver = with(m);
    DirichletProblem problem(shifted, p.boundary, d);
    const Eigen::VectorXd x = problem.solve(b, g);
    EXPECT_LT(problem.report().relative_residual, 1e-12);
    EXPECT_LT((x - x_star).norm(), forward_tolerance(d.solver, problem.report().condition_estimate) * x_star.norm());
  }
  // CHOLMOD and CG refuse a kind that is not SPD up front.
  LinearSolver cg(with(Method::cg));
  EXPECT_THROW(cg.factor(shifted, MatrixKind::symmetric_indefinite), InputError);
}

TEST(Solvers, PureNeumannSingularIsDetectedWithAClearMessage) {
  const Poisson& p = box8();
  for (Method m : {Method::automatic, Method::cholmod, Method::umfpack, Method::ldlt, Method::cg}) {
    SCOPED_TRACE(to_string(m));
    DirichletOptions d;
    d.solver.method = m;
    try {
      DirichletProblem problem(p.K, {}, d);
      FAIL() << "no exception";
    } catch (const SolverError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("singular: the constant is in the kernel"), std::string::npos) << what;
      EXPECT_NE(what.find("fix a value"), std::string::npos) << what;
    }
  }
  // Without the check, the backends' own diagnostics still refuse it.
  SolverOptions unchecked = with(Method::umfpack);
  unchecked.constant_kernel_tolerance = 0;
  LinearSolver umfpack(unchecked);
  const SparseMatrix exactly_singular = [] {
    SparseMatrix A(3, 3);  // path graph Laplacian: exact zero pivot
    A.insert(0, 0) = 1, A.insert(0, 1) = -1, A.insert(1, 0) = -1, A.insert(1, 1) = 2;
    A.insert(1, 2) = -1, A.insert(2, 1) = -1, A.insert(2, 2) = 1;
    return A;
  }();
  try {
    umfpack.factor(exactly_singular, MatrixKind::general);
    FAIL() << "no exception";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

TEST(Solvers, PinnedAndMeanZeroNeumannVariantsSolve) {
  const Poisson& p = box8();
  const Eigen::VectorXd x_star = random_vector(p.K.rows(), 21);
  const Eigen::VectorXd b = p.K * x_star;  // compatible: 1ᵀb = 0
  {
    DirichletOptions d;
    d.constant_kernel = ConstantKernel::pin;
    d.pin_index = 17;
    d.pin_value = 2.5;
    DirichletProblem problem(p.K, {}, d);
    const Eigen::VectorXd x = problem.solve(b);
    EXPECT_EQ(x[17], 2.5);
    const Eigen::VectorXd shift = x - x_star;  // a constant
    EXPECT_LT((shift.array() - shift[0]).abs().maxCoeff(), 1e-9 * x_star.norm());
    EXPECT_LT(problem.report().relative_residual, 1e-10);
  }
  {
    // An incompatible load: its constant part is projected away.
    const Eigen::VectorXd load = b + Eigen::VectorXd::Constant(b.size(), 0.3);
    const Eigen::VectorXd w = p.M.diagonal();
    DirichletOptions d;
    d.constant_kernel = ConstantKernel::mean_zero;
    d.mean_weights = w;  // the L² mean
    DirichletProblem problem(p.K, {}, d);
    const Eigen::VectorXd x = problem.solve(load);
    EXPECT_LT(std::abs(w.dot(x)), 1e-12 * w.sum() * x.lpNorm<Eigen::Infinity>());
    const Eigen::VectorXd expected = x_star.array() - w.dot(x_star) / w.sum();
    EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());
    EXPECT_LT(problem.report().relative_residual, 1e-10);
  }
  {
    // SPQR's rank-revealing QR takes the singular matrix as it is.
    LinearSolver spqr(with(Method::spqr));
    spqr.factor(p.K, MatrixKind::spd);
    EXPECT_EQ(spqr.report().rank, p.K.rows() - 1);
    const Eigen::VectorXd x = spqr.solve(b);
    EXPECT_LT(spqr.report().relative_residual, 1e-10);
    const Eigen::VectorXd shift = x - x_star;
    EXPECT_LT((shift.array() - shift.mean()).abs().maxCoeff(), 1e-8 * x_star.norm());
  }
  // pin / mean_zero with Dirichlet indices is a contradiction.
  DirichletOptions d;
  d.constant_kernel = ConstantKernel::pin;
  EXPECT_THROW(DirichletProblem(p.K, p.boundary, d), InputError);
}

// --- bad input and failures -------------------------------------------------

TEST(Solvers, NonFiniteInputIsRejected) {
  const Poisson& p = box8();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SparseMatrix A = p.K;
    A.coeffRef(5, 5) = bad;
    LinearSolver solver;
    try {
      solver.factor(A, MatrixKind::spd);
      FAIL() << "no exception";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("(5, 5)"), std::string::npos) << e.what();
    }
    DirichletProblem problem(p.K, p.boundary);
    Eigen::VectorXd b = Eigen::VectorXd::Ones(p.K.rows());
    b[3] = bad;
    EXPECT_THROW(problem.solve(b, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.boundary.size()))), InputError);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.boundary.size()));
    g[0] = bad;
    EXPECT_THROW(problem.solve(Eigen::VectorXd::Ones(p.K.rows()), g), InputError);
  }
}

TEST(Solvers, SizeMismatchesNameBothSizes) {
  const Poisson& p = box8();
  LinearSolver solver;
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(3)), InputError);  // before factor
  solver.factor(p.K + p.M, MatrixKind::spd);
  try {
    solver.solve(Eigen::VectorXd::Ones(10));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("10"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(p.K.rows())), std::string::npos) << what;
  }
  SparseMatrix rectangular(4, 3);
  rectangular.insert(0, 0) = 1;
  try {
    solver.factor(rectangular, MatrixKind::general);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 × 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DirichletProblem(p.K, {0, static_cast<Index>(p.K.rows())}), InputError);  // out of range
  EXPECT_THROW(DirichletProblem(p.K, {4, 4}), InputError);                             // repeated
}

TEST(Solvers, WrongKindAndAsymmetryAreInputErrors) {
  const Poisson& p = box8();
  LinearSolver cholmod(with(Method::cholmod));
  EXPECT_THROW(cholmod.factor(p.K + p.M, MatrixKind::general), InputError);
  LinearSolver ldlt(with(Method::ldlt));
  EXPECT_THROW(ldlt.factor(p.K + p.M, MatrixKind::general), InputError);
  SparseMatrix asymmetric = p.K + p.M;
  asymmetric.coeffRef(1, 0) += 0.5;
  EXPECT_THROW(cholmod.factor(asymmetric, MatrixKind::spd), InputError);
  LinearSolver umfpack(with(Method::umfpack));
  umfpack.factor(asymmetric, MatrixKind::general);  // fine as general
  const Eigen::VectorXd x = umfpack.solve(Eigen::VectorXd::Ones(asymmetric.rows()));
  EXPECT_LT(umfpack.report().relative_residual, 1e-12);
  EXPECT_TRUE(x.allFinite());
}

TEST(Solvers, CgNonConvergenceReportsResidualAndIterations) {
  const Poisson& p = box8();
  DirichletOptions d;
  d.solver.method = Method::cg;
  d.solver.cg_max_iterations = 3;
  DirichletProblem problem(p.K, p.boundary, d);
  try {
    problem.solve(p.M * sample(p, source), restrict_to(sample(p, exact), p.boundary));
    FAIL() << "no exception";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not converge"), std::string::npos) << what;
    EXPECT_NE(what.find("relative residual"), std::string::npos) << what;
    EXPECT_NE(what.find("after 3 iterations"), std::string::npos) << what;
  }
}

TEST(Solvers, ScaledOperatorGivesTheSameSolution) {
  // Every tolerance is relative: the system scaled by 1e±8 solves the same.
  const Poisson& p = box8();
  const Eigen::VectorXd b = p.M * sample(p, source);
  const Eigen::VectorXd g = restrict_to(sample(p, exact), p.boundary);
  for (const SolverOptions& o : spd_methods()) {
    SCOPED_TRACE(label(o));
    DirichletOptions d;
    d.solver = o;
    const Eigen::VectorXd x = DirichletProblem(p.K, p.boundary, d).solve(b, g);
    for (double s : {1e-8, 1e8}) {
      const SparseMatrix scaled = s * p.K;
      const Eigen::VectorXd xs = DirichletProblem(scaled, p.boundary, d).solve(s * b, g);
      EXPECT_LT((xs - x).norm(), (o.method == Method::cg ? 1e-8 : 1e-12) * x.norm()) << "scale " << s;
    }
  }
}

}  // namespace
