#include "local_faces.hpp"

#include <algorithm>
#include <stdexcept>

namespace dec::detail {

long long binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  long long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

double factorial(int n) {
  double f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

LocalFaces::LocalFaces(int n) : n_(n), subsets_(n + 1), positions_(n + 1), drop_(n + 1) {
  if (n < 0 || n > 20) throw std::out_of_range("LocalFaces: dimension out of range");
  for (int k = 0; k <= n; ++k) {
    // Lexicographic (k+1)-subsets of {0..n}: start at {0..k}, advance the
    // rightmost position that can move.
    std::vector<int> s(k + 1);
    for (int i = 0; i <= k; ++i) s[i] = i;
    while (true) {
      std::uint32_t m = 0;
      for (int v : s) m |= 1u << v;
      subsets_[k].push_back(m);
      positions_[k].insert(positions_[k].end(), s.begin(), s.end());
      int i = k;
      while (i >= 0 && s[i] == n - k + i) --i;
      if (i < 0) break;
      ++s[i];
      for (int j = i + 1; j <= k; ++j) s[j] = s[j - 1] + 1;
    }
  }
  for (int k = 1; k <= n; ++k) {
    const int c = count(k);
    drop_[k].resize(static_cast<std::size_t>(c) * (k + 1));
    for (int j = 0; j < c; ++j)
      for (int i = 0; i <= k; ++i)
        drop_[k][j * (k + 1) + i] = index(k - 1, mask(k, j) & ~(1u << positions(k, j)[i]));
  }
}

int LocalFaces::index(int k, std::uint32_t m) const {
  // Lexicographic rank of the subset s_0 < … < s_k of {0..n}: for each
  // position i, the subsets that agree before i and have a smaller value
  // v there, C(n − v, k − i) of them for each v.
  long long rank = 0;
  int previous = -1, i = 0;
  for (int v = 0; v <= n_; ++v) {
    if (!(m >> v & 1u)) continue;
    for (int smaller = previous + 1; smaller < v; ++smaller) rank += binomial(n_ - smaller, k - i);
    previous = v;
    ++i;
  }
  if (i != k + 1) throw std::logic_error("LocalFaces::index: not a k-face");
  return static_cast<int>(rank);
}

}  // namespace dec::detail
