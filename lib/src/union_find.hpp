#pragma once
/// @file union_find.hpp (internal)
/// Union–find (disjoint sets) with path halving, whose root is the
/// smallest member of each set: sets are then numbered by their first
/// element whatever order the unions come in, which keeps the results
/// that depend on them deterministic (merged vertices in order of first
/// appearance, components numbered by their first element).

#include <algorithm>
#include <numeric>
#include <vector>

namespace dec::detail {

class UnionFind {
 public:
  explicit UnionFind(int size) : parent_(static_cast<std::size_t>(size)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int size() const { return static_cast<int>(parent_.size()); }

  /// The root of `x`'s set: its smallest member.
  int find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      x = parent_[static_cast<std::size_t>(x)] =
          parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(x)])];
    }
    return x;
  }

  /// Joins the sets of `a` and `b`; whether they were two sets.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace dec::detail
