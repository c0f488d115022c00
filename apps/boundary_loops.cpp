// The boundary components of a complex, for `dec info` and `--dirichlet
// loop:N` (boundary_loops.hpp).

#include "boundary_loops.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace dec::cli {

namespace {

// Volume of a k-simplex from its vertex positions: √det(EᵀE) / k!, E the
// N × k edge vectors from its first vertex (0 when degenerate).
double simplex_volume(const PositionMatrix& P, const IndexMatrixView& simplices, Index s) {
  const Index k = simplices.cols() - 1;
  if (k == 0) return 1;
  Eigen::MatrixXd E(P.cols(), k);
  for (Index i = 0; i < k; ++i) E.col(i) = (P.row(simplices(s, i + 1)) - P.row(simplices(s, 0))).transpose();
  double factorial = 1;
  for (Index i = 2; i <= k; ++i) factorial *= static_cast<double>(i);
  return std::sqrt(std::max(0.0, (E.transpose() * E).determinant())) / factorial;
}

}  // namespace

std::vector<BoundaryLoop> boundary_loops(const SimplicialComplex& K) {
  const Components& c = K.boundary_components();
  std::vector<BoundaryLoop> loops(static_cast<std::size_t>(c.count));
  if (c.count == 0) return loops;
  const int n = K.dimension();
  const IndexMatrixView facets = K.simplices(n - 1);
  for (Index f = 0; f < c.label.size(); ++f) {
    const int l = c.label[f];
    if (l < 0) continue;
    BoundaryLoop& loop = loops[static_cast<std::size_t>(l)];
    ++loop.facets;
    if (K.has_positions()) loop.measure += simplex_volume(K.positions(), facets, f);
    for (Index i = 0; i < facets.cols(); ++i) loop.vertices.push_back(facets(f, i));
  }
  // A vertex is in every loop one of its facets is in (two boundary
  // surfaces touching at a vertex share it).
  for (BoundaryLoop& loop : loops) {
    std::sort(loop.vertices.begin(), loop.vertices.end());
    loop.vertices.erase(std::unique(loop.vertices.begin(), loop.vertices.end()), loop.vertices.end());
  }
  return loops;
}

std::string loop_noun(int n) {
  return n == 2 ? "boundary loop" : n == 3 ? "boundary surface" : n == 1 ? "boundary point" : "boundary component";
}

std::string measure_name(int n) { return n == 2 ? "length" : n == 3 ? "area" : "measure"; }

long long file_vertex_number(const Mesh& mesh, Index row) {
  return mesh.vertex_ids.size() > row ? mesh.vertex_ids[row] : static_cast<long long>(row) + mesh.index_base;
}

std::string loop_summary(const Mesh& mesh, const SimplicialComplex& K, const std::vector<BoundaryLoop>& loops,
                         std::size_t limit) {
  if (loops.empty()) return "none (the mesh is closed)";
  std::ostringstream out;
  for (std::size_t l = 0; l < loops.size() && l < limit; ++l) {
    char measure[32];
    std::snprintf(measure, sizeof measure, "%.6g", loops[l].measure);
    out << (l ? ", " : "") << "loop:" << l << " (" << loops[l].vertices.size() << " vertices, "
        << measure_name(K.dimension()) << " " << measure << ", vertex "
        << file_vertex_number(mesh, K.input_vertex()[loops[l].vertices.front()]) << " of the file)";
  }
  if (loops.size() > limit) out << " and " << loops.size() - limit << " more (dec info lists them)";
  return out.str();
}

}  // namespace dec::cli
