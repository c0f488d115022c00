#pragma once
// Combinatorics of the faces of one n-simplex with vertex positions
// {0..n}: its k-faces are the (k+1)-subsets, numbered in lexicographic
// order. Every table the complex builds per top simplex (its k-face ids)
// uses this numbering, so incidences between faces of different degrees
// follow from these small tables without any search.

#include <cstdint>
#include <vector>

namespace dec::detail {

/// n choose k for small arguments (0 when k < 0 or k > n).
long long binomial(int n, int k);
/// n! as a double (volumes of reference simplices, quadrature weights).
double factorial(int n);

class LocalFaces {
 public:
  /// Faces of a top simplex of dimension n (n ≤ 20: 2^21 local faces).
  explicit LocalFaces(int n);

  int dimension() const { return n_; }
  /// C(n+1, k+1): number of k-faces of the top simplex.
  int count(int k) const { return static_cast<int>(subsets_[k].size()); }
  /// Bitmask of vertex positions of local k-face j.
  std::uint32_t mask(int k, int j) const { return subsets_[k][j]; }
  /// Vertex positions of local k-face j, ascending (k+1 entries).
  const int* positions(int k, int j) const { return &positions_[k][j * (k + 1)]; }
  /// Local (k−1)-face of local k-face j obtained by dropping its i-th
  /// vertex, 0 ≤ i ≤ k (incidence sign (−1)^i).
  int drop(int k, int j, int i) const { return drop_[k][j * (k + 1) + i]; }
  /// Local index of a k-face given by its mask.
  int index(int k, std::uint32_t mask) const;

 private:
  int n_;
  std::vector<std::vector<std::uint32_t>> subsets_;  // [k][j] masks, lexicographic
  std::vector<std::vector<int>> positions_;          // [k][j*(k+1)+i]
  std::vector<std::vector<int>> drop_;               // [k][j*(k+1)+i]
};

}  // namespace dec::detail
