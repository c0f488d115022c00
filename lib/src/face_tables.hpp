#pragma once
// The faces of any simplex by its local vertices (internal): the facet
// opposite each local vertex, from the boundary matrices, and the face
// spanned by a mask of local vertices, reached down through those facets.
// Used by the products (wedge.cpp) and the flat (flat.cpp).

#include <dec/complex.hpp>

#include <Eigen/Core>

#include <vector>

namespace dec::detail {

// The facet of each q-simplex opposite its local vertex i (#F_q × (q+1)),
// from ∂_q: the facet missing the i-th vertex.
inline Eigen::MatrixXi opposite_facets(const SimplicialComplex& K, int q) {
  const SparseMatrix& B = K.boundary(q);
  const IndexMatrixView simplices = K.simplices(q), facets = K.simplices(q - 1);
  Eigen::MatrixXi opposite(B.cols(), q + 1);
  for (Index s = 0; s < B.outerSize(); ++s)
    for (SparseMatrix::InnerIterator it(B, s); it; ++it) {
      const Index f = it.row();
      int i = 0;  // both rows ascend: the first position where they differ
      while (i < q && facets(f, i) == simplices(s, i)) ++i;
      opposite(s, i) = static_cast<int>(f);
    }
  return opposite;
}

// Per degree q = 1..p, the opposite-facet tables (index q).
inline std::vector<Eigen::MatrixXi> facet_tables(const SimplicialComplex& K, int p) {
  std::vector<Eigen::MatrixXi> tables(static_cast<std::size_t>(p + 1));
  for (int q = 1; q <= p; ++q) tables[static_cast<std::size_t>(q)] = opposite_facets(K, q);
  return tables;
}

inline int popcount(unsigned m) { return __builtin_popcount(m); }

// The id of the face of q-simplex s spanned by the local vertices in
// `mask`: down through the facet opposite the first local vertex left out.
inline Index face_id(const std::vector<Eigen::MatrixXi>& tables, Index s, int q, unsigned mask) {
  while (popcount(mask) < q + 1) {
    int i = 0;
    while (mask >> i & 1u) ++i;
    s = tables[static_cast<std::size_t>(q)](s, i);
    // Local indices above i move down by one in the facet.
    const unsigned low = mask & ((1u << i) - 1u), high = mask >> (i + 1);
    mask = low | (high << i);
    --q;
  }
  return s;
}

}  // namespace dec::detail
