#pragma once
// Sort-based enumeration of the distinct k-faces of a pure complex.
//
// Each top simplex contributes its C(n+1, k+1) local k-faces
// ("occurrences", numbered o = t·L + j). Occurrences are bucketed by
// their smallest vertex with a counting sort, and each bucket (a few dozen
// entries on a mesh) is sorted by the remaining vertices packed into one
// 64-bit key. Walking the buckets in order numbers the faces in
// lexicographic order of their sorted vertex tuples. No hashing, no maps.

#include "local_faces.hpp"

#include <cstdint>
#include <vector>

namespace dec::detail {

struct FaceEnumeration {
  std::vector<int> simplices;  // #F × (k+1), lexicographic
  std::vector<int> top_faces;  // #T × L, face id of each occurrence
  int count = 0;               // #F
};

/// `top`: #T rows of n+1 ascending vertex ids in [0, V).
FaceEnumeration enumerate_faces(const std::vector<int>& top, int n, int num_vertices,
                                const LocalFaces& local, int k);

/// Lexicographic order of the rows of `rows` (#R × width, each row
/// ascending, ids in [0, V)); equal rows stay in index order.
std::vector<int> lexicographic_order(const std::vector<int>& rows, int width, int num_vertices);

}  // namespace dec::detail
