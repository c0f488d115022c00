// Delaunay triangulations of point sets (delaunay.hpp), with CGAL's
// Triangulation_3 / Triangulation_2 and exact predicates. Each vertex
// carries its input row (vertex base with info), so the result keeps the
// input's order.

#include <dec/cgal/delaunay.hpp>
#include <dec/error.hpp>

#include "numbering.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <iterator>
#include <type_traits>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace dec::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

using Vertex3 = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vertex3, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Delaunay3 = CGAL::Delaunay_triangulation_3<Kernel, Tds3>;

using Vertex2 = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vertex2, CGAL::Triangulation_face_base_2<Kernel>>;
using Delaunay2 = CGAL::Delaunay_triangulation_2<Kernel, Tds2>;

// Refuses non-finite coordinates and two points at one position (CGAL
// would silently keep one of them), naming both.
void require_distinct_finite(const Mesh& points) {
  const std::string where = detail::prefix(points);
  const Index n = static_cast<Index>(points.vertices.rows());
  for (Index i = 0; i < n; ++i)
    if (!points.vertices.row(i).allFinite())
      throw InputError(where + detail::describe_vertex(points, i) + " has a coordinate that is not finite");
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index{0});
  const auto less = [&](Index a, Index b) {
    for (Index c = 0; c < points.vertices.cols(); ++c)
      if (points.vertices(a, c) != points.vertices(b, c)) return points.vertices(a, c) < points.vertices(b, c);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  // Of all coinciding pairs, the one whose later point comes first in the input.
  Index first = -1, second = -1;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Index a = order[k - 1], b = order[k];
    if (points.vertices.row(a) != points.vertices.row(b)) continue;
    // Within a group of equal points the rows ascend: pair b with the group's first.
    std::size_t g = k - 1;
    while (g > 0 && points.vertices.row(order[g - 1]) == points.vertices.row(b)) --g;
    if (second < 0 || b < second) {
      first = order[g];
      second = b;
    }
  }
  if (second >= 0)
    throw InputError(where + detail::describe_vertex(points, first) + " and " + detail::describe_vertex(points, second) +
                     " are at the same position: duplicate points (a Delaunay triangulation needs distinct points)");
}

Mesh result_mesh(const Mesh& points, IndexMatrix simplices, const char* element_name) {
  Mesh mesh;
  mesh.vertices = points.vertices;
  mesh.vertex_ids = points.vertex_ids;
  mesh.index_base = points.index_base;
  mesh.simplices = std::move(simplices);
  mesh.element_name = element_name;
  mesh.source = "delaunay(" + (points.source.empty() ? std::string("points") : points.source) + ")";
  return mesh;
}

// The Delaunay triangulation of the rows of points.vertices in R^d (d = 2
// or 3; Triangulation is Delaunay2 or Delaunay3), finite simplices only.
template <int d, class Triangulation>
Mesh triangulate(const Mesh& points) {
  using Point = std::conditional_t<d == 3, Kernel::Point_3, Kernel::Point_2>;
  std::vector<std::pair<Point, int>> input;
  input.reserve(static_cast<std::size_t>(points.vertices.rows()));
  for (Index i = 0; i < points.vertices.rows(); ++i) {
    if constexpr (d == 3)
      input.emplace_back(Point(points.vertices(i, 0), points.vertices(i, 1), points.vertices(i, 2)), i);
    else
      input.emplace_back(Point(points.vertices(i, 0), points.vertices(i, 1)), i);
  }
  const Triangulation dt(input.begin(), input.end());
  if (dt.dimension() < d) {
    const char* where[] = {"at one point", "on one line", "in one plane"};
    throw InputError(detail::prefix(points) + "all " + std::to_string(points.vertices.rows()) + " points lie " +
                     where[std::max(dt.dimension(), 0)] + ": a " + std::to_string(d) +
                     "D Delaunay triangulation needs at least " + std::to_string(d + 1) +
                     " affinely independent points (no " + (d == 3 ? "tetrahedron" : "triangle") + ")");
  }
  const auto [begin, end] = [&dt] {
    if constexpr (d == 3)
      return std::pair{dt.finite_cells_begin(), dt.finite_cells_end()};
    else
      return std::pair{dt.finite_faces_begin(), dt.finite_faces_end()};
  }();
  IndexMatrix simplices(static_cast<Index>(std::distance(begin, end)), d + 1);
  Index t = 0;
  for (auto s = begin; s != end; ++s, ++t) {
    int row[d + 1];
    for (int i = 0; i <= d; ++i) row[i] = s->vertex(i)->info();
    // CGAL's cells and faces are positively oriented (checked exactly).
    CGAL::Orientation orientation;
    if constexpr (d == 3)
      orientation = CGAL::orientation(s->vertex(0)->point(), s->vertex(1)->point(), s->vertex(2)->point(),
                                      s->vertex(3)->point());
    else
      orientation = CGAL::orientation(s->vertex(0)->point(), s->vertex(1)->point(), s->vertex(2)->point());
    if (orientation != CGAL::POSITIVE) std::swap(row[d - 1], row[d]);
    for (int i = 0; i <= d; ++i) simplices(t, i) = row[i];
  }
  return result_mesh(points, std::move(simplices), d == 3 ? "Tetrahedra" : "Triangles");
}

}  // namespace

Mesh delaunay(const Mesh& points) {
  const Index dim = static_cast<Index>(points.vertices.cols());
  if (dim != 2 && dim != 3)
    throw InputError(detail::prefix(points) + "Delaunay triangulation of points in R^2 or R^3, not R^" +
                     std::to_string(dim));
  if (points.vertices.rows() == 0) throw InputError(detail::prefix(points) + "no points to triangulate");
  require_distinct_finite(points);
  return dim == 3 ? triangulate<3, Delaunay3>(points) : triangulate<2, Delaunay2>(points);
}

Mesh delaunay(const PositionMatrix& points) {
  Mesh mesh;
  mesh.vertices = points;
  mesh.source = "points";
  return delaunay(mesh);
}

}  // namespace dec::cgal
