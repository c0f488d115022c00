#pragma once
// The boundary parts of `dec harmonic laplace --dirichlet PART=VALUE`
// (docs/harmonic.md): which vertices of the input complex a PART names,
// and the bounding box the coordinate parts refer to.

#include <dec/complex.hpp>
#include <dec/mesh.hpp>

#include <string>
#include <vector>

namespace dec::cli::harmonic {

/// The bounding box of #V × N positions, per axis; `axes` are the axes of
/// nonzero extent (> 1e-12 of the largest), the ones the manufactured
/// solution uses.
struct Box {
  Eigen::VectorXd lower, extent;
  std::vector<int> axes;
  explicit Box(const PositionMatrix& P) {
    lower = P.colwise().minCoeff().transpose();
    extent = P.colwise().maxCoeff().transpose() - lower;
    const double largest = extent.maxCoeff();
    for (Index c = 0; c < extent.size(); ++c)
      if (extent[c] > 1e-12 * largest) axes.push_back(static_cast<int>(c));
  }
  /// Coordinate `i` (of `axes`) of vertex row `v` of P, mapped to [0, 1].
  double xi(const PositionMatrix& P, Index v, int i) const {
    const int c = axes[i];
    return (P(v, c) - lower[c]) / extent[c];
  }
};

/// Complex vertex ids of the `rows` mesh rows (−1: left out of the complex).
std::vector<Index> complex_vertex_of_row(const SimplicialComplex& K, Index rows);

/// A Dirichlet part: its vertices (of the complex it was parsed on) and value.
struct Part {
  std::string spec;
  std::vector<Index> vertices;
  double value = 0;
};

/// "label:3 (name:inlet) 12 elements, ...": the (n−1)-dimensional labels of
/// the mesh's label blocks, or "none".
std::string label_summary(const Mesh& mesh, int n);

/// The PART kinds, for messages: "xmin..zmax, boundary, label:N, ...".
std::string part_kinds();

/// Parses "PART=VALUE" into the vertices of `K` (= mesh.complex(), the
/// input's complex) it names; `box` is the bounding box of K's positions.
/// PART (docs/harmonic.md):
/// - xmin … zmax: boundary vertices on that face of `box` (to 1e-9 of its size);
/// - boundary: every boundary vertex;
/// - label:N, name:NAME: the vertices of the (n−1)-dimensional label blocks
///   with that label (Medit reference, Gmsh physical group, by number or name);
/// - loop:N: the vertices of boundary component N of K
///   (SimplicialComplex::boundary_components: on a surface its boundary
///   loops, in a volume its boundary surfaces), numbered by their first
///   (n−1)-simplex as `dec info` lists them;
/// - component:N: the boundary vertices of connected component N
///   (SimplicialComplex::vertex_components: numbered by their lowest vertex
///   row, i.e. in the order of their first vertex in the file);
/// - where:EXPR: the boundary vertices whose coordinates satisfy every
///   comparison of EXPR, AXIS OP NUMBER joined by '&' (axes x y z, OP
///   < <= > >=, exact: no tolerance), e.g. where:x<0.1&z>=2.5.
/// @throws InputError naming the spec and the reason: no '=', a value that
///         is not finite, an unknown part, an index out of range (listing
///         the loops or the component count), a comparison that does not
///         parse (naming its token), a part that selects nothing.
Part parse_part(const std::string& spec, const Mesh& mesh, const SimplicialComplex& K, const Box& box);

}  // namespace dec::cli::harmonic
