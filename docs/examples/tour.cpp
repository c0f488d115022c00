// The tour of docs/api.md, compiled and run as a test (label "docs").
// Builds a complex from Eigen matrices as geometry-processing code holds
// them, takes d, checks the exact identities, integrates a smooth form,
// and solves for a potential. Returns non-zero if anything is off.

#include <dec/cochain.hpp>
#include <dec/complex.hpp>
#include <dec/de_rham.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>

#include <Eigen/SparseCholesky>

#include <cmath>
#include <iostream>

int main() {
  // 1. A unit square of two triangles, libigl-style: V is #V×3 (one vertex
  //    a row), F is #F×3 (0-based rows of V). Row 4 of V is used by no
  //    triangle: it is left out and the map back is kept.
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0,  //
      1, 0, 0,   //
      1, 1, 0,   //
      0, 1, 0,   //
      9, 9, 9;   // unused
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2,  //
      0, 2, 3;
  const dec::SimplicialComplex K(F, V);
  std::cout << "vertices " << K.num_vertices() << ", edges " << K.num_simplices(1) << ", triangles "
            << K.num_simplices(2) << ", unused rows " << K.num_unused_input_vertices() << "\n";

  // 2. Simplices are sorted vertex tuples; edges are numbered
  //    lexicographically: [0 1] [0 2] [0 3] [1 2] [2 3].
  const dec::IndexMatrixView edges = K.simplices(1);
  for (dec::Index e = 0; e < edges.rows(); ++e) std::cout << "edge " << e << ": " << edges.row(e) << "\n";

  // 3. d_0 = ∂_1ᵀ (#E × #V) and d_1 = ∂_2ᵀ (#F × #E); d_1 d_0 = 0 exactly.
  const dec::SparseMatrix d0(K.coboundary(0)), d1(K.coboundary(1));
  const dec::SparseMatrix dd = d1 * d0;
  if (dd.norm() != 0.0) return 1;

  // 4. Orientation and boundary: the square is an orientable disc whose
  //    boundary is a circle (Euler characteristic 0).
  if (!K.orientation().orientable || K.boundary_complex()->euler_characteristic() != 0) return 2;

  // 5. Cochains know their degree and side; d of a 0-form is a 1-form.
  //    The de Rham map of f(x, y) = x² + y gives its values at vertices;
  //    the de Rham map of df = 2x dx + dy integrates it over edges; and
  //    d R(f) = R(df) (Stokes on each edge).
  const auto f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x[0] * x[0] + x[1]); };
  const auto df = [](const Eigen::VectorXd& x) { return Eigen::Vector3d(2 * x[0], 1, 0).eval(); };
  const dec::Cochain f0 = dec::de_rham(K, 0, f);
  const dec::Cochain alpha = dec::de_rham(K, 1, df);
  const dec::Cochain d_f0 = dec::exterior_derivative(K, f0);
  if ((d_f0.values() - alpha.values()).cwiseAbs().maxCoeff() > 1e-14) return 3;

  // 6. Solve something: recover the potential u with du = α, u(0) = 0,
  //    from the normal equations d0ᵀ d0 u = d0ᵀ α (vertex 0 eliminated).
  const dec::SparseMatrix L = d0.transpose() * d0;
  const Eigen::VectorXd rhs = d0.transpose() * alpha.values();
  const int n = static_cast<int>(L.rows());
  const dec::SparseMatrix Li = L.bottomRightCorner(n - 1, n - 1);
  Eigen::SimplicialLDLT<dec::SparseMatrix> solver(Li);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  u.tail(n - 1) = solver.solve(rhs.tail(n - 1));
  const double error = (u - (f0.values().array() - f0[0]).matrix()).cwiseAbs().maxCoeff();
  std::cout << "potential recovered, max error " << error << "\n";
  if (error > 1e-12) return 4;

  // 7. Take a star and solve with it: the circumcentric ⋆1 of the square
  //    (0.5 on the sides, 0 on the diagonal, whose dual edge has length 0:
  //    both circumcenters are the square's centre), and the discrete
  //    Poisson problem Δu = δ d u = ⋆0⁻¹ d0ᵀ ⋆1 d0 u = f with u = 0 at
  //    vertices 0, 1, 3 and f = 1 at vertex 2, in its symmetric weak form
  //    d0ᵀ ⋆1 d0 u = ⋆0 f.
  const dec::Geometry G(K);
  const Eigen::VectorXd& star1 = G.hodge_star(1);  // one value per edge, edge order as above
  std::cout << "star1: " << star1.transpose() << " (zero entries: " << G.zero_star_entries(1).size() << ")\n";
  if (G.zero_star_entries(1).size() != 1) return 5;
  const dec::SparseMatrix A = G.weak_laplacian(0);  // d0ᵀ ⋆1 d0, the cotan Laplacian
  const double u2 = G.hodge_star(0)[2] / A.coeff(2, 2);  // the one free unknown
  std::cout << "u at vertex 2: " << u2 << "\n";
  if (std::abs(u2 - 0.25) > 1e-15) return 6;  // ⋆0 = 1/4 there (1/8 per triangle), (d0ᵀ⋆1 d0)_22 = ½ + ½

  // 8. Generated meshes: the 6·4³ tetrahedra of the unit box (Example 42).
  const dec::SimplicialComplex B = dec::box(4).complex();
  if (B.euler_characteristic() != 1 || B.num_top_simplices() != 384) return 7;
  std::cout << "tour ok\n";
  return 0;
}
