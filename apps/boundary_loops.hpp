#pragma once
// The components of a complex's boundary as `dec` reports (`dec info`)
// and selects them (`--dirichlet loop:N`): on a surface its boundary
// loops, in a volume its boundary surfaces, numbered as
// SimplicialComplex::boundary_components() numbers them (by their first
// (n−1)-simplex, i.e. loop:N is entry N).

#include <dec/complex.hpp>
#include <dec/mesh.hpp>

#include <string>
#include <vector>

namespace dec::cli {

/// One boundary component.
struct BoundaryLoop {
  std::vector<Index> vertices;  ///< complex vertex ids, ascending (the first is the lowest file row)
  Index facets = 0;             ///< number of its (n−1)-simplices
  /// Σ |facet| from the positions only (no circumcentre, no Geometry):
  /// length for n = 2, area for n = 3, the facet count for n = 1; 0
  /// without positions.
  double measure = 0;
};

/// The boundary components of K, entry N = component N; empty when K is
/// closed. Builds only topology (boundary_components) and facet volumes.
std::vector<BoundaryLoop> boundary_loops(const SimplicialComplex& K);

/// "boundary loop" (n = 2), "boundary surface" (n = 3), "boundary point"
/// (n = 1), else "boundary component".
std::string loop_noun(int n);
/// "length" (n = 2), "area" (n = 3), "measure" otherwise.
std::string measure_name(int n);

/// The file's number of vertex row `row` of `mesh`, as messages name
/// vertices: Mesh::vertex_ids when given, else row + Mesh::index_base.
long long file_vertex_number(const Mesh& mesh, Index row);

/// One line for messages: "loop:0 (12 vertices, length 3.1, vertex 17 of
/// the file), loop:1 (...)", at most `limit` loops then "and N more (dec
/// info lists them)"; "none (the mesh is closed)" without any. K is
/// mesh.complex().
std::string loop_summary(const Mesh& mesh, const SimplicialComplex& K, const std::vector<BoundaryLoop>& loops,
                         std::size_t limit = 8);

}  // namespace dec::cli
