/// @file io/merge.cpp
/// Coincident-vertex merging. Exact: rows are numbered by an
/// ExactPositionIndex (io/position_index.hpp), in order of first
/// appearance. Tolerance: the distinct positions are sorted into a grid
/// whose cells are small enough that each is one set, neighbouring cells
/// are joined where a pair of their points is closer than the radius, and
/// the sets (transitive chains) are kept in a union–find whose root is the
/// first position of each set.

#include <dec/error.hpp>
#include <dec/io/merge.hpp>

#include "position_index.hpp"
#include "../union_find.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace dec::io {
namespace {

using dec::detail::UnionFind;

// The grid of join_within: the points sorted by their cells, the cells as
// ranges of that order.
class Grid {
 public:
  // Cell coordinates stay below 2^40, so that offsets between cells never
  // overflow, whatever the radius and the coordinates.
  static constexpr double max_key = 0x1p40;

  Grid(const std::vector<double>& points, std::size_t dimension, double side, const std::vector<double>& lower)
      : dimension_(dimension), keys_(points.size()) {
    const std::size_t n = dimension == 0 ? 0 : points.size() / dimension;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < dimension; ++c) {
        const double key = std::floor((points[i * dimension + c] - lower[c]) / side);
        keys_[i * dimension + c] = static_cast<std::int64_t>(key < max_key ? key : max_key);  // NaN → max_key
      }
    }
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      const int order = compare(key(a), key(b));
      return order < 0 || (order == 0 && a < b);
    });
    for (std::size_t i = 0; i < n; ++i) {
      if (cells_.empty() || compare(key(order_[cells_.back().begin]), key(order_[i])) != 0) cells_.push_back({i, i});
      cells_.back().end = i + 1;
    }
  }

  struct Cell {
    std::size_t begin, end;  // a range of order()
  };
  const std::vector<Cell>& cells() const { return cells_; }
  const std::vector<int>& order() const { return order_; }
  const std::int64_t* key(const Cell& cell) const { return key(order_[cell.begin]); }

  // Lexicographic comparison of cell `a` with cell `b` + `offset`.
  int compare(const std::int64_t* a, const std::int64_t* b, const std::int64_t* offset = nullptr) const {
    for (std::size_t c = 0; c < dimension_; ++c) {
      const std::int64_t other = b[c] + (offset ? offset[c] : 0);
      if (a[c] != other) return a[c] < other ? -1 : 1;
    }
    return 0;
  }

 private:
  const std::int64_t* key(int point) const { return &keys_[static_cast<std::size_t>(point) * dimension_]; }

  std::size_t dimension_;
  std::vector<std::int64_t> keys_;  // dimension_ per point
  std::vector<int> order_;          // points by cell, then by number
  std::vector<Cell> cells_;
};

// The cells a cell must be compared with, as columns: runs of offsets that
// differ in the last coordinate only, from `first` to `last`. Only the
// forward half (offsets lexicographically > 0), so each pair of cells is
// looked at once; only cells that can hold a pair closer than the radius:
// the gap between cells at offset δ is side · √Σ max(|δ_c| − 1, 0)², and
// `reach2` bounds (radius / side)².
struct Column {
  std::vector<std::int64_t> first, last;
};

std::vector<Column> forward_columns(std::size_t dimension, double reach2) {
  const std::int64_t reach = 1 + static_cast<std::int64_t>(std::floor(std::sqrt(reach2)));
  const auto gap2 = [](std::int64_t d) {
    const std::int64_t gap = std::max<std::int64_t>(std::abs(d) - 1, 0);
    return static_cast<double>(gap * gap);
  };
  std::vector<Column> columns;
  std::vector<std::int64_t> prefix(dimension - 1, -reach);
  for (;;) {
    double used = 0;
    bool forward = true, zero = true;  // prefix lexicographically ≥ 0; = 0
    for (const std::int64_t d : prefix) {
      used += gap2(d);
      if (zero && d != 0) forward = d > 0, zero = false;
    }
    if (forward && used <= reach2) {
      const std::int64_t last = 1 + static_cast<std::int64_t>(std::floor(std::sqrt(reach2 - used)));
      Column column{prefix, prefix};
      column.first.push_back(zero ? 1 : -last);
      column.last.push_back(last);
      columns.push_back(std::move(column));
    }
    std::size_t c = prefix.size();
    while (c > 0 && prefix[c - 1] == reach) prefix[--c] = -reach;
    if (c == 0) break;
    ++prefix[c - 1];
  }
  return columns;
}

// Joins the points closer than `radius` (Euclidean; strictly closer),
// transitively, counting the joins of points that were not in one set.
// `points`: `dimension` coordinates each, finite.
//
// Cells of side radius/√d (a little less, for the rounding of the cell
// coordinates) hold only points closer than the radius to each other, so a
// cell is one set without a test, and two cells are joined by the first
// close pair found. A radius below the resolution of 2^40 cells across the
// points makes the cells larger than that: they are then compared point by
// point (only points within 2^-40 of the extent share a cell).
Index join_within(const std::vector<double>& points, std::size_t dimension, double radius, UnionFind& sets) {
  const std::size_t n = points.size() / dimension;
  std::vector<double> lower(dimension, std::numeric_limits<double>::infinity());
  double extent = 0;
  for (std::size_t c = 0; c < dimension; ++c) {
    double upper = -lower[c];
    for (std::size_t i = 0; i < n; ++i) {
      lower[c] = std::min(lower[c], points[i * dimension + c]);
      upper = std::max(upper, points[i * dimension + c]);
    }
    extent = std::max(extent, upper - lower[c]);
  }
  // Computed cell coordinates are within 2^-12 of a cell of their exact
  // value (below 2^40 cells, 2^-52 relative error): a cell shrunk by 2^-10
  // absorbs that.
  double side = radius / std::sqrt(static_cast<double>(dimension)) * (1 - 0x1p-10);
  const bool cell_is_one_set = side >= extent / Grid::max_key;
  if (!cell_is_one_set) side = extent / Grid::max_key;
  const double ratio = radius / side;
  const Grid grid(points, dimension, side, lower);
  const std::vector<Column> columns = forward_columns(dimension, ratio * ratio * (1 + 0x1p-10));

  // |p − q| < radius, in units of the radius: squares of distances and of
  // a radius of 1e-300 (or 1e300) would underflow (overflow).
  const auto close = [&](int a, int b) {
    const double* p = &points[static_cast<std::size_t>(a) * dimension];
    const double* q = &points[static_cast<std::size_t>(b) * dimension];
    double sum = 0;
    for (std::size_t c = 0; c < dimension; ++c) {
      const double d = (p[c] - q[c]) / radius;
      sum += d * d;
    }
    return sum < 1;
  };
  const std::vector<int>& order = grid.order();
  Index joined = 0;
  for (const Grid::Cell& cell : grid.cells()) {
    for (std::size_t i = cell.begin + 1; i < cell.end; ++i) {
      if (cell_is_one_set) {
        joined += sets.unite(order[cell.begin], order[i]);
        continue;
      }
      for (std::size_t j = cell.begin; j < i; ++j) {
        if (close(order[i], order[j])) joined += sets.unite(order[i], order[j]);
      }
    }
  }
  const auto connect = [&](const Grid::Cell& a, const Grid::Cell& b) {
    if (cell_is_one_set && sets.find(order[a.begin]) == sets.find(order[b.begin])) return;
    for (std::size_t i = a.begin; i < a.end; ++i) {
      for (std::size_t j = b.begin; j < b.end; ++j) {
        if (!close(order[i], order[j])) continue;
        joined += sets.unite(order[i], order[j]);
        if (cell_is_one_set) return;
      }
    }
  };
  // Cells in sorted order; the cells of a column of a cell are a range of
  // the sorted cells, whose start only moves forward as the cell does.
  const std::vector<Grid::Cell>& cells = grid.cells();
  std::vector<std::size_t> start(columns.size(), 0);
  for (const Grid::Cell& cell : cells) {
    const std::int64_t* own = grid.key(cell);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const Column& column = columns[k];
      std::size_t& j = start[k];
      while (j < cells.size() && grid.compare(grid.key(cells[j]), own, column.first.data()) < 0) ++j;
      for (std::size_t m = j; m < cells.size() && grid.compare(grid.key(cells[m]), own, column.last.data()) <= 0; ++m) {
        connect(cell, cells[m]);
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
  const int dimension = static_cast<int>(vertices.cols());
  MergeReport report;
  report.vertices_before = n;
  // Exact: each row's position id, ids in order of first appearance.
  detail::ExactPositionIndex exact(dimension);
  exact.reserve(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
  std::vector<int> position_of(static_cast<std::size_t>(n));
  std::vector<Index> first_of_position;
  std::vector<double> row(static_cast<std::size_t>(dimension));
  for (Index i = 0; i < n; ++i) {
    for (int c = 0; c < dimension; ++c) row[static_cast<std::size_t>(c)] = vertices(i, c);
    const int id = dimension == 0 ? 0 : exact.insert(row.data());
    if (id == static_cast<int>(first_of_position.size())) first_of_position.push_back(i);
    position_of[static_cast<std::size_t>(i)] = id;
  }
  // Tolerance: sets of positions, each rooted at its first.
  const int positions = static_cast<int>(first_of_position.size());
  UnionFind sets(positions);
  if (tolerance > 0 && positions > 1) {
    const double diagonal = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
    if (diagonal > 0) {
      report.merged_within_tolerance =
          join_within(exact.positions(), static_cast<std::size_t>(dimension), tolerance * diagonal, sets);
    }
  }
  // New ids in order of each set's first position, thus of its first row.
  std::vector<int> id(static_cast<std::size_t>(positions), -1);
  std::vector<Index> kept;
  for (int p = 0; p < positions; ++p) {
    const int root = sets.find(p);
    if (root == p) {
      id[static_cast<std::size_t>(p)] = static_cast<int>(kept.size());
      kept.push_back(first_of_position[static_cast<std::size_t>(p)]);
    } else {
      id[static_cast<std::size_t>(p)] = id[static_cast<std::size_t>(root)];
    }
  }
  for (Index k = 0; k < simplices.size(); ++k) {
    int& v = simplices.data()[k];
    if (v < 0 || v >= n) {
      throw InputError("merge: vertex index " + std::to_string(v) + " is not a row of the " + std::to_string(n) +
                       " vertices");
    }
    v = id[static_cast<std::size_t>(position_of[static_cast<std::size_t>(v)])];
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
