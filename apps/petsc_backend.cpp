// The PETSc component behind the demos' solver names (petsc_backend.hpp).

#include "petsc_backend.hpp"

#include <dec/error.hpp>

#ifdef DEC_CLI_PETSC
#include <dec/petsc.hpp>
#endif

namespace dec::cli::petsc_backend {

namespace {
const char* const not_built = "this dec was built without the PETSc component (petsc-dev, slepc-dev)";
}

bool available() {
#ifdef DEC_CLI_PETSC
  return true;
#else
  return false;
#endif
}

bool is_petsc_solver(const std::string& name) {
  return name == "petsc-amg" || name == "petsc-jacobi" || name == "slepc";
}

solvers::EigenResult slepc_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, const SparseMatrix* G, Index count,
                                      const solvers::EigenOptions& options) {
#ifdef DEC_CLI_PETSC
  petsc::EigenOptions p;
  p.shift = options.shift ? *options.shift : solvers::default_shift(K, M);
  p.tolerance = options.tolerance;
  p.max_iterations = options.max_iterations;
  p.ncv = options.ncv;
  p.max_deflation_rounds = options.max_deflation_rounds;
  p.constraint = G;
  const petsc::EigenReport r = petsc::eigenpairs(K, M, count, p);
  solvers::EigenResult e;
  e.eigenvalues = r.eigenvalues;
  e.eigenvectors = r.eigenvectors;
  e.relative_residuals = r.relative_residuals;
  e.shift = r.shift;
  e.factorization.kind = r.shift < 0 ? solvers::MatrixKind::spd : solvers::MatrixKind::symmetric_indefinite;
  e.factorization.factor_seconds = r.factor_seconds;
  e.factorization.nnz_factor = r.factor_entries;
  e.factorization.rows = e.factorization.cols = K.rows();
  e.factorization.nnz_A = K.nonZeros();
  e.iterations = r.restarts;
  e.operator_applications = r.operator_applications;
  e.factor_seconds = r.factor_seconds;
  e.solve_seconds = r.solve_seconds;
  e.total_seconds = r.total_seconds;
  e.constraint_seconds = r.projector_seconds;
  e.deflation_rounds = r.deflation_rounds;
  e.verified = r.verified;
  e.count_below_shift = r.count_below_shift;
  e.count_above_shift = r.count_above_shift;
  return e;
#else
  (void)K, (void)M, (void)G, (void)count, (void)options;
  throw InputError(std::string("--solver slepc: ") + not_built);
#endif
}

std::function<solvers::Inertia(const SparseMatrix&)> mumps_inertia(const std::string& option) {
#ifdef DEC_CLI_PETSC
  (void)option;
  return [](const SparseMatrix& A) {
    // Under mpirun every rank has the matrix: MUMPS factors it on all.
    petsc::initialize_once();
    int ranks = 1;
    MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
    const petsc::Inertia in = petsc::symmetric_inertia(A, ranks > 1 ? PETSC_COMM_WORLD : MPI_COMM_NULL);
    solvers::Inertia out;
    out.negative = in.negative, out.zero = in.zero, out.positive = in.positive;
    out.nnz_factor = in.factor_entries, out.seconds = in.seconds;
    return out;
  };
#else
  throw InputError(option + ": " + not_built);
#endif
}

bool mumps_pays(Index unknowns) {
#ifdef DEC_CLI_PETSC
  PetscBool running = PETSC_FALSE;
  PetscInitialized(&running);
  return running || unknowns > 12000;
#else
  (void)unknowns;
  return false;
#endif
}

std::string with_ranks(const std::string& name) {
#ifdef DEC_CLI_PETSC
  petsc::initialize_once();
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size > 1) return name + " x" + std::to_string(size);
#endif
  return name;
}

std::vector<std::string> backend_solvers(const std::vector<std::string>& given, const std::string& fallback) {
  if (!available()) throw InputError(std::string("--backend petsc: ") + not_built);
  if (fallback.empty()) throw InputError("--backend petsc: this demo has no PETSc solver (docs/petsc.md)");
  if (given.empty()) return {fallback};
  for (const std::string& s : given)
    if (!is_petsc_solver(s))
      throw InputError("--backend petsc with --solver " + s + ": not a PETSc solver (this demo's is " + fallback +
                       "); drop --backend petsc to run the serial ones");
  return given;
}

}  // namespace dec::cli::petsc_backend
