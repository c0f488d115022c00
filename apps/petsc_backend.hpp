#pragma once
// The PETSc component behind the demos' solver names (docs/petsc.md):
// SLEPc's Krylov–Schur for the eigen demos (`--solver slepc`), and what
// `--backend petsc` selects.

#include <dec/solvers/eigen.hpp>
#include <dec/solvers/maxwell.hpp>

#include <functional>

#include <string>
#include <vector>

namespace dec::cli::petsc_backend {

/// True when this dec was built with dec::petsc.
bool available();

/// The solver names that run on PETSc: petsc-amg, petsc-jacobi (CG) and
/// slepc (Krylov–Schur).
bool is_petsc_solver(const std::string& name);

/// dec::petsc::eigenpairs (SLEPc's Krylov–Schur, shift-and-invert, MUMPS)
/// on MPI_COMM_WORLD, reported as the serial solver's EigenResult; the
/// shift is options.shift or dec::solvers::default_shift(K, M), and the
/// constraint G (null: none) is applied by dec::petsc.
/// @throws InputError when dec was built without dec::petsc.
solvers::EigenResult slepc_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, const SparseMatrix* G, Index count,
                                      const solvers::EigenOptions& options);

/// MUMPS's inertia count through dec::petsc (LDLᵀ with pivoting; on all
/// ranks under mpirun) in the serial solvers' form.
/// @throws InputError naming `option` when dec was built without dec::petsc.
std::function<solvers::Inertia(const SparseMatrix&)> mumps_inertia(const std::string& option);

/// Whether MUMPS's inertia count is worth starting PETSc for on a pencil
/// of `unknowns` rows: dec::petsc built, and PETSc already running or the
/// matrix large enough. Measured (dec maxwell cavity, one process): MPI's
/// and PETSc's start-up 0.24 s; the count of 10,800 unknowns 0.17 s by
/// MUMPS against 0.38 s by CHOLMOD's simplicial LDLᵀ, of 4,356 0.024 s
/// against 0.083 s: the break-even is about 12,000.
bool mumps_pays(Index unknowns);

/// "slepc x2" under two ranks, the name alone on one.
std::string with_ranks(const std::string& name);

/// The --solver list under `--backend petsc`: `fallback` when none was
/// given, else the given names, every one a PETSc solver.
/// @throws InputError naming the option otherwise, when `fallback` is
///         empty (the demo has none) or dec was built without dec::petsc.
std::vector<std::string> backend_solvers(const std::vector<std::string>& given, const std::string& fallback);

}  // namespace dec::cli::petsc_backend
