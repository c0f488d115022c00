// Checks of a triangle surface as the boundary of a volume (surface_check.hpp).
// The combinatorial checks need no CGAL; the self-intersection test
// (Polygon_mesh_processing on a Surface_mesh), the exact zero-area test and
// the nesting of closed components (Side_of_triangle_mesh) do.

#include <dec/cgal/surface_check.hpp>
#include <dec/complex.hpp>
#include <dec/error.hpp>

#include "count_text.hpp"  // lib/src
#include "numbering.hpp"
#include "union_find.hpp"  // lib/src

#include <Eigen/Geometry>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

namespace dec::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

Point point(const Mesh& mesh, int row) {
  return Point(mesh.vertices(row, 0), mesh.vertices(row, 1), mesh.vertices(row, 2));
}

// One side of an edge as a face sees it: the face runs from → to.
struct FaceEdge {
  int low, high;  // the edge's vertex rows, low < high
  Index face;
  int slot;       // the face runs through it from corner slot to slot + 1
  bool forward;   // from == low
};

int slot_of(const Mesh& mesh, Index face, int vertex) {
  for (int c = 0; c < 3; ++c)
    if (mesh.simplices(face, c) == vertex) return c;
  return -1;
}

// A Surface_mesh of the given faces (rows), each flipped where `flip` says.
// Empty optional when CGAL refuses a face (a configuration a halfedge
// structure cannot hold).
std::optional<SurfaceMesh> surface_mesh(const Mesh& mesh, const std::vector<Index>& faces,
                                        const std::vector<char>& flip) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vertex(static_cast<std::size_t>(mesh.vertices.rows()),
                                                SurfaceMesh::null_vertex());
  for (Index f : faces) {
    std::array<SurfaceMesh::Vertex_index, 3> corner;
    for (int c = 0; c < 3; ++c) {
      const int row = mesh.simplices(f, c);
      auto& v = vertex[static_cast<std::size_t>(row)];
      if (v == SurfaceMesh::null_vertex()) v = sm.add_vertex(point(mesh, row));
      corner[static_cast<std::size_t>(c)] = v;
    }
    if (flip[static_cast<std::size_t>(f)]) std::swap(corner[1], corner[2]);
    if (sm.add_face(corner[0], corner[1], corner[2]) == SurfaceMesh::null_face()) return std::nullopt;
  }
  return sm;
}

std::string count_text(Index count, const char* one, const char* many) {
  return dec::detail::with_commas(count) + " " + (count == 1 ? one : many);
}

}  // namespace

bool SurfaceReport::meshable() const { return first_problem() == nullptr; }

const SurfaceDefect* SurfaceReport::first_problem() const {
  for (const SurfaceDefect* d : {&non_manifold_edges, &boundary_edges, &non_manifold_vertices, &orientation_conflicts,
                                 &degenerate_faces, &self_intersections})
    if (d->count > 0) return d;
  return nullptr;
}

SurfaceReport check_surface(const Mesh& surface) {
  const std::string where = detail::prefix(surface);
  if (surface.simplices.cols() != 3 || surface.vertices.cols() != 3) {
    std::ostringstream msg;
    msg << where << "a surface of triangles in R^3 is needed, not " << surface.simplices.cols() - 1
        << "-simplices (" << surface.element_name << ") in R^" << surface.vertices.cols();
    throw InputError(msg.str());
  }
  // Indices, repeated vertices, duplicate faces, non-finite coordinates:
  // the complex's own checks and messages.
  BuildOptions build;
  build.source = surface.source;
  build.element_name = surface.element_name;
  build.element_base = surface.index_base;
  build.vertex_base = surface.index_base;
  const SimplicialComplex complex(surface.simplices, surface.vertices, build);

  const Index num_faces = static_cast<Index>(surface.simplices.rows());
  SurfaceReport report;
  report.triangles = num_faces;
  report.vertices = complex.num_vertices();
  const Components components = complex.top_components();
  report.components = components.count;
  report.face_component = components.label;

  // --- edges: boundary, non-manifold, orientation conflicts ---------------
  std::vector<FaceEdge> sides;
  sides.reserve(static_cast<std::size_t>(3 * num_faces));
  for (Index f = 0; f < num_faces; ++f) {
    for (int s = 0; s < 3; ++s) {
      const int from = surface.simplices(f, s), to = surface.simplices(f, (s + 1) % 3);
      sides.push_back({std::min(from, to), std::max(from, to), f, s, from < to});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const FaceEdge& a, const FaceEdge& b) {
    return std::tie(a.low, a.high, a.face, a.slot) < std::tie(b.low, b.high, b.face, b.slot);
  });
  dec::detail::UnionFind fans(3 * num_faces);  // corners (face, slot) joined across the edges at their vertex
  // The first offence of each kind, as (face, slot) of the edge's first side
  // in file order, and the group of sides it came from.
  struct First {
    Index face = -1;
    int slot = 0;
    std::size_t begin = 0, end = 0;
    bool before(const FaceEdge& e) const { return face < 0 || std::tie(e.face, e.slot) < std::tie(face, slot); }
  };
  First first_boundary, first_non_manifold, first_conflict;
  for (std::size_t begin = 0; begin < sides.size();) {
    std::size_t end = begin + 1;
    while (end < sides.size() && sides[end].low == sides[begin].low && sides[end].high == sides[begin].high) ++end;
    ++report.edges;
    const FaceEdge& e = sides[begin];  // the group is sorted by face: its first side in file order
    const std::size_t k = end - begin;
    auto note = [&](SurfaceDefect& defect, First& first) {
      ++defect.count;
      if (first.before(e)) first = {e.face, e.slot, begin, end};
    };
    if (k == 1) note(report.boundary_edges, first_boundary);
    if (k >= 3) note(report.non_manifold_edges, first_non_manifold);
    if (k == 2 && sides[begin].forward == sides[begin + 1].forward) note(report.orientation_conflicts, first_conflict);
    for (std::size_t i = begin + 1; i < end; ++i) {
      for (int v : {e.low, e.high}) {
        fans.unite(3 * sides[i].face + slot_of(surface, sides[i].face, v), 3 * e.face + slot_of(surface, e.face, v));
      }
    }
    begin = end;
  }
  auto edge_text = [&](const First& first) {
    const FaceEdge& e = sides[first.begin];
    return "edge " + detail::describe_vertices(surface, {e.low, e.high});
  };
  if (report.boundary_edges.count > 0) {
    SurfaceDefect& d = report.boundary_edges;
    const FaceEdge& e = sides[first_boundary.begin];
    d.face = e.face;
    d.vertices = {e.low, e.high};
    d.message = where + detail::describe_face(surface, e.face) + ": " + edge_text(first_boundary) +
                " lies in this face only: the surface is not closed (" +
                count_text(d.count, "boundary edge", "boundary edges") + ")";
  }
  if (report.non_manifold_edges.count > 0) {
    SurfaceDefect& d = report.non_manifold_edges;
    const FaceEdge& e = sides[first_non_manifold.begin];
    d.face = e.face;
    d.other_face = sides[first_non_manifold.begin + 1].face;
    d.vertices = {e.low, e.high};
    std::ostringstream msg;
    msg << where << detail::describe_face(surface, e.face) << ": " << edge_text(first_non_manifold) << " lies in "
        << first_non_manifold.end - first_non_manifold.begin << " faces (also";
    for (std::size_t i = first_non_manifold.begin + 1; i < first_non_manifold.end; ++i)
      msg << (i > first_non_manifold.begin + 1 ? ", " : " ") << detail::describe_face(surface, sides[i].face);
    msg << "): non-manifold edge (" << count_text(d.count, "such edge", "such edges") << ")";
    d.message = msg.str();
  }
  if (report.orientation_conflicts.count > 0) {
    SurfaceDefect& d = report.orientation_conflicts;
    const FaceEdge& a = sides[first_conflict.begin];
    const FaceEdge& b = sides[first_conflict.begin + 1];
    d.face = a.face;
    d.other_face = b.face;
    d.vertices = {a.low, a.high};
    const int from = surface.simplices(a.face, a.slot), to = surface.simplices(a.face, (a.slot + 1) % 3);
    d.message = where + detail::describe_face(surface, a.face) + " and " + detail::describe_face(surface, b.face) +
                " both run through " + edge_text(first_conflict) + " from " +
                std::to_string(detail::file_vertex(surface, from)) + " to " +
                std::to_string(detail::file_vertex(surface, to)) +
                ": inconsistent orientation, one of them is flipped (" +
                count_text(d.count, "edge", "edges") + " with faces in the same direction)";
  }

  // --- vertices whose faces form more than one fan --------------------------
  {
    std::vector<Index> fan_of(static_cast<std::size_t>(surface.vertices.rows()), -1);
    std::vector<char> counted(fan_of.size(), 0);
    for (Index f = 0; f < num_faces; ++f) {
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<std::size_t>(surface.simplices(f, c));
        const Index root = fans.find(3 * f + c);
        if (fan_of[v] < 0) {
          fan_of[v] = root;
        } else if (fan_of[v] != root && !counted[v]) {
          counted[v] = 1;
          SurfaceDefect& d = report.non_manifold_vertices;
          if (d.count++ == 0) {
            d.face = f;
            d.vertices = {static_cast<int>(v)};
          }
        }
      }
    }
    SurfaceDefect& d = report.non_manifold_vertices;
    if (d.count > 0) {
      const int v = d.vertices[0];
      std::vector<Index> roots;
      for (Index f = 0; f < num_faces; ++f) {
        const int c = slot_of(surface, f, v);
        if (c >= 0) roots.push_back(fans.find(3 * f + c));
      }
      std::sort(roots.begin(), roots.end());
      const auto fan_count = std::unique(roots.begin(), roots.end()) - roots.begin();
      d.message = where + detail::describe_face(surface, d.face) + ": vertex " +
                  std::to_string(detail::file_vertex(surface, v)) + " has " + std::to_string(fan_count) +
                  " separate fans of faces around it: non-manifold vertex (" +
                  count_text(d.count, "such vertex", "such vertices") + ")";
    }
  }

  // --- zero-area faces (exact) ----------------------------------------------
  for (Index f = 0; f < num_faces; ++f) {
    if (CGAL::collinear(point(surface, surface.simplices(f, 0)), point(surface, surface.simplices(f, 1)),
                        point(surface, surface.simplices(f, 2)))) {
      SurfaceDefect& d = report.degenerate_faces;
      if (d.count++ == 0) d.face = f;
    }
  }
  if (report.degenerate_faces.count > 0) {
    SurfaceDefect& d = report.degenerate_faces;
    d.message = where + detail::describe_face(surface, d.face) + ": zero area (its corners are collinear) (" +
                count_text(d.count, "such face", "such faces") + ")";
  }

  // --- self-intersections, on a consistently oriented copy -------------------
  const OrientationReport& orientation = complex.orientation();
  std::vector<char> flip(static_cast<std::size_t>(num_faces), 0);
  if (orientation.orientable) {
    for (Index f = 0; f < num_faces; ++f)
      flip[static_cast<std::size_t>(f)] = orientation.sign[f] != complex.input_orientation()[f];
  }
  std::vector<Index> all_faces(static_cast<std::size_t>(num_faces));
  std::iota(all_faces.begin(), all_faces.end(), Index{0});
  if (report.manifold() && orientation.orientable) {
    if (const auto sm = surface_mesh(surface, all_faces, flip)) {
      report.self_intersection_checked = true;
      std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
      CGAL::Polygon_mesh_processing::self_intersections(*sm, std::back_inserter(pairs));
      SurfaceDefect& d = report.self_intersections;
      for (const auto& [f, g] : pairs) {
        if (f == g) continue;  // a zero-area face, reported above
        // Faces were added in row order: face index = row.
        const Index a = std::min<Index>(static_cast<Index>(f.idx()), static_cast<Index>(g.idx()));
        const Index b = std::max<Index>(static_cast<Index>(f.idx()), static_cast<Index>(g.idx()));
        if (d.count++ == 0 || std::tie(a, b) < std::tie(d.face, d.other_face)) {
          d.face = a;
          d.other_face = b;
        }
      }
      if (d.count > 0) {
        d.message = where + detail::describe_face(surface, d.face) + " and " +
                    detail::describe_face(surface, d.other_face) + " intersect: the surface is self-intersecting (" +
                    count_text(d.count, "pair", "pairs") + " of faces intersect)";
      }
    }
  }

  // --- orientation against the enclosed region, and its volume --------------
  if (report.closed() && report.manifold() && report.consistently_oriented() && report.self_intersection_checked &&
      !report.self_intersecting()) {
    const Index count = components.count;
    std::vector<std::vector<Index>> faces_of(static_cast<std::size_t>(count));
    for (Index f = 0; f < num_faces; ++f) faces_of[static_cast<std::size_t>(components.label[f])].push_back(f);
    std::vector<double> signed_volume(static_cast<std::size_t>(count), 0.0);
    for (Index f = 0; f < num_faces; ++f) {
      const Eigen::Vector3d a = surface.vertices.row(surface.simplices(f, 0)).transpose();
      const Eigen::Vector3d b = surface.vertices.row(surface.simplices(f, 1)).transpose();
      const Eigen::Vector3d c = surface.vertices.row(surface.simplices(f, 2)).transpose();
      signed_volume[static_cast<std::size_t>(components.label[f])] += a.dot(b.cross(c)) / 6.0;
    }
    // depth[c]: the number of other components enclosing component c.
    std::vector<int> depth(static_cast<std::size_t>(count), 0);
    const std::vector<char> keep(static_cast<std::size_t>(num_faces), 0);
    bool nesting_known = true;
    for (Index outer = 0; outer < count && count > 1 && nesting_known; ++outer) {
      const auto sm = surface_mesh(surface, faces_of[static_cast<std::size_t>(outer)], keep);
      if (!sm) {
        nesting_known = false;
        break;
      }
      const CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel> side(*sm);
      for (Index inner = 0; inner < count; ++inner) {
        if (inner == outer) continue;
        const Index f = faces_of[static_cast<std::size_t>(inner)].front();
        if (side(point(surface, surface.simplices(f, 0))) == CGAL::ON_BOUNDED_SIDE)
          ++depth[static_cast<std::size_t>(inner)];
      }
    }
    if (nesting_known) {
      report.volume_checked = true;
      SurfaceDefect& d = report.inward_components;
      double worst_volume = 0;
      for (Index c = 0; c < count; ++c) {
        const double v = signed_volume[static_cast<std::size_t>(c)];
        const bool even = depth[static_cast<std::size_t>(c)] % 2 == 0;
        report.enclosed_volume += even ? std::abs(v) : -std::abs(v);
        // Region inside c iff its depth is even: outward normals then
        // point out of c (v > 0), else into it (v < 0).
        if ((v > 0) != even) {
          if (d.count++ == 0) {
            d.face = faces_of[static_cast<std::size_t>(c)].front();
            worst_volume = v;
          }
        }
      }
      if (d.count > 0) {
        std::ostringstream msg;
        msg << where << "the closed component of " << detail::describe_face(surface, d.face) << " ("
            << faces_of[static_cast<std::size_t>(components.label[d.face])].size() << " faces, signed volume "
            << worst_volume << ") faces into the enclosed region (" << count_text(d.count, "component", "components")
            << " oriented inward; allowed: the inside test ignores orientation)";
        d.message = msg.str();
      }
    }
  }
  return report;
}

void require_closed_volume_boundary(const Mesh& surface, const SurfaceReport& report) {
  if (report.triangles != static_cast<Index>(surface.simplices.rows()))
    throw std::invalid_argument(detail::prefix(surface) + "require_closed_volume_boundary: the report is of " +
                                std::to_string(report.triangles) + " triangles, not of this surface's " +
                                std::to_string(surface.simplices.rows()));
  if (const SurfaceDefect* problem = report.first_problem())
    throw InputError(problem->message + "; cannot tetrahedralize (nothing is repaired)");
}

void require_closed_volume_boundary(const Mesh& surface) {
  require_closed_volume_boundary(surface, check_surface(surface));
}

}  // namespace dec::cgal
