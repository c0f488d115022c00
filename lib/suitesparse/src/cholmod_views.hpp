#pragma once
// Non-owning CHOLMOD views of Eigen storage, for the cholmod_l_* and
// SuiteSparseQR calls (private to dec::suitesparse).

#include "backend.hpp"

#include <cholmod.h>

namespace dec::solvers {

/// A's values with `index`'s long indices; stype −1 reads the lower
/// triangle (symmetric), 0 the whole matrix.
inline cholmod_sparse cholmod_view(const SparseMatrix& A, LongIndexCopy& index, int stype) {
  cholmod_sparse view{};
  view.nrow = static_cast<size_t>(A.rows());
  view.ncol = static_cast<size_t>(A.cols());
  view.nzmax = static_cast<size_t>(A.nonZeros());
  view.p = index.outer.data();
  view.i = index.inner.data();
  view.x = const_cast<double*>(A.valuePtr());  // CHOLMOD does not write through it
  view.stype = stype;
  view.itype = CHOLMOD_LONG;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

/// A contiguous column-major matrix as a cholmod_dense.
inline cholmod_dense cholmod_view(Eigen::MatrixXd& B) {
  cholmod_dense view{};
  view.nrow = static_cast<size_t>(B.rows());
  view.ncol = static_cast<size_t>(B.cols());
  view.nzmax = view.nrow * view.ncol;
  view.d = view.nrow;
  view.x = B.data();
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  return view;
}

}  // namespace dec::solvers
