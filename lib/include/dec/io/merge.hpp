#pragma once
/// @file io/merge.hpp
/// Merging coincident vertices: formats that store no shared vertices
/// (STL, assimp's per-corner output, triangle soups) become meshes with
/// shared vertices only through it.

#include <dec/mesh.hpp>
#include <dec/types.hpp>

namespace dec::io {

struct MergeReport {
  Index vertices_before = 0;
  Index vertices_after = 0;
  /// Of the merges, those that needed the tolerance (positions that were
  /// not exactly equal); 0 for an exact merge.
  Index merged_within_tolerance = 0;
};

/// Merges the rows of `vertices` at exactly equal positions (−0.0 equals
/// 0.0) and, when `tolerance` > 0, positions closer than `tolerance` ×
/// the bounding-box diagonal: at a Euclidean distance strictly less than
/// it (transitively: chains of close points merge; any ambient dimension;
/// a tolerance above 1 merges all rows into one). Rewrites `simplices` to
/// the merged rows. Rows are kept in order of first appearance, so the
/// result does not depend on hashing and is the same on every run.
/// Deterministic, O(N log N); distinct positions closer to each other than
/// 2^-40 × the bounding box are compared pairwise.
/// @param[in,out] vertices   #V × N positions, replaced by the merged ones
/// @param[in,out] simplices  #T × (k+1) rows of `vertices`, renumbered
/// @param[out]    first_row  optional: for each merged vertex, the first
///                           input row that went into it
MergeReport merge_coincident_vertices(PositionMatrix& vertices, IndexMatrix& simplices, double tolerance = 0,
                                      Eigen::VectorXi* first_row = nullptr);

}  // namespace dec::io
