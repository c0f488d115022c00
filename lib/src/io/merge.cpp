/// @file io/merge.cpp
/// Coincident-vertex merging. Exact: rows are grouped by a hash of their
/// bits (after −0.0 → 0.0), sorted as 64-bit keys, and equal hashes are
/// confirmed by comparing coordinates, so a hash collision never merges
/// distinct points. Tolerance: a grid of cells of the tolerance's size;
/// each point is compared with the points of its own and the neighbouring
/// cells, and close pairs are joined in a union–find (transitive chains).

#include <dec/error.hpp>
#include <dec/io/merge.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace dec::io {
namespace {

std::uint64_t bits_of(double x) {
  if (x == 0) x = 0;  // −0.0 and 0.0 are the same position
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over the running hash.
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

bool same_position(const PositionMatrix& x, Index a, Index b) {
  for (Index c = 0; c < x.cols(); ++c) {
    if (x(a, c) != x(b, c)) return false;
  }
  return true;
}

struct UnionFind {
  explicit UnionFind(Index n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), Index{0});
  }
  Index find(Index a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  }
  // The smaller row becomes the root: the group's root is its first row.
  void join(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[static_cast<std::size_t>(b)] = a;
  }
  std::vector<Index> parent;
};

// Joins the rows at exactly equal positions.
void join_exact(const PositionMatrix& x, UnionFind& groups) {
  const Index n = static_cast<Index>(x.rows());
  std::vector<std::pair<std::uint64_t, Index>> keys(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    std::uint64_t h = 0;
    for (Index c = 0; c < x.cols(); ++c) h = mix(h, bits_of(x(i, c)));
    keys[static_cast<std::size_t>(i)] = {h, i};
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t run = 0; run < keys.size();) {
    std::size_t end = run + 1;
    while (end < keys.size() && keys[end].first == keys[run].first) ++end;
    // Within a run (almost always one position), join each row with the
    // first earlier row at the same position.
    for (std::size_t i = run + 1; i < end; ++i) {
      for (std::size_t j = run; j < i; ++j) {
        if (same_position(x, keys[i].second, keys[j].second)) {
          groups.join(keys[i].second, keys[j].second);
          break;
        }
      }
    }
    run = end;
  }
}

// Joins rows closer than `radius` (Euclidean), counting joins of rows that
// were not already in one group.
Index join_within(const PositionMatrix& x, double radius, UnionFind& groups) {
  const Index n = static_cast<Index>(x.rows());
  const Index dim = static_cast<Index>(x.cols());
  const Eigen::RowVectorXd lower = x.colwise().minCoeff();
  std::vector<std::int64_t> cell(static_cast<std::size_t>(n * dim));
  for (Index i = 0; i < n; ++i) {
    for (Index c = 0; c < dim; ++c) {
      cell[static_cast<std::size_t>(i * dim + c)] = static_cast<std::int64_t>(std::floor((x(i, c) - lower[c]) / radius));
    }
  }
  const auto cell_less = [&](const std::int64_t* a, const std::int64_t* b) {
    return std::lexicographical_compare(a, a + dim, b, b + dim);
  };
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index{0});
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    const std::int64_t* ca = &cell[static_cast<std::size_t>(a * dim)];
    const std::int64_t* cb = &cell[static_cast<std::size_t>(b * dim)];
    return cell_less(ca, cb) || (!cell_less(cb, ca) && a < b);
  });
  const double radius2 = radius * radius;
  Index joined = 0;
  std::vector<std::int64_t> probe(static_cast<std::size_t>(dim));
  Index neighbours = 1;
  for (Index c = 0; c < dim; ++c) neighbours *= 3;
  for (Index i = 0; i < n; ++i) {
    const std::int64_t* own = &cell[static_cast<std::size_t>(i * dim)];
    for (Index m = 0; m < neighbours; ++m) {
      Index code = m;
      for (Index c = 0; c < dim; ++c, code /= 3) probe[static_cast<std::size_t>(c)] = own[c] + code % 3 - 1;
      auto it = std::lower_bound(order.begin(), order.end(), probe.data(), [&](Index a, const std::int64_t* p) {
        return cell_less(&cell[static_cast<std::size_t>(a * dim)], p);
      });
      for (; it != order.end(); ++it) {
        const Index j = *it;
        const std::int64_t* other = &cell[static_cast<std::size_t>(j * dim)];
        if (!std::equal(other, other + dim, probe.data())) break;
        if (j <= i) continue;  // each pair once
        if ((x.row(i) - x.row(j)).squaredNorm() >= radius2) continue;
        if (groups.find(i) != groups.find(j)) {
          groups.join(i, j);
          ++joined;
        }
      }
    }
  }
  return joined;
}

}  // namespace

MergeReport merge_coincident_vertices(PositionMatrix& vertices, IndexMatrix& simplices, double tolerance,
                                      Eigen::VectorXi* first_row) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance)) {
    throw InputError("merge tolerance " + std::to_string(tolerance) + " must be a finite number >= 0");
  }
  const Index n = static_cast<Index>(vertices.rows());
  MergeReport report;
  report.vertices_before = n;
  UnionFind groups(n);
  join_exact(vertices, groups);
  if (tolerance > 0 && n > 1) {
    const double diagonal = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
    if (diagonal > 0) report.merged_within_tolerance = join_within(vertices, tolerance * diagonal, groups);
  }
  // New ids in order of each group's first row (the root).
  std::vector<int> id(static_cast<std::size_t>(n), -1);
  int next = 0;
  std::vector<Index> kept;
  for (Index i = 0; i < n; ++i) {
    const Index root = groups.find(i);
    if (root == i) {
      id[static_cast<std::size_t>(i)] = next++;
      kept.push_back(i);
    } else {
      id[static_cast<std::size_t>(i)] = id[static_cast<std::size_t>(root)];
    }
  }
  for (Index k = 0; k < simplices.size(); ++k) {
    int& v = simplices.data()[k];
    if (v < 0 || v >= n) {
      throw InputError("merge: vertex index " + std::to_string(v) + " is not a row of the " + std::to_string(n) +
                       " vertices");
    }
    v = id[static_cast<std::size_t>(v)];
  }
  PositionMatrix merged(static_cast<Index>(kept.size()), vertices.cols());
  for (std::size_t r = 0; r < kept.size(); ++r) merged.row(static_cast<Index>(r)) = vertices.row(kept[r]);
  if (first_row) {
    first_row->resize(static_cast<Index>(kept.size()));
    for (std::size_t r = 0; r < kept.size(); ++r) (*first_row)[static_cast<Index>(r)] = static_cast<int>(kept[r]);
  }
  vertices = std::move(merged);
  report.vertices_after = static_cast<Index>(kept.size());
  return report;
}

}  // namespace dec::io
