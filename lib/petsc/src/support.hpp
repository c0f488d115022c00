#pragma once
// What the sources of dec::petsc share (not installed).

#include <dec/petsc.hpp>

namespace dec::petsc::detail {

/// A PETSc/SLEPc error code as an Error naming the call and PETSc's message.
void check(PetscErrorCode code, const char* what);

/// An index as PetscInt. @throws InputError beyond PetscInt's range.
PetscInt to_petsc(Index i);

/// A matrix every rank holds whole, as MPIAIJ on `comm`: each rank inserts
/// its contiguous block of rows (PETSc's split), preallocated exactly.
Matrix distributed(const SparseMatrix& A, MPI_Comm comm);

}  // namespace dec::petsc::detail
