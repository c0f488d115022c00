#pragma once
/// @file types.hpp
/// The Eigen types the public API takes and returns.

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace dec {

/// Index of a simplex, vertex or row. Eigen's default storage index.
using Index = int;

/// Row-major integer matrix: one simplex (or one record) per row.
using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Vertex positions, #V × N (N = ambient dimension), one vertex per row.
using PositionMatrix = Eigen::MatrixXd;

/// Sparse operators. Column-major with `int` indices (Eigen's default).
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// A read-only row-major view of a column-major matrix's storage: the
/// transpose without a copy. Used for d_k = ∂_{k+1}ᵀ.
using SparseMatrixTransposeView = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>>;

}  // namespace dec
