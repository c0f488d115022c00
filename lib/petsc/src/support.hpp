#pragma once
// What the sources of dec::petsc share (not installed).

#include <dec/petsc.hpp>

namespace dec::petsc::detail {

/// A PETSc/SLEPc error code as an Error naming the call and PETSc's message.
void check(PetscErrorCode code, const char* what);

/// An index as PetscInt. @throws InputError beyond PetscInt's range.
PetscInt to_petsc(Index i);

}  // namespace dec::petsc::detail
