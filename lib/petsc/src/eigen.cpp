// SLEPc's Krylov–Schur with shift-and-invert on a DEC pencil (petsc.hpp,
// docs/petsc.md "Eigenproblems").
//
// The shifted operator is SLEPc's own (STSINVERT builds K − σM and hands
// it to its KSP); its preconditioner is a shell that factors that matrix
// with MUMPS and, for a constrained problem, projects every result onto
// the M-orthogonal complement of range(G). With KSPPREONLY the spectral
// transformation then applies P (K − σM)⁻¹ M, which is M-self-adjoint on
// range(P) (the serial dec::solvers::smallest_eigenpairs does the same
// with Spectra's Lanczos).

#include "rayleigh_ritz.hpp"
#include "support.hpp"

#include <dec/error.hpp>

#include <slepceps.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>

namespace dec::petsc {
namespace {

using detail::check;
using detail::to_petsc;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr const char* who = "petsc::eigenpairs: ";

// The whole of a distributed vector, on every rank.
Eigen::VectorXd whole(Vec v) {
  VecScatter scatter;
  Vec all;
  check(VecScatterCreateToAll(v, &scatter, &all), "VecScatterCreateToAll");
  check(VecScatterBegin(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
  check(VecScatterEnd(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
  PetscInt n = 0;
  check(VecGetSize(all, &n), "VecGetSize");
  const PetscScalar* values = nullptr;
  check(VecGetArrayRead(all, &values), "VecGetArrayRead");
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(values, n);
  check(VecRestoreArrayRead(all, &values), "VecRestoreArrayRead");
  VecScatterDestroy(&scatter);
  VecDestroy(&all);
  return x;
}

// This rank's entries of a vector every rank holds whole.
void set_local(Vec v, const Eigen::VectorXd& x) {
  PetscInt begin = 0, end = 0;
  check(VecGetOwnershipRange(v, &begin, &end), "VecGetOwnershipRange");
  PetscScalar* local = nullptr;
  check(VecGetArray(v, &local), "VecGetArray");
  for (PetscInt i = begin; i < end; ++i) local[i - begin] = x[i];
  check(VecRestoreArray(v, &local), "VecRestoreArray");
}

// The direct solver of an SPD (or, definite = false, symmetric indefinite)
// matrix on `comm`: on one rank CHOLMOD for an SPD one where PETSc has it
// (its solves took half MUMPS's time in the box(24) cavity: 4.9 against
// 8.2-10.6 s for the same 294), else MUMPS (parallel; LDLᵀ with pivoting).
const char* direct_solver(MPI_Comm comm, bool definite) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1 && definite) {
    PetscBool found = PETSC_FALSE, found_type = PETSC_FALSE;
    PetscErrorCode (*create)(Mat, MatFactorType, Mat*) = nullptr;
    if (MatSolverTypeGet(MATSOLVERCHOLMOD, MATSEQAIJ, MAT_FACTOR_CHOLESKY, &found, &found_type, &create) == 0 &&
        found && found_type)
      return MATSOLVERCHOLMOD;
  }
  return MATSOLVERMUMPS;
}

// x ← x − G (GᵀMG)⁻¹ GᵀM x, with GᵀMG factored once (direct_solver).
class Projector {
 public:
  Projector(Mat G, Mat M) : G_(G) {
    Mat MG = nullptr, L = nullptr;
    check(MatMatMult(M, G, MAT_INITIAL_MATRIX, PETSC_DEFAULT, &MG), "MatMatMult(M, G)");
    MG_ = Matrix(MG);
    check(MatTransposeMatMult(G, MG, MAT_INITIAL_MATRIX, PETSC_DEFAULT, &L), "MatTransposeMatMult(G, MG)");
    L_ = Matrix(L);
    check(MatSetOption(L, MAT_SPD, PETSC_TRUE), "MatSetOption(MAT_SPD)");
    check(KSPCreate(PetscObjectComm(reinterpret_cast<PetscObject>(G)), &ksp_), "KSPCreate");
    check(KSPSetOptionsPrefix(ksp_, "dec_projector_"), "KSPSetOptionsPrefix");
    check(KSPSetOperators(ksp_, L, L), "KSPSetOperators");
    check(KSPSetType(ksp_, KSPPREONLY), "KSPSetType(preonly)");
    PC pc;
    check(KSPGetPC(ksp_, &pc), "KSPGetPC");
    check(PCSetType(pc, PCCHOLESKY), "PCSetType(cholesky)");
    check(PCFactorSetMatSolverType(pc, direct_solver(PetscObjectComm(reinterpret_cast<PetscObject>(G)), true)),
          "PCFactorSetMatSolverType");
    check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
    check(KSPSetUp(ksp_), "KSPSetUp (the factorisation of GᵀMG)");
    Vec w, p, t;
    check(MatCreateVecs(L, &p, &w), "MatCreateVecs");
    check(MatCreateVecs(G, nullptr, &t), "MatCreateVecs");
    w_ = Vector(w), p_ = Vector(p), t_ = Vector(t);
  }
  ~Projector() { KSPDestroy(&ksp_); }
  Projector(const Projector&) = delete;
  Projector& operator=(const Projector&) = delete;

  PetscErrorCode apply(Vec y) const {
    PetscCall(MatMultTranspose(MG_.get(), y, w_.get()));
    PetscCall(KSPSolve(ksp_, w_.get(), p_.get()));
    PetscCall(MatMult(G_, p_.get(), t_.get()));
    PetscCall(VecAXPY(y, -1.0, t_.get()));
    return 0;
  }

 private:
  Mat G_;
  Matrix MG_, L_;
  KSP ksp_ = nullptr;
  Vector w_, p_, t_;
};

// The shell preconditioner of SLEPc's KSP: a direct solver on the matrix
// the spectral transformation built (K − σM), then the projection.
struct Shell {
  PC factor = nullptr;
  const Projector* projector = nullptr;
  bool definite = false;  // σ < 0: K − σM is SPD
  const char* solver = MATSOLVERMUMPS;
  int factorizations = 0;
  long long applications = 0, factor_entries = 0;
  double factor_seconds = 0, solve_seconds = 0;
  ~Shell() {
    if (factor) PCDestroy(&factor);
  }
};

PetscErrorCode shell_setup(PC pc) {
  Shell* s = nullptr;
  PetscCall(PCShellGetContext(pc, &s));
  const Clock::time_point start = Clock::now();
  Mat A, P;
  PetscCall(PCGetOperators(pc, &A, &P));
  PetscCall(MatSetOption(P, MAT_SYMMETRIC, PETSC_TRUE));
  if (s->definite) PetscCall(MatSetOption(P, MAT_SPD, PETSC_TRUE));
  if (!s->factor) {
    PetscCall(PCCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), &s->factor));
    PetscCall(PCSetOptionsPrefix(s->factor, "dec_shift_"));
    PetscCall(PCSetType(s->factor, PCCHOLESKY));
    PetscCall(PCFactorSetMatSolverType(s->factor, s->solver));
    PetscCall(PCSetFromOptions(s->factor));
  }
  PetscCall(PCSetOperators(s->factor, P, P));
  PetscCall(PCSetUp(s->factor));
  Mat F;
  PetscCall(PCFactorGetMatrix(s->factor, &F));
  MatSolverType used = nullptr;
  PetscCall(MatFactorGetSolverType(F, &used));
  s->solver = used;
  PetscInt entries = 0;
  if (std::string(used) == MATSOLVERMUMPS && MatMumpsGetInfog(F, 29, &entries) == 0) s->factor_entries = entries;
  ++s->factorizations;
  s->factor_seconds += since(start);
  return 0;
}

PetscErrorCode shell_apply(PC pc, Vec x, Vec y) {
  Shell* s = nullptr;
  PetscCall(PCShellGetContext(pc, &s));
  const Clock::time_point start = Clock::now();
  PetscCall(PCApply(s->factor, x, y));
  if (s->projector) PetscCall(s->projector->apply(y));
  ++s->applications;
  s->solve_seconds += since(start);
  return 0;
}

// An EPS and what it owns, destroyed together.
struct Solver {
  EPS eps = nullptr;
  ~Solver() {
    if (eps) EPSDestroy(&eps);
  }
};

using Ritz = dec::detail::RitzPairs;

Ritz rayleigh_ritz(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& V, Index keep, double sigma) {
  Ritz pairs;
  if (!dec::detail::rayleigh_ritz(K, M, V, keep, sigma, pairs))
    throw Error(std::string(who) + "the converged vectors are linearly dependent in the M-inner product");
  return pairs;
}

double norm_inf(const SparseMatrix& A) {
  Eigen::VectorXd row = Eigen::VectorXd::Zero(A.rows());
  for (Index c = 0; c < A.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(A, c); it; ++it) row[it.row()] += std::abs(it.value());
  return A.rows() > 0 ? row.maxCoeff() : 0.0;
}

// The deterministic start vector (the same on any number of ranks).
Eigen::VectorXd start_vector(Index n) {
  Eigen::VectorXd x(n);
  for (Index i = 0; i < n; ++i) x[i] = std::fmod(0.6180339887498949 * static_cast<double>(i + 1), 1.0) - 0.5;
  return x;
}

}  // namespace

EigenReport eigenpairs(const SparseMatrix& K, const SparseMatrix& M, Index count, const EigenOptions& options,
                       MPI_Comm comm) {
  Clock::time_point start = Clock::now();
  const Index n = K.rows();
  if (K.cols() != n || M.rows() != n || M.cols() != n) {
    std::ostringstream message;
    message << who << "K (" << K.rows() << " × " << K.cols() << ") and M (" << M.rows() << " × " << M.cols()
            << ") must be square and of the same size";
    throw InputError(message.str());
  }
  if (count < 1 || count >= n)
    throw InputError(std::string(who) + "count = " + std::to_string(count) +
                     " must satisfy 1 ≤ count < n = " + std::to_string(n));
  const Index ncv = options.ncv > 0 ? options.ncv : std::min<Index>(n, std::max<Index>(2 * count + 1, 20));
  if (ncv <= count || ncv > n)
    throw InputError(std::string(who) + "ncv = " + std::to_string(ncv) +
                     " must satisfy count = " + std::to_string(count) + " < ncv ≤ n = " + std::to_string(n));
  if (!std::isfinite(options.shift) || !(options.tolerance > 0) || options.max_iterations <= 0 ||
      options.max_deflation_rounds < 0) {
    std::ostringstream message;
    message << who << "the shift (" << options.shift << ") must be finite, the tolerance (" << options.tolerance
            << ") and max_iterations (" << options.max_iterations << ") positive, max_deflation_rounds ("
            << options.max_deflation_rounds << ") ≥ 0";
    throw InputError(message.str());
  }
  const SparseMatrix* G = options.constraint;
  if (G && G->rows() != n)
    throw InputError(std::string(who) + "the constraint has " + std::to_string(G->rows()) +
                     " rows, not n = " + std::to_string(n));
  initialize_once();  // not timed: MPI's start-up, once per process
  start = Clock::now();
  if (comm == MPI_COMM_NULL) comm = PETSC_COMM_WORLD;
  const double sigma = options.shift;
  EigenReport report;
  report.shift = sigma;
  MPI_Comm_size(comm, &report.ranks);

  const Matrix A = detail::distributed(K, comm), B = detail::distributed(M, comm);
  check(MatSetOption(A.get(), MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption(MAT_SYMMETRIC)");
  check(MatSetOption(B.get(), MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption(MAT_SYMMETRIC)");
  Matrix gradient;
  std::unique_ptr<Projector> projector;
  if (G && G->cols() > 0) {
    const Clock::time_point projector_start = Clock::now();
    gradient = detail::distributed(*G, comm);
    projector = std::make_unique<Projector>(gradient.get(), B.get());
    report.projector_seconds = since(projector_start);
  }

  Shell shell;
  shell.projector = projector.get();
  shell.definite = sigma < 0;
  shell.solver = direct_solver(comm, shell.definite);
  Solver solver;
  check(EPSCreate(comm, &solver.eps), "EPSCreate");
  EPS eps = solver.eps;
  check(EPSSetOperators(eps, A.get(), B.get()), "EPSSetOperators");
  check(EPSSetProblemType(eps, EPS_GHEP), "EPSSetProblemType(GHEP)");
  check(EPSSetType(eps, EPSKRYLOVSCHUR), "EPSSetType(krylovschur)");
  check(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE), "EPSSetWhichEigenpairs");
  check(EPSSetTarget(eps, sigma), "EPSSetTarget");
  check(EPSSetDimensions(eps, to_petsc(count), to_petsc(ncv), PETSC_DEFAULT), "EPSSetDimensions");
  check(EPSSetTolerances(eps, options.tolerance, options.max_iterations), "EPSSetTolerances");
  check(EPSSetFromOptions(eps), "EPSSetFromOptions");  // -eps_monitor, -eps_view, …
  // The transformation is ours whatever the options say: shift-and-invert
  // through the shell (MUMPS, then the projection).
  ST st;
  check(EPSGetST(eps, &st), "EPSGetST");
  check(STSetType(st, STSINVERT), "STSetType(sinvert)");
  KSP ksp;
  check(STGetKSP(st, &ksp), "STGetKSP");
  check(KSPSetType(ksp, KSPPREONLY), "KSPSetType(preonly)");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  check(PCSetType(pc, PCSHELL), "PCSetType(shell)");
  check(PCShellSetContext(pc, &shell), "PCShellSetContext");
  check(PCShellSetSetUp(pc, shell_setup), "PCShellSetSetUp");
  check(PCShellSetApply(pc, shell_apply), "PCShellSetApply");
  check(PCShellSetName(pc, "MUMPS on K - sigma M, then the constraint's projection"), "PCShellSetName");

  Vec v0;
  check(MatCreateVecs(A.get(), &v0, nullptr), "MatCreateVecs");
  const Vector initial(v0);
  const auto set_start = [&] {
    set_local(v0, start_vector(n));
    if (projector) check(projector->apply(v0), "the start vector's projection");
    check(EPSSetInitialSpace(eps, 1, &v0), "EPSSetInitialSpace");
  };
  // One run: the converged pairs, nearest σ first, gathered on every rank.
  const auto run = [&](Index wanted, std::vector<double>& values, Eigen::MatrixXd& vectors) {
    set_start();
    check(EPSSolve(eps), "EPSSolve (Krylov–Schur, shift-and-invert)");
    PetscInt converged = 0, restarts = 0;
    check(EPSGetConverged(eps, &converged), "EPSGetConverged");
    check(EPSGetIterationNumber(eps, &restarts), "EPSGetIterationNumber");
    report.restarts += static_cast<int>(restarts);
    const Index kept = std::min<Index>(converged, wanted);
    values.clear();
    vectors.resize(n, kept);
    for (Index j = 0; j < kept; ++j) {
      PetscScalar real = 0, imaginary = 0;
      check(EPSGetEigenpair(eps, static_cast<PetscInt>(j), &real, &imaginary, v0, nullptr), "EPSGetEigenpair");
      values.push_back(real);
      vectors.col(j) = whole(v0);
    }
  };

  std::vector<double> values;
  Eigen::MatrixXd vectors;
  run(count, values, vectors);
  if (static_cast<Index>(values.size()) < count) {
    EPSConvergedReason reason;
    EPSGetConvergedReason(eps, &reason);
    std::ostringstream message;
    message << who << "Krylov–Schur converged " << values.size() << " of the " << count
            << " pairs nearest σ = " << sigma << " (" << EPSConvergedReasons[reason] << ", " << report.restarts
            << " restarts, ncv = " << ncv << "); raise max_iterations or ncv, or loosen the tolerance";
    throw Error(message.str());
  }
  Ritz pairs = rayleigh_ritz(K, M, vectors, count, sigma);

  // Krylov–Schur from one start vector sees exactly repeated eigenvalues
  // one copy at a time (in exact arithmetic): rerun deflated against the
  // pairs found, merge whatever is nearer σ than the farthest kept, until
  // a run finds nothing nearer (the serial solver's check, with one pair
  // asked at first and twice as many after a round that found some).
  Index check_count = 1;
  for (int round = 0; round < options.max_deflation_rounds; ++round) {
    const Index remaining = n - pairs.vectors.cols();
    if (remaining < 2) break;
    const Index nev = std::min({check_count, count, remaining - 1});
    std::vector<Vec> basis(static_cast<std::size_t>(pairs.vectors.cols()));
    for (std::size_t j = 0; j < basis.size(); ++j) {
      check(VecDuplicate(v0, &basis[j]), "VecDuplicate");
      set_local(basis[j], pairs.vectors.col(static_cast<Index>(j)));
    }
    check(EPSSetDeflationSpace(eps, static_cast<PetscInt>(basis.size()), basis.data()), "EPSSetDeflationSpace");
    for (Vec& b : basis) VecDestroy(&b);
    check(EPSSetDimensions(eps, to_petsc(nev), to_petsc(std::min(remaining, std::max<Index>(2 * nev + 1, 20))),
                           PETSC_DEFAULT),
          "EPSSetDimensions");
    std::vector<double> found;
    Eigen::MatrixXd found_vectors;
    run(nev, found, found_vectors);
    ++report.deflation_rounds;
    if (found.empty())
      throw Error(std::string(who) + "a deflated check run converged no pair; raise max_iterations or ncv");
    const double farthest = (pairs.values.array() - sigma).abs().maxCoeff();
    std::vector<Index> nearer;
    for (std::size_t j = 0; j < found.size(); ++j)
      if (std::abs(found[j] - sigma) < farthest * (1 - 1e-8)) nearer.push_back(static_cast<Index>(j));
    if (nearer.empty()) {
      report.verified = true;
      break;
    }
    Eigen::MatrixXd candidates(n, pairs.vectors.cols() + static_cast<Index>(nearer.size()));
    candidates.leftCols(pairs.vectors.cols()) = pairs.vectors;
    for (std::size_t j = 0; j < nearer.size(); ++j)
      candidates.col(pairs.vectors.cols() + static_cast<Index>(j)) = found_vectors.col(nearer[j]);
    pairs = rayleigh_ritz(K, M, candidates, count, sigma);
    check_count *= 2;
  }

  report.eigenvalues = pairs.values;
  report.eigenvectors = pairs.vectors;
  const double K_norm = norm_inf(K), M_norm = norm_inf(M);
  report.relative_residuals.resize(count);
  for (Index j = 0; j < count; ++j) {
    const double lambda = report.eigenvalues[j];
    const double denominator = (K_norm + std::abs(lambda) * M_norm) * report.eigenvectors.col(j).norm();
    const double residual = (pairs.K_vectors.col(j) - lambda * pairs.M_vectors.col(j)).norm();
    report.relative_residuals[j] = denominator > 0 ? residual / denominator : residual;
    (lambda < sigma ? report.count_below_shift : report.count_above_shift) += 1;
  }
  report.factorizations = shell.factorizations;
  report.factorization = shell.solver;
  report.factor_entries = shell.factor_entries;
  report.factor_seconds = shell.factor_seconds;
  report.operator_applications = shell.applications;
  report.solve_seconds = shell.solve_seconds;
  report.total_seconds = since(start);
  return report;
}

}  // namespace dec::petsc
