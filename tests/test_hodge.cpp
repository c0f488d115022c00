// Harmonic forms and the Hodge decomposition (docs/solvers.md, "Harmonic
// forms and the Hodge decomposition"): the number of harmonic k-forms is
// the exact Betti number (HomotopyOperator for natural, the cone
// M ∪ cone(∂M) for dirichlet), checked here against known values and the
// Lefschetz duals b_{n−k}, on surfaces and volumes, with both stars; the
// forms closed, co-closed, W-orthonormal and separated by a clear gap; a
// sliver that broke the old tolerance count, now reported as unreliable at
// the sliver; decompositions, with the diagonal star and with the Whitney
// mass matrix (mixed form), that reconstruct, are orthogonal and reproduce
// exact and harmonic inputs; empty and one-unknown spaces; the refusals.
//
// Which star where (Geometry::star_report, asserted below):
// - torus_surface: ⋆_1 is zero on every diagonal edge (each grid cell is an
//   isosceles trapezoid, a cyclic quadrilateral, so both triangles have the
//   same circumcenter), so the diagonal star has no k = 1;
// - the twisted torus and the BCC meshes made here are well-centred: every
//   diagonal star entry is positive, so the diagonal star and the
//   decomposition apply in every degree;
// - meshes/solid-torus.mesh, generated boxes and hollow cubes (cube splits):
//   zeros in ⋆_1 and ⋆_2; meshes/hollow-ball.mesh (CGAL): negative entries
//   in ⋆_1 and ⋆_2. These use InnerProduct::galerkin.

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/homotopy.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/solvers/hodge.hpp>
#include <dec/whitney.hpp>

#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace dec;
using namespace dec::solvers;

namespace {

constexpr double pi = 3.14159265358979323846;

using dec::test::Scene;

// The torus of examples.hpp with ring j turned by j/2 steps about the z axis
// and split along the other diagonal: near-equilateral triangles, every
// diagonal star entry positive (torus_surface's are zero on its diagonals).
// Going once around the tube turns by minor/2 steps, so `minor` is even and
// ring `minor` is ring 0 shifted by minor/2 vertices.
Mesh twisted_torus(int major, int minor, double R = 1.0, double r = 0.4) {
  Mesh mesh;
  mesh.vertices.resize(major * minor, 3);
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const double theta = 2 * pi * (i + 0.5 * j) / major, phi = 2 * pi * j / minor;
      mesh.vertices.row(i * minor + j) << (R + r * std::cos(phi)) * std::cos(theta),
          (R + r * std::cos(phi)) * std::sin(theta), r * std::sin(phi);
    }
  auto vertex = [&](int i, int j) {
    if (j == minor) i += minor / 2, j = 0;
    return (i % major) * minor + j;
  };
  mesh.simplices.resize(2 * major * minor, 3);
  int t = 0;
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      mesh.simplices.row(t++) << vertex(i, j), vertex(i + 1, j), vertex(i, j + 1);
      mesh.simplices.row(t++) << vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1);
    }
  mesh.source = "twisted_torus";
  return mesh;
}

// Body-centred cubic tetrahedra: for every two face-adjacent kept cubes
// (side h) the octahedron of their centres and shared face, as 4
// tetrahedra around the centre–centre edge. Each is a disphenoid with
// acute faces (edges h and h√3/2), so all its faces and itself are
// well-centred and every dual volume is positive, at the boundary too.
// Centred at the origin.
Mesh bcc_octahedra(std::array<int, 3> cells, const std::function<bool(int, int, int)>& keep, double h) {
  std::map<std::array<int, 3>, int> id;  // doubled lattice coordinates → vertex
  std::vector<std::array<int, 3>> points;
  auto vertex = [&](const std::array<int, 3>& p) {
    const auto [it, inserted] = id.emplace(p, static_cast<int>(points.size()));
    if (inserted) points.push_back(p);
    return it->second;
  };
  std::vector<std::array<int, 4>> tetrahedra;
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k) {
        if (!keep(i, j, k)) continue;
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> next{i, j, k};
          if (++next[a] >= cells[a] || !keep(next[0], next[1], next[2])) continue;
          const std::array<int, 3> c0{2 * i + 1, 2 * j + 1, 2 * k + 1};
          std::array<int, 3> c1 = c0;
          c1[a] += 2;
          const int b = (a + 1) % 3, c = (a + 2) % 3;
          const int sb[4] = {-1, 1, 1, -1}, sc[4] = {-1, -1, 1, 1};
          std::array<std::array<int, 3>, 4> corner;
          for (int q = 0; q < 4; ++q) {
            corner[q] = c0;
            corner[q][a] += 1;
            corner[q][b] += sb[q];
            corner[q][c] += sc[q];
          }
          for (int q = 0; q < 4; ++q)
            tetrahedra.push_back({vertex(c0), vertex(c1), vertex(corner[q]), vertex(corner[(q + 1) % 4])});
        }
      }
  Mesh mesh;
  mesh.vertices.resize(static_cast<Index>(points.size()), 3);
  for (std::size_t v = 0; v < points.size(); ++v)
    for (int d = 0; d < 3; ++d) mesh.vertices(static_cast<Index>(v), d) = 0.5 * h * (points[v][d] - cells[d]);
  mesh.simplices.resize(static_cast<Index>(tetrahedra.size()), 4);
  for (std::size_t t = 0; t < tetrahedra.size(); ++t)
    for (int d = 0; d < 4; ++d) mesh.simplices(static_cast<Index>(t), d) = tetrahedra[t][d];
  mesh.source = "bcc_octahedra";
  return mesh;
}

// A square ring of cubes: all but the tunnel wall ≤ i, j < n − wall.
std::function<bool(int, int, int)> ring(int n, int wall) {
  return [=](int i, int j, int) { return !(i >= wall && i < n - wall && j >= wall && j < n - wall); };
}

// A Möbius band: `segments` quads around a circle of radius 1, each cut
// into two triangles, the last glued to the first with its two sides
// swapped. Not orientable: H^k(M, ∂M) over Q is 0 in every degree
// (H_1(M, ∂M) = Z/2), where Lefschetz duality would claim (b_2, b_1, b_0).
Mesh moebius_band(int segments) {
  Mesh mesh;
  mesh.vertices.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < 2; ++j) {
      const double theta = 2 * pi * i / segments, across = 0.3 * (j - 0.5);
      mesh.vertices.row(2 * i + j) << (1 + across * std::cos(theta / 2)) * std::cos(theta),
          (1 + across * std::cos(theta / 2)) * std::sin(theta), across * std::sin(theta / 2);
    }
  auto vertex = [&](int i, int j) { return i == segments ? 1 - j : 2 * i + j; };
  mesh.simplices.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    mesh.simplices.row(2 * i) << vertex(i, 0), vertex(i + 1, 0), vertex(i, 1);
    mesh.simplices.row(2 * i + 1) << vertex(i + 1, 0), vertex(i + 1, 1), vertex(i, 1);
  }
  mesh.source = "moebius_band";
  return mesh;
}

// Moves every vertex by up to `fraction` of the shortest edge in a random
// direction (seeded): obtuse triangles, negative entries in ⋆_1.
Mesh jittered(Mesh mesh, double fraction, unsigned seed) {
  const SimplicialComplex complex = mesh.complex();
  const auto edges = complex.simplices(1);
  double shortest = std::numeric_limits<double>::infinity();
  for (Index e = 0; e < edges.rows(); ++e)
    shortest = std::min(shortest, (mesh.vertices.row(edges(e, 0)) - mesh.vertices.row(edges(e, 1))).norm());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (Index v = 0; v < mesh.vertices.rows(); ++v) {
    Eigen::RowVector3d step(uniform(rng), uniform(rng), uniform(rng));
    mesh.vertices.row(v) += fraction * shortest * step / std::max(1.0, step.norm());
  }
  mesh.source += " jittered";
  return mesh;
}

const Scene& twisted() {
  static const Scene scene(twisted_torus(12, 6));
  return scene;
}
const Scene& bcc_solid_torus() {
  // Two cubes wide and high, so that some vertices are interior (the
  // relative exact 1-forms are d of relative 0-forms).
  static const Scene scene(bcc_octahedra({5, 5, 2}, ring(5, 2), 0.4));
  return scene;
}

std::string path(const char* name) { return std::string(DEC_SOURCE_DIR) + "/meshes/" + name; }

SparseMatrix inner_product(const Geometry& geometry, int k, InnerProduct star) { return mass_matrix(geometry, k, star); }

bool diagonal_star_positive(const Geometry& geometry, int k) {
  const StarReport report = geometry.star_report(k);
  return report.zero == 0 && report.negative == 0;
}

// Checks one basis with the library's operators re-derived here: W-
// orthonormal, d_k H = 0, d_{k−1}ᵀ W H = 0 (interior rows for dirichlet),
// exact zeros on boundary rows for dirichlet, a clear gap.
void expect_harmonic_basis(const Scene& scene, const HarmonicForms& h, const std::string& label) {
  const SimplicialComplex& complex = scene.complex;
  const int k = h.degree, n = complex.dimension();
  const Eigen::MatrixXd& H = h.forms;
  ASSERT_EQ(H.rows(), complex.num_simplices(k)) << label;
  EXPECT_EQ(h.betti, h.count()) << label;
  if (h.count() == 0) return;
  const SparseMatrix W = inner_product(scene.geometry, k, h.star);
  const Eigen::MatrixXd gram = H.transpose() * (W * H);
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(h.count(), h.count())).cwiseAbs().maxCoeff(), 1e-9) << label;
  const double size = H.cwiseAbs().maxCoeff();
  if (k < n)
    EXPECT_LT((SparseMatrix(complex.coboundary(k)) * H).cwiseAbs().maxCoeff(), 1e-9 * size) << label << " closed";
  if (k > 0) {
    Eigen::MatrixXd codifferential = SparseMatrix(complex.coboundary(k - 1)).transpose() * (W * H);
    const double W_norm = (W.cwiseAbs() * Eigen::VectorXd::Ones(W.cols())).maxCoeff();
    for (Index r = 0; r < codifferential.rows(); ++r)
      if (h.boundary == BoundaryCondition::dirichlet && complex.on_boundary(k - 1)[r]) codifferential.row(r).setZero();
    EXPECT_LT(codifferential.cwiseAbs().maxCoeff(), 1e-9 * W_norm * size) << label << " co-closed";
  }
  if (h.boundary == BoundaryCondition::dirichlet)
    for (Index r = 0; r < H.rows(); ++r)
      if (complex.on_boundary(k)[r]) ASSERT_EQ(H.row(r).cwiseAbs().maxCoeff(), 0.0) << label << " row " << r;
  EXPECT_LT(h.closed_residual, 1e-10) << label;
  EXPECT_LT(h.coclosed_residual, 1e-10) << label;
  EXPECT_LT(h.gap, 1e-6) << label;
  EXPECT_TRUE(h.verified) << label;
  EXPECT_TRUE(h.reliable) << label << ": " << h.diagnostic;
  EXPECT_EQ(h.gap_simplex, -1) << label;
  EXPECT_TRUE(h.diagnostic.empty()) << label;
  EXPECT_EQ(h.betti, h.count()) << label;
  EXPECT_NE(h.star, InnerProduct::automatic) << label;
}

// b_k for every k, checking each basis; prints the measurements.
std::vector<int> harmonic_counts(const Scene& scene, const HarmonicOptions& options, const std::string& label) {
  std::vector<int> counts;
  for (int k = 0; k <= scene.dimension(); ++k) {
    const HarmonicForms h = harmonic_forms(scene.geometry, k, options);
    const std::string name = label + " " + to_string(options.star) + " " + to_string(options.boundary) + " k=" +
                             std::to_string(k);
    expect_harmonic_basis(scene, h, name);
    const double above = h.eigenvalues.size() > h.count() ? h.eigenvalues[h.count()] / h.scale : 0;
    std::printf("[ harmonic ] %-44s b=%d unknowns=%d %s gap=%.1e λ_b/scale=%.1e closed=%.1e coclosed=%.1e "
                "laplacian=%d %.3f s\n",
                name.c_str(), h.count(), h.unknowns,
                h.method == HarmonicMethod::projection ? "project" : h.dense ? "dense  " : "lanczos", h.gap, above,
                h.closed_residual, h.coclosed_residual, h.hodge_laplacian, h.seconds);
    counts.push_back(h.count());
  }
  return counts;
}

std::vector<int> betti(const Scene& scene) { return HomotopyOperator(scene.complex).betti_numbers(); }
std::vector<int> reversed(std::vector<int> b) { return {b.rbegin(), b.rend()}; }

HarmonicOptions with(InnerProduct star, BoundaryCondition boundary,
                     HarmonicMethod method = HarmonicMethod::automatic) {
  HarmonicOptions options;
  options.star = star;
  options.boundary = boundary;
  options.method = method;
  return options;
}

// The smooth field F = (−y + xz, x + y², z + xy), with circulation around
// both loops of the tori (curl F = (x, x − y, 2)).
Eigen::Vector3d field(const Eigen::Vector3d& x) {
  return {-x.y() + x.x() * x.z(), x.x() + x.y() * x.y(), x.z() + x.x() * x.y()};
}

// ω(edge [v0 v1]) = F(midpoint)·(x1 − x0) (midpoint rule).
Eigen::VectorXd circulation(const SimplicialComplex& complex) {
  const auto edges = complex.simplices(1);
  const PositionMatrix& x = complex.positions();
  Eigen::VectorXd omega(edges.rows());
  for (Index e = 0; e < edges.rows(); ++e) {
    const Eigen::Vector3d a = x.row(edges(e, 0)).transpose(), b = x.row(edges(e, 1)).transpose();
    omega[e] = field(0.5 * (a + b)).dot(b - a);
  }
  return omega;
}

// ω(triangle [v0 v1 v2]) = F(centroid)·((x1 − x0) × (x2 − x0))/2 (the flux).
Eigen::VectorXd flux(const SimplicialComplex& complex) {
  const auto faces = complex.simplices(2);
  const PositionMatrix& x = complex.positions();
  Eigen::VectorXd omega(faces.rows());
  for (Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = x.row(faces(f, 0)).transpose(), b = x.row(faces(f, 1)).transpose(),
                          c = x.row(faces(f, 2)).transpose();
    omega[f] = field((a + b + c) / 3).dot((b - a).cross(c - a)) / 2;
  }
  return omega;
}

Eigen::VectorXd zero_on_boundary(const SimplicialComplex& complex, int k, Eigen::VectorXd omega) {
  for (Index i = 0; i < omega.size(); ++i)
    if (complex.on_boundary(k)[i]) omega[i] = 0;
  return omega;
}

double star_norm(const Geometry& geometry, int k, const Eigen::VectorXd& x) {
  return std::sqrt(x.dot(geometry.hodge_star(k).cwiseProduct(x)));
}

double w_norm(const SparseMatrix& W, const Eigen::VectorXd& x) { return std::sqrt(x.dot(W * x)); }

// Checks a decomposition against its definition, with the operators
// re-derived here, in the inner product W of the star it used
// (harmonic_basis.star): the parts reconstruct ω, are W-orthogonal,
// exact = d potential, W coexact = dᵀ copotential (coexact = W⁻¹ dᵀ b
// without inverting W; interior rows for dirichlet), and are of the stated
// sizes relative to ω (0 = at noise level, 1 = must be a real part).
void expect_decomposition(const Scene& scene, int k, const Eigen::VectorXd& omega, const HodgeDecomposition& h,
                          std::array<bool, 3> nonzero, const std::string& label) {
  const SimplicialComplex& complex = scene.complex;
  const int n = complex.dimension();
  const InnerProduct star = h.harmonic_basis.star;
  ASSERT_NE(star, InnerProduct::automatic) << label;
  const bool dirichlet = h.harmonic_basis.boundary == BoundaryCondition::dirichlet;
  const SparseMatrix W = inner_product(scene.geometry, k, star);
  // ⟨·,·⟩_W of relative cochains: boundary values are 0, so the full W serves.
  const double size = w_norm(W, omega);
  EXPECT_LT(h.reconstruction_error, 1e-10) << label;
  EXPECT_LT(w_norm(W, omega - h.exact - h.coexact - h.harmonic) / size, 1e-10) << label;
  EXPECT_LT(h.orthogonality_exact_coexact, 1e-8) << label;
  EXPECT_LT(h.orthogonality_exact_harmonic, 1e-8) << label;
  EXPECT_LT(h.orthogonality_coexact_harmonic, 1e-8) << label;
  const std::array<const Eigen::VectorXd*, 3> parts{&h.exact, &h.coexact, &h.harmonic};
  const char* names[3] = {"exact", "coexact", "harmonic"};
  std::array<double, 3> fraction{};
  for (int p = 0; p < 3; ++p) {
    fraction[p] = w_norm(W, *parts[p]) / size;
    if (nonzero[p])
      EXPECT_GT(fraction[p], 1e-3) << label << " " << names[p];
    else
      EXPECT_LT(fraction[p], 1e-9) << label << " " << names[p];
  }
  // Cosines of the parts that are really there.
  for (int p = 0; p < 3; ++p)
    for (int q = p + 1; q < 3; ++q)
      if (nonzero[p] && nonzero[q])
        EXPECT_LT(std::abs(parts[p]->dot(W * *parts[q])) / (fraction[p] * fraction[q] * size * size), 1e-8)
            << label << " cos(" << names[p] << ", " << names[q] << ")";
  if (k > 0) {
    ASSERT_EQ(h.potential.size(), complex.num_simplices(k - 1));
    EXPECT_LT((SparseMatrix(complex.coboundary(k - 1)) * h.potential - h.exact).cwiseAbs().maxCoeff(),
              1e-12 * omega.cwiseAbs().maxCoeff())
        << label;
  } else {
    EXPECT_EQ(h.potential.size(), 0);
  }
  if (k < n) {
    ASSERT_EQ(h.copotential.size(), complex.num_simplices(k + 1));
    // W coexact = d_kᵀ b; both sides' terms bound the round-off.
    Eigen::VectorXd load = SparseMatrix(complex.coboundary(k)).transpose() * h.copotential, Wc = W * h.coexact;
    Eigen::VectorXd terms = SparseMatrix(complex.coboundary(k)).cwiseAbs().transpose() * h.copotential.cwiseAbs() +
                            W.cwiseAbs() * h.coexact.cwiseAbs();
    if (dirichlet) {  // relative: W⁻¹ d_kᵀ b on interior rows, W restricted to them
      load = zero_on_boundary(complex, k, load);
      Wc = zero_on_boundary(complex, k, Wc);
      terms = zero_on_boundary(complex, k, terms);
      for (Index i = 0; i < h.coexact.size(); ++i)
        if (complex.on_boundary(k)[i]) ASSERT_EQ(h.coexact[i], 0.0) << label << " boundary row " << i;
    }
    if (star == InnerProduct::diagonal)
      EXPECT_LT((Wc - load).cwiseAbs().maxCoeff(), 1e-12 * terms.maxCoeff() + 1e-300) << label;
    else  // to the accuracy of the Cholesky solve with M_k (ε·κ(M_k))
      EXPECT_LT((Wc - load).cwiseAbs().maxCoeff(), 1e-9 * terms.maxCoeff() + 1e-300) << label;
  } else {
    EXPECT_EQ(h.copotential.size(), 0);
  }
  std::printf(
      "[ hodge    ] %-36s %s |e|=%.3f |c|=%.3f |h|=%.3f recon=%.1e orth=%.1e,%.1e,%.1e "
      "%s %d+%d it, res %.1e,%.1e %.3f s\n",
      label.c_str(), to_string(star), fraction[0], fraction[1], fraction[2], h.reconstruction_error,
      h.orthogonality_exact_coexact, h.orthogonality_exact_harmonic, h.orthogonality_coexact_harmonic,
      to_string(h.exact_solve.method), h.exact_solve.iterations, h.coexact_solve.iterations,
      h.exact_solve.relative_residual, h.coexact_solve.relative_residual, h.seconds);
}

// Runs `call`, expects a SolverError whose message contains every fragment.
void expect_solver_error(const std::function<void()>& call, const std::vector<std::string>& fragments) {
  try {
    call();
    ADD_FAILURE() << "expected dec::solvers::SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    for (const auto& fragment : fragments)
      EXPECT_NE(what.find(fragment), std::string::npos) << "'" << what << "' lacks '" << fragment << "'";
  }
}

// Natural counts = the Betti numbers, dirichlet counts = their Lefschetz
// duals b_{n−k} (an orientable manifold with boundary).
void expect_betti_numbers_and_duals(const Scene& scene, InnerProduct star, const std::string& label) {
  ASSERT_TRUE(scene.complex.orientation().orientable) << label;
  ASSERT_TRUE(scene.complex.boundary_complex().has_value()) << label;
  const std::vector<int> b = betti(scene);
  EXPECT_EQ(harmonic_counts(scene, with(star, BoundaryCondition::natural), label), b) << label;
  EXPECT_EQ(harmonic_counts(scene, with(star, BoundaryCondition::dirichlet), label), reversed(b)) << label;
}

}  // namespace

// --- names --------------------------------------------------------------

TEST(HodgeNames, RoundTripAndUnknownNamesListTheNames) {
  for (BoundaryCondition b : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
    EXPECT_EQ(boundary_condition_from_name(to_string(b)), b);
  for (InnerProduct s : {InnerProduct::diagonal, InnerProduct::galerkin, InnerProduct::automatic})
    EXPECT_EQ(inner_product_from_name(to_string(s)), s);
  EXPECT_STREQ(to_string(InnerProduct::automatic), "automatic");
  dec::test::expect_input_error([] { boundary_condition_from_name("neumann"); }, {"neumann", "natural", "dirichlet"});
  dec::test::expect_input_error([] { inner_product_from_name("lumped"); }, {"lumped", "diagonal", "galerkin", "automatic"});
  for (HarmonicMethod m : {HarmonicMethod::spectral, HarmonicMethod::projection, HarmonicMethod::automatic})
    EXPECT_EQ(harmonic_method_from_name(to_string(m)), m);
  dec::test::expect_input_error([] { harmonic_method_from_name("lanczos"); },
                                {"lanczos", "spectral", "projection", "automatic"});
}

// --- exact Betti numbers, absolute and relative --------------------------

// relative_betti_numbers against known values and, for orientable
// manifolds, against Lefschetz duality b_{n−k} computed independently from
// the absolute numbers; without boundary both agree.
TEST(BettiNumbers, RelativeNumbersAreLefschetzDualsOnOrientableManifolds) {
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"torus_surface(12,6)", torus_surface(12, 6)},
      {"disk.off", io::read_mesh(path("disk.off"))},
      {"solid-torus.mesh", io::read_mesh(path("solid-torus.mesh"))},
      {"hollow_cube(3,1)", hollow_cube(3, 1)},
      {"box(2)", box(2)}};
  const std::vector<std::vector<int>> absolute = {{1, 2, 1}, {1, 0, 0}, {1, 1, 0, 0}, {1, 0, 1, 0}, {1, 0, 0, 0}};
  const std::vector<std::vector<int>> relative = {{1, 2, 1}, {0, 0, 1}, {0, 0, 1, 1}, {0, 1, 0, 1}, {0, 0, 0, 1}};
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const SimplicialComplex complex = meshes[m].second.complex();
    ASSERT_TRUE(complex.orientation().orientable) << meshes[m].first;
    EXPECT_EQ(absolute_betti_numbers(complex), absolute[m]) << meshes[m].first;
    EXPECT_EQ(relative_betti_numbers(complex), relative[m]) << meshes[m].first;
    EXPECT_EQ(betti_numbers(complex, BoundaryCondition::natural), absolute[m]) << meshes[m].first;
    EXPECT_EQ(betti_numbers(complex, BoundaryCondition::dirichlet), relative[m]) << meshes[m].first;
    if (complex.boundary_complex().has_value())
      EXPECT_EQ(relative_betti_numbers(complex), reversed(absolute[m])) << meshes[m].first << " (Lefschetz)";
  }
}

// The cone construction assumes no orientability: on a Möbius band the
// relative numbers are all 0 over Q (H_1(M, ∂M) = Z/2), not the (0, 1, 1)
// duality would give, and the dirichlet harmonic forms follow them.
TEST(BettiNumbers, MoebiusBandRelativeNumbersVanishOverTheRationals) {
  const Scene scene(moebius_band(12));
  ASSERT_FALSE(scene.complex.orientation().orientable);
  EXPECT_EQ(absolute_betti_numbers(scene.complex), (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(relative_betti_numbers(scene.complex), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::galerkin, BoundaryCondition::natural), "moebius band"),
            (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::galerkin, BoundaryCondition::dirichlet), "moebius band"),
            (std::vector<int>{0, 0, 0}));
}

// A complex of one simplex and of two disjoint ones: relative H^0 counts the
// components without boundary, so b_0 of the cone loses 1 only once.
TEST(BettiNumbers, ClosedComponentsKeepTheirRelativeZeroForms) {
  Mesh two = torus_surface(6, 4);      // a closed component …
  const Mesh disk = regular_plane(2);  // … and a disk
  const Index V = two.vertices.rows(), T = two.simplices.rows();
  two.vertices.conservativeResize(V + disk.vertices.rows(), 3);
  two.vertices.bottomRows(disk.vertices.rows()).setZero();
  two.vertices.bottomRows(disk.vertices.rows()).leftCols(disk.vertices.cols()) = disk.vertices;
  two.vertices.bottomRows(disk.vertices.rows()).col(2).array() += 5;
  two.simplices.conservativeResize(T + disk.simplices.rows(), 3);
  two.simplices.bottomRows(disk.simplices.rows()) = disk.simplices.array() + static_cast<int>(V);
  const SimplicialComplex complex = two.complex();
  EXPECT_EQ(absolute_betti_numbers(complex), (std::vector<int>{2, 2, 1}));
  EXPECT_EQ(relative_betti_numbers(complex), (std::vector<int>{1, 2, 2}));
}

// --- counts against the Betti numbers ----------------------------------

TEST(HarmonicForms, TorusSurfaceGalerkinCountsAreBettiNumbers) {
  const Scene scene(torus_surface(12, 6));
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 2, 1}));
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::galerkin, BoundaryCondition::natural), "torus_surface(12,6)"),
            betti(scene));
  // No boundary: relative = absolute.
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::galerkin, BoundaryCondition::dirichlet), "torus_surface(12,6)"),
            betti(scene));
}

TEST(HarmonicForms, SampleSurfaceMeshesCountsAreBettiNumbers) {
  const Scene torus(io::read_mesh(path("torus.ply")));  // torus_surface(24, 12): zeros in ⋆_1
  EXPECT_GT(torus.geometry.star_report(1).zero, 0);
  EXPECT_EQ(harmonic_counts(torus, with(InnerProduct::galerkin, BoundaryCondition::natural), "torus.ply"),
            (std::vector<int>{1, 2, 1}));
  const Scene sphere(io::read_mesh(path("sphere.obj")));  // icosphere(3): well-centred
  for (int k = 0; k <= 2; ++k) ASSERT_TRUE(diagonal_star_positive(sphere.geometry, k)) << k;
  for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin})
    EXPECT_EQ(harmonic_counts(sphere, with(star, BoundaryCondition::natural), "sphere.obj"),
              (std::vector<int>{1, 0, 1}));
}

TEST(HarmonicForms, TorusSurfaceDiagonalStarRefusesDegreeOneOnly) {
  // Every cell is a cyclic trapezoid: ⋆_1 vanishes on the 72 diagonals.
  const Scene scene(torus_surface(12, 6));
  EXPECT_EQ(scene.geometry.star_report(1).zero, 72);
  EXPECT_TRUE(diagonal_star_positive(scene.geometry, 0));
  EXPECT_TRUE(diagonal_star_positive(scene.geometry, 2));
  const HarmonicOptions diagonal = with(InnerProduct::diagonal, BoundaryCondition::natural);
  dec::test::expect_input_error([&] { harmonic_forms(scene.geometry, 1, diagonal); },
                                {"harmonic_forms(1)", "⋆_1", "72 entries are zero", "InnerProduct::galerkin"});
  // k = 0 and k = 2 need ⋆_1 only as a weight (E, resp. D): a stand-in is
  // used, the kernel is unchanged, and L is not the Hodge Laplacian.
  for (int k : {0, 2}) {
    const HarmonicForms h = harmonic_forms(scene.geometry, k, diagonal);
    EXPECT_EQ(h.count(), 1) << k;
    EXPECT_FALSE(h.hodge_laplacian) << k;
    expect_harmonic_basis(scene, h, "torus_surface diagonal k=" + std::to_string(k));
  }
  // The automatic kind (the default) takes M_1 where ⋆_1 fails, ⋆_0 and ⋆_2
  // where they are positive.
  EXPECT_EQ(HarmonicOptions().star, InnerProduct::automatic);
  const std::array<InnerProduct, 3> used{InnerProduct::diagonal, InnerProduct::galerkin, InnerProduct::diagonal};
  for (int k = 0; k <= 2; ++k) {
    EXPECT_EQ(resolve_star(scene.geometry, k, InnerProduct::automatic, BoundaryCondition::natural), used[k]) << k;
    const HarmonicForms h = harmonic_forms(scene.geometry, k);
    EXPECT_EQ(h.star, used[k]) << k;
    EXPECT_EQ(h.count(), k == 1 ? 2 : 1) << k;
    expect_harmonic_basis(scene, h, "torus_surface automatic k=" + std::to_string(k));
  }
}

TEST(HarmonicForms, TwistedTorusDiagonalCountsAreBettiNumbers) {
  const Scene& scene = twisted();
  for (int k = 0; k <= 2; ++k) ASSERT_TRUE(diagonal_star_positive(scene.geometry, k)) << k;
  const HarmonicOptions diagonal = with(InnerProduct::diagonal, BoundaryCondition::natural);
  EXPECT_EQ(harmonic_counts(scene, diagonal, "twisted_torus(12,6)"), (std::vector<int>{1, 2, 1}));
  // No boundary: relative = absolute.
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::diagonal, BoundaryCondition::dirichlet), "twisted_torus(12,6)"),
            (std::vector<int>{1, 2, 1}));
  for (int k = 0; k <= 2; ++k) {
    EXPECT_TRUE(harmonic_forms(scene.geometry, k,
                               with(InnerProduct::diagonal, BoundaryCondition::natural, HarmonicMethod::spectral))
                    .hodge_laplacian)
        << k;
    EXPECT_EQ(harmonic_forms(scene.geometry, k).star, InnerProduct::diagonal) << "automatic, k = " << k;
  }
  EXPECT_EQ(harmonic_counts(scene, with(InnerProduct::galerkin, BoundaryCondition::natural), "twisted_torus(12,6)"),
            (std::vector<int>{1, 2, 1}));
}

TEST(HarmonicForms, LanczosAndDenseSpanTheSameSpace) {
  // The W-orthogonal projectors H Hᵀ W onto the two bases agree.
  const Scene& scene = twisted();
  for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin}) {
    HarmonicOptions lanczos = with(star, BoundaryCondition::natural, HarmonicMethod::spectral), dense = lanczos;
    lanczos.dense_max_unknowns = 0;
    dense.dense_max_unknowns = 100000;
    const HarmonicForms a = harmonic_forms(scene.geometry, 1, lanczos), b = harmonic_forms(scene.geometry, 1, dense);
    ASSERT_FALSE(a.dense);
    ASSERT_TRUE(b.dense);
    ASSERT_EQ(a.count(), 2);
    ASSERT_EQ(b.count(), 2);
    const SparseMatrix W = inner_product(scene.geometry, 1, star);
    const Eigen::MatrixXd Pa = a.forms * (a.forms.transpose() * W), Pb = b.forms * (b.forms.transpose() * W);
    EXPECT_LT((Pa - Pb).cwiseAbs().maxCoeff(), 1e-8) << to_string(star);
    // The eigenvalues above the kernel agree too.
    EXPECT_NEAR(a.eigenvalues[2], b.eigenvalues[2], 1e-8 * b.eigenvalues[2]) << to_string(star);
  }
}

// Two tori sharing one vertex: a non-manifold surface, b = (1, 4, 2).
Mesh wedge_of_tori() {
  const Mesh a = twisted_torus(12, 6);
  Mesh b = twisted_torus(10, 5);
  b.vertices.col(0).array() += 2 * (a.vertices.col(0).maxCoeff() - b.vertices.col(0).minCoeff());
  const Index V = a.vertices.rows();
  Mesh two;
  two.vertices.resize(V + b.vertices.rows() - 1, 3);
  two.vertices.topRows(V) = a.vertices;
  two.vertices.bottomRows(b.vertices.rows() - 1) = b.vertices.bottomRows(b.vertices.rows() - 1);
  two.simplices.resize(a.simplices.rows() + b.simplices.rows(), 3);
  two.simplices.topRows(a.simplices.rows()) = a.simplices;
  for (Index t = 0; t < b.simplices.rows(); ++t)
    for (int j = 0; j < 3; ++j) {  // b's vertex 0 becomes a's vertex 0, the others shift past a's
      const int v = b.simplices(t, j);
      two.simplices(a.simplices.rows() + t, j) = v == 0 ? 0 : static_cast<int>(V) + v - 1;
    }
  return two;
}

// A unit square of 8 × 8 Kuhn cells with two square holes and, apart, a
// twisted torus: b = (2, 4, 1), relative (1, 4, 2) (the torus keeps its
// constants and volume form; the plate's relative 1-forms are dual to its
// two holes and the torus's two loops).
Mesh plate_with_holes_and_torus() {
  const Mesh grid = kuhn_grid(2, 8);
  Mesh plate;
  plate.vertices = Eigen::MatrixXd::Zero(grid.vertices.rows(), 3);
  plate.vertices.leftCols(2) = grid.vertices;
  std::vector<Eigen::RowVector3i> kept;
  for (Index t = 0; t < grid.simplices.rows(); ++t) {
    Eigen::RowVector2d centre = Eigen::RowVector2d::Zero();
    for (int j = 0; j < 3; ++j) centre += grid.vertices.row(grid.simplices(t, j)) / 3;
    const Eigen::RowVector2d cell = (centre / grid.vertices.col(0).maxCoeff() * 8).array().floor();
    const bool hole = (cell == Eigen::RowVector2d(2, 2)) || (cell == Eigen::RowVector2d(5, 4));
    if (!hole) kept.push_back(grid.simplices.row(t));
  }
  const Mesh torus = twisted_torus(12, 6);
  const Index V = plate.vertices.rows();
  Mesh both;
  both.vertices.resize(V + torus.vertices.rows(), 3);
  both.vertices.topRows(V) = plate.vertices;
  both.vertices.bottomRows(torus.vertices.rows()) = torus.vertices.rowwise() + Eigen::RowVector3d(5, 0, 0);
  both.simplices.resize(static_cast<Index>(kept.size()) + torus.simplices.rows(), 3);
  for (std::size_t t = 0; t < kept.size(); ++t) both.simplices.row(static_cast<Index>(t)) = kept[t];
  both.simplices.bottomRows(torus.simplices.rows()) = torus.simplices.array() + static_cast<int>(V);
  return both;
}

TEST(HarmonicForms, ProjectionAndSpectralSpanTheSameSpace) {
  // The W-orthogonal projectors H Hᵀ W onto the projected representatives'
  // basis and the spectral one agree, for both boundary conditions; the
  // projected bases are themselves harmonic, orthonormal and reliable
  // (expect_harmonic_basis).
  const Scene wedge(wedge_of_tori());
  ASSERT_EQ(betti(wedge), (std::vector<int>{1, 4, 2}));
  ASSERT_GT(wedge.complex.orientation().non_manifold_vertices, 0);
  const Scene plate(plate_with_holes_and_torus());
  ASSERT_EQ(betti(plate), (std::vector<int>{2, 4, 1}));
  ASSERT_EQ(relative_betti_numbers(plate.complex), (std::vector<int>{1, 4, 2}));
  const Scene solid(io::read_mesh(path("solid-torus.mesh")));
  const Scene hollow(io::read_mesh(path("hollow-ball.mesh")));
  ASSERT_EQ(relative_betti_numbers(hollow.complex), (std::vector<int>{0, 1, 0, 1}));
  struct Case {
    const Scene* scene;
    std::string label;
    InnerProduct star;
  };
  for (const Case& c : {Case{&twisted(), "twisted torus", InnerProduct::diagonal},
                        Case{&twisted(), "twisted torus", InnerProduct::galerkin},
                        Case{&wedge, "wedge of two tori", InnerProduct::galerkin},
                        Case{&plate, "plate with holes + torus", InnerProduct::galerkin},
                        Case{&solid, "solid-torus.mesh", InnerProduct::galerkin},
                        Case{&hollow, "hollow-ball.mesh", InnerProduct::galerkin}}) {
    const int n = c.scene->dimension();
    for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
      for (int k : {0, 1, n}) {
        const std::string label =
            c.label + " " + to_string(c.star) + " " + to_string(boundary) + " k=" + std::to_string(k);
        const HarmonicForms p = harmonic_forms(c.scene->geometry, k, with(c.star, boundary, HarmonicMethod::projection));
        const HarmonicForms s = harmonic_forms(c.scene->geometry, k, with(c.star, boundary, HarmonicMethod::spectral));
        EXPECT_EQ(p.method, HarmonicMethod::projection) << label;
        EXPECT_EQ(s.method, HarmonicMethod::spectral) << label;
        ASSERT_EQ(p.count(), s.count()) << label;
        ASSERT_EQ(p.count(), betti_numbers(c.scene->complex, boundary)[static_cast<std::size_t>(k)]) << label;
        expect_harmonic_basis(*c.scene, p, label + " projection");
        if (p.count() == 0) continue;
        const SparseMatrix W = inner_product(c.scene->geometry, k, p.star);
        const Eigen::MatrixXd Pp = p.forms * (p.forms.transpose() * W), Ps = s.forms * (s.forms.transpose() * W);
        EXPECT_LT((Pp - Ps).cwiseAbs().maxCoeff(), 1e-8) << label;
        std::printf("[ project  ] %-52s b=%d projection %.4f s, spectral %.4f s\n", label.c_str(), p.betti,
                    p.seconds, s.seconds);
      }
  }
  // Where it does not apply (0 < k < n other than 1) an explicit projection
  // is refused; automatic takes the spectrum there.
  dec::test::expect_input_error(
      [&] { harmonic_forms(solid.geometry, 2, with(InnerProduct::galerkin, BoundaryCondition::natural, HarmonicMethod::projection)); },
      {"HarmonicMethod::projection", "k = 2"});
  EXPECT_EQ(harmonic_forms(solid.geometry, 2).method, HarmonicMethod::spectral);
  EXPECT_EQ(harmonic_forms(solid.geometry, 1, with(InnerProduct::galerkin, BoundaryCondition::dirichlet)).method,
            HarmonicMethod::projection);
}

TEST(HarmonicForms, IcosphereCountsAreBettiNumbers) {
  const Scene scene(icosphere(2));
  for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin})
    EXPECT_EQ(harmonic_counts(scene, with(star, BoundaryCondition::natural), "icosphere(2)"),
              (std::vector<int>{1, 0, 1}));
}

TEST(HarmonicForms, SolidTorusMeshGalerkinAbsoluteAndRelative) {
  const Scene scene(io::read_mesh(path("solid-torus.mesh")));
  // Example 42 cubes: right angles everywhere, zeros in ⋆_1 and ⋆_2.
  EXPECT_GT(scene.geometry.star_report(1).zero, 0);
  EXPECT_GT(scene.geometry.star_report(2).zero, 0);
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 1, 0, 0}));
  expect_betti_numbers_and_duals(scene, InnerProduct::galerkin, "solid-torus.mesh");
  // The diagonal star still serves k = 0 and k = 3 (⋆_0, ⋆_3 positive).
  const HarmonicOptions diagonal = with(InnerProduct::diagonal, BoundaryCondition::natural);
  EXPECT_EQ(harmonic_forms(scene.geometry, 0, diagonal).count(), 1);
  HarmonicOptions relative = with(InnerProduct::diagonal, BoundaryCondition::dirichlet);
  EXPECT_EQ(harmonic_forms(scene.geometry, 3, relative).count(), 1);
  EXPECT_THROW(harmonic_forms(scene.geometry, 1, diagonal), InputError);
}

TEST(HarmonicForms, HollowBallMeshGalerkinAbsoluteAndRelative) {
  const Scene scene(io::read_mesh(path("hollow-ball.mesh")));
  // CGAL's mesh is not Delaunay in the DEC sense: negative dual volumes.
  EXPECT_GT(scene.geometry.star_report(1).negative, 0);
  EXPECT_GT(scene.geometry.star_report(2).negative, 0);
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 0, 1, 0}));
  expect_betti_numbers_and_duals(scene, InnerProduct::galerkin, "hollow-ball.mesh");
  dec::test::expect_input_error(
      [&] { harmonic_forms(scene.geometry, 2, with(InnerProduct::diagonal, BoundaryCondition::natural)); },
      {"⋆_2", "negative", "InnerProduct::galerkin"});
  // Automatic: ⋆_0 and ⋆_3 are positive, ⋆_1 and ⋆_2 are not.
  const std::array<InnerProduct, 4> used{InnerProduct::diagonal, InnerProduct::galerkin, InnerProduct::galerkin, InnerProduct::diagonal};
  for (int k = 0; k <= 3; ++k)
    EXPECT_EQ(resolve_star(scene.geometry, k, InnerProduct::automatic, BoundaryCondition::natural), used[k]) << k;
}

TEST(HarmonicForms, HollowCubeGalerkinAbsoluteAndRelative) {
  const Scene scene(hollow_cube(3, 1));
  EXPECT_GT(scene.geometry.star_report(1).zero, 0);  // the cube diagonals
  EXPECT_GT(scene.geometry.star_report(2).zero, 0);
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 0, 1, 0}));
  expect_betti_numbers_and_duals(scene, InnerProduct::galerkin, "hollow_cube(3,1)");
}

TEST(HarmonicForms, BallsHaveOnlyTheConstantsAndTheRelativeVolumeForm) {
  const Scene box_scene(box(2));
  ASSERT_EQ(betti(box_scene), (std::vector<int>{1, 0, 0, 0}));
  expect_betti_numbers_and_duals(box_scene, InnerProduct::galerkin, "box(2)");
  const Scene bcc_box(bcc_octahedra({3, 3, 3}, [](int, int, int) { return true; }, 1.0 / 3));
  for (int k = 0; k <= 3; ++k) ASSERT_TRUE(diagonal_star_positive(bcc_box.geometry, k)) << k;
  ASSERT_EQ(betti(bcc_box), (std::vector<int>{1, 0, 0, 0}));
  expect_betti_numbers_and_duals(bcc_box, InnerProduct::diagonal, "bcc box(3)");
}

TEST(HarmonicForms, WellCentredSolidTorusDiagonalAbsoluteAndRelative) {
  const Scene& scene = bcc_solid_torus();
  for (int k = 0; k <= 3; ++k) ASSERT_TRUE(diagonal_star_positive(scene.geometry, k)) << k;
  ASSERT_EQ(scene.complex.orientation().non_manifold_vertices, 0);
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 1, 0, 0}));
  expect_betti_numbers_and_duals(scene, InnerProduct::diagonal, "bcc solid torus");
  for (int k = 0; k <= 3; ++k)
    EXPECT_TRUE(harmonic_forms(scene.geometry, k, with(InnerProduct::automatic, BoundaryCondition::natural,
                                                       HarmonicMethod::spectral))
                    .hodge_laplacian)
        << k;
}

TEST(HarmonicForms, WellCentredHollowBoxDiagonalAbsoluteAndRelative) {
  // BCC tetrahedra of a 6³ block minus its central 2³: a cavity, b = (1, 0, 1, 0).
  const Scene scene(bcc_octahedra(
      {6, 6, 6}, [](int i, int j, int k) { return !(i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4); },
      1.0 / 6));
  for (int k = 0; k <= 3; ++k) ASSERT_TRUE(diagonal_star_positive(scene.geometry, k)) << k;
  ASSERT_EQ(scene.complex.orientation().non_manifold_vertices, 0);
  ASSERT_EQ(betti(scene), (std::vector<int>{1, 0, 1, 0}));
  expect_betti_numbers_and_duals(scene, InnerProduct::diagonal, "bcc hollow box");
}

// --- a sliver ------------------------------------------------------------

// solid_torus(3, 1) (genus 1, 144 tetrahedra) with its corner vertex (0,0,0),
// which only the tetrahedron [000,001,010,100] contains, moved to within
// τ·height of the opposite face: that one tetrahedron's ⋆_3 = M_3 = 1/|T|
// is 1/τ times the others'. It breaks the diagonal star near it (⋆_0..⋆_2
// get negative entries) and the Whitney mass matrices M_1, M_2 in round-off.
struct Sliver {
  explicit Sliver(double tau) : scene(mesh(tau)) {
    const Index corner = scene.complex.vertex_of_input()[corner_row];
    for (Index t = 0; t < scene.complex.num_top_simplices(); ++t)
      for (int c = 0; c < 4; ++c)
        if (scene.complex.simplices(3)(t, c) == corner) tetrahedra.push_back(t);
  }
  Mesh mesh(double tau) {
    Mesh m = solid_torus(3, 1);
    for (Index v = 0; v < m.vertices.rows(); ++v)
      if (m.vertices.row(v).norm() == 0) corner_row = v;
    // Towards the centroid (h/3)(1,1,1) of the opposite face, h = 1/3.
    m.vertices.row(corner_row) = (1 - tau) * Eigen::RowVector3d::Constant(1.0 / 9);
    return m;
  }
  // A k-simplex all of whose vertices are the sliver's.
  bool face_of_sliver(int k, Index id) const {
    const auto sliver = scene.complex.simplices(3).row(tetrahedra.at(0));
    const auto simplex = scene.complex.simplices(k).row(id);
    for (int i = 0; i <= k; ++i)
      if ((sliver.array() != simplex(i)).all()) return false;
    return true;
  }
  Index corner_row = -1;
  Scene scene;
  std::vector<Index> tetrahedra;  // those containing the moved vertex
};

TEST(HarmonicForms, SliverKeepsTheExactCountAndIsNamedWhereTheBasisIsUnreliable) {
  const Sliver sliver(1e-12);
  const Scene& scene = sliver.scene;
  ASSERT_EQ(sliver.tetrahedra.size(), 1u);
  const Eigen::VectorXd& star3 = scene.geometry.hodge_star(3);
  std::vector<double> sorted(star3.data(), star3.data() + star3.size());
  std::sort(sorted.begin(), sorted.end());
  const double ratio = star3[sliver.tetrahedra[0]] / sorted[sorted.size() / 2];
  std::printf("[ sliver   ] ⋆_3 of the sliver / median = %.3e\n", ratio);
  EXPECT_GT(ratio, 0.5e12);
  EXPECT_LT(ratio, 2e12);
  // The topology does not see the metric.
  EXPECT_EQ(betti(scene), (std::vector<int>{1, 1, 0, 0}));
  EXPECT_EQ(relative_betti_numbers(scene.complex), (std::vector<int>{0, 0, 1, 1}));

  // k = 3: the counts are b_3 = 0 and dim H^3(M, ∂M) = 1, where the old
  // rule (λ ≤ 1e-8·trace(L)/trace(W), a scale the sliver sets) would have
  // counted more: the first eigenvalue above the kernel lies below it.
  for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet}) {
    const HarmonicForms h =
        harmonic_forms(scene.geometry, 3, with(InnerProduct::automatic, boundary, HarmonicMethod::spectral));
    const std::string label = std::string("sliver k=3 ") + to_string(boundary);
    EXPECT_EQ(h.star, InnerProduct::diagonal) << label;  // ⋆_3 = 1/|T| > 0
    EXPECT_EQ(h.count(), boundary == BoundaryCondition::natural ? 0 : 1) << label;
    ASSERT_EQ(h.eigenvalues.size(), h.count() + 1) << label;
    EXPECT_LE(h.eigenvalues[h.count()], 1e-8 * h.scale) << label << ": the old count would have been right";
    std::printf("[ sliver   ] %-22s b=%d λ_{b+1}/scale=%.1e gap=%.1e reliable=%d %s\n", label.c_str(), h.betti,
                h.eigenvalues[h.count()] / h.scale, h.gap, h.reliable, h.dense ? "dense" : "lanczos");
    if (boundary == BoundaryCondition::dirichlet) expect_harmonic_basis(scene, h, label);  // dense: still separated
  }

  // k = 0: ⋆_0 has negative entries, so automatic takes M_0; the P1
  // stiffness on the sliver's vertex is ~10²⁴ times its mass against the
  // median, the round-off floor of every eigenvalue is that large, and the
  // one harmonic form (the constants) is not separated: reported, with the
  // moved vertex.
  for (Index dense : {Index(200), Index(0)}) {
    HarmonicOptions options;
    options.method = HarmonicMethod::spectral;
    options.dense_max_unknowns = dense;
    const HarmonicForms h = harmonic_forms(scene.geometry, 0, options);
    const std::string label = std::string("sliver k=0 ") + (dense ? "dense" : "lanczos");
    EXPECT_EQ(h.star, InnerProduct::galerkin) << label;
    EXPECT_EQ(h.count(), 1) << label;
    ASSERT_EQ(h.eigenvalues.size(), 2) << label;
    EXPECT_LE(h.eigenvalues[1], 1e-8 * h.scale) << label << ": the old count would have been right";
    EXPECT_FALSE(h.reliable) << label;
    EXPECT_GT(h.gap, 1e-8) << label;
    ASSERT_GE(h.gap_simplex, 0) << label;
    EXPECT_TRUE(sliver.face_of_sliver(0, h.gap_simplex)) << label << ": " << h.diagnostic;
    EXPECT_NE(h.diagnostic.find(scene.complex.describe(0, h.gap_simplex)), std::string::npos) << h.diagnostic;
    EXPECT_NE(h.diagnostic.find("unreliable"), std::string::npos) << h.diagnostic;
    std::printf("[ sliver   ] %-22s gap=%.1e: %s\n", label.c_str(), h.gap, h.diagnostic.c_str());
  }
  // The projected cocycle representatives (the default for natural k = 0
  // and k = n) need no spectrum: the constants and the (empty) 3-cycles
  // are exact, so the sliver that defeats the spectral basis leaves these
  // bases exact, orthonormal and reliable.
  for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
    for (int k : {0, 3}) {
      const HarmonicForms h = harmonic_forms(scene.geometry, k, with(InnerProduct::automatic, boundary));
      const std::string label = "sliver k=" + std::to_string(k) + " " + to_string(boundary) + " projection";
      EXPECT_EQ(h.method, HarmonicMethod::projection) << label;
      EXPECT_EQ(h.count(), boundary == BoundaryCondition::natural ? (k == 0 ? 1 : 0) : (k == 0 ? 0 : 1)) << label;
      EXPECT_EQ(h.eigenvalues.size(), 0) << label;
      expect_harmonic_basis(scene, h, label);
    }
  // With Lanczos the dirichlet 3-form is not separated either (its shift
  // follows the sliver's scale): named, the sliver itself.
  HarmonicOptions lanczos = with(InnerProduct::automatic, BoundaryCondition::dirichlet, HarmonicMethod::spectral);
  lanczos.dense_max_unknowns = 0;
  const HarmonicForms h3 = harmonic_forms(scene.geometry, 3, lanczos);
  EXPECT_EQ(h3.count(), 1);
  EXPECT_FALSE(h3.dense);
  EXPECT_FALSE(h3.reliable);
  EXPECT_EQ(h3.gap_simplex, sliver.tetrahedra[0]) << h3.diagnostic;

  // k = 1, 2: M_2 loses positive definiteness in round-off on the sliver;
  // the spectral basis needs it (k = 2 as W, k = 1 as E) and is refused
  // before any solve, naming one of its faces.
  for (int k : {1, 2}) {
    try {
      harmonic_forms(scene.geometry, k, with(InnerProduct::automatic, BoundaryCondition::natural, HarmonicMethod::spectral));
      ADD_FAILURE() << "k = " << k << ": expected a SolverError";
    } catch (const SolverError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("M_2"), std::string::npos) << what;
      EXPECT_NE(what.find("non-positive diagonal"), std::string::npos) << what;
      bool named = false;
      for (Index f = 0; f < scene.complex.num_simplices(2); ++f)
        named = named ||
                (sliver.face_of_sliver(2, f) && what.find(scene.complex.describe(2, f) + ":") != std::string::npos);
      EXPECT_TRUE(named) << what;
    }
  }
  // The projected 1-forms never touch M_2: the one harmonic 1-form of the
  // solid torus, exact in count and closed exactly.
  const HarmonicForms h1 = harmonic_forms(scene.geometry, 1);
  EXPECT_EQ(h1.method, HarmonicMethod::projection);
  ASSERT_EQ(h1.count(), 1);
  EXPECT_TRUE(h1.reliable) << h1.diagnostic;
  EXPECT_LT(h1.closed_residual, 1e-12);
  EXPECT_LT(h1.coclosed_residual, 1e-10);
  // ‖h‖_W = 1 to the round-off of the product itself, whose terms |h|ᵀ|W||h|
  // the sliver's entries of M_1 make large next to hᵀWh.
  const SparseMatrix W1 = inner_product(scene.geometry, 1, h1.star);
  const Eigen::VectorXd h = h1.forms.col(0);
  const double norm = h.dot(W1 * h), terms = h.cwiseAbs().dot(W1.cwiseAbs() * h.cwiseAbs());
  std::printf("[ sliver   ] k=1 projection: |hᵀWh − 1| = %.1e, terms |h|ᵀ|W||h| = %.1e\n", std::abs(norm - 1), terms);
  EXPECT_LT(std::abs(norm - 1), 1e-12 * terms);
}

TEST(HarmonicForms, ManyComponentKernelAsksForBettiPlusOnePairs) {
  // Six disjoint spheres: b0 = b2 = 6, so 7 pairs by Lanczos.
  const Mesh sphere = icosphere(1);
  Mesh six;
  const Index V = sphere.vertices.rows(), T = sphere.simplices.rows();
  six.vertices.resize(6 * V, 3);
  six.simplices.resize(6 * T, 3);
  for (int c = 0; c < 6; ++c) {
    six.vertices.middleRows(c * V, V) = sphere.vertices.rowwise() + Eigen::RowVector3d(3.0 * c, 0, 0);
    six.simplices.middleRows(c * T, T) = sphere.simplices.array() + static_cast<int>(c * V);
  }
  const Scene scene(six);
  HarmonicOptions options;
  options.method = HarmonicMethod::spectral;
  options.dense_max_unknowns = 0;
  for (int k : {0, 2}) {
    const HarmonicForms h = harmonic_forms(scene.geometry, k, options);
    EXPECT_FALSE(h.dense);
    EXPECT_EQ(h.count(), 6) << k;
    EXPECT_EQ(h.eigenvalues.size(), 7) << k;  // b + 1
    expect_harmonic_basis(scene, h, "six spheres k=" + std::to_string(k));
  }
  options.max_forms = 5;
  expect_solver_error([&] { harmonic_forms(scene.geometry, 0, options); },
                      {"6 harmonic 0-forms", "more than max_forms = 5"});
}

TEST(HarmonicForms, ScaledMeshGivesTheSameCounts) {
  // 1e-4 and 1e4 times the twisted torus: the gap is a ratio of eigenvalues.
  for (double factor : {1e-4, 1e4}) {
    Mesh mesh = twisted_torus(12, 6);
    mesh.vertices *= factor;
    const Scene scene(mesh);
    EXPECT_EQ(harmonic_counts(scene, {}, "twisted torus × " + std::to_string(factor)), (std::vector<int>{1, 2, 1}));
  }
}

TEST(HarmonicForms, BadArgumentsAreRefused) {
  const Scene& scene = twisted();
  dec::test::expect_input_error([&] { harmonic_forms(scene.geometry, 3); }, {"degree k = 3", "0..n = 2"});
  dec::test::expect_input_error([&] { harmonic_forms(scene.geometry, -1); }, {"degree k = -1"});
  HarmonicOptions options;
  options.kernel_tolerance = 0;
  EXPECT_THROW(harmonic_forms(scene.geometry, 1, options), InputError);
  options = {};
  options.max_forms = 0;
  EXPECT_THROW(harmonic_forms(scene.geometry, 1, options), InputError);
  options = {};
  options.max_forms = 1;  // the torus has two
  expect_solver_error([&] { harmonic_forms(scene.geometry, 1, options); }, {"more than max_forms = 1"});
}

// --- size 0 and 1: a single simplex -------------------------------------

// One equilateral triangle and one regular tetrahedron: every restricted
// cochain space has 1 (k = n) or 0 (k < n, dirichlet: every lower simplex
// is on the boundary) unknowns; natural spaces have 3, 3, 1 and 4, 6, 4, 1.
Mesh single_simplex(int n) {
  Mesh mesh;
  if (n == 2) {
    mesh.vertices.resize(3, 3);
    mesh.vertices << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
    mesh.simplices.resize(1, 3);
    mesh.simplices << 0, 1, 2;
  } else {
    mesh.vertices.resize(4, 3);
    mesh.vertices << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
    mesh.simplices.resize(1, 4);
    mesh.simplices << 0, 1, 2, 3;
  }
  mesh.source = n == 2 ? "triangle" : "tetrahedron";
  return mesh;
}

// A single simplex is contractible and its boundary is a sphere: natural
// counts 1, 0, …, 0; relative H^k(Δ, ∂Δ) = H̃^k(S^n) is 0, …, 0, 1. Run on
// empty restricted spaces (dirichlet, k < n), which used to read and write
// past Eigen's index arrays (ASan), and on one-unknown spaces.
TEST(HarmonicForms, SingleSimplexEveryDegreeBothBoundaryConditions) {
  for (int n : {2, 3}) {
    const Scene scene(single_simplex(n));
    for (int k = 0; k <= n; ++k) ASSERT_TRUE(diagonal_star_positive(scene.geometry, k)) << n << " " << k;
    for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
      for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin})
        for (int k = 0; k <= n; ++k) {
          const bool natural = boundary == BoundaryCondition::natural;
          const std::string label = std::string(natural ? "natural" : "dirichlet") + " " + to_string(star) +
                                    " n=" + std::to_string(n) + " k=" + std::to_string(k);
          const HarmonicForms h = harmonic_forms(scene.geometry, k, with(star, boundary));
          const Index unknowns = natural ? scene.complex.num_simplices(k) : (k == n ? 1 : 0);
          EXPECT_EQ(h.unknowns, unknowns) << label;
          EXPECT_EQ(h.count(), natural ? (k == 0) : (k == n)) << label;
          expect_harmonic_basis(scene, h, label);
        }
  }
}

// The decomposition on the same spaces: ω of a single simplex (natural) or
// the one relative value on the top simplex (dirichlet; every lower
// relative cochain is 0, an empty vector of unknowns).
TEST(HodgeDecomposition, SingleSimplexEveryDegreeBothBoundaryConditions) {
  for (int n : {2, 3}) {
    const Scene scene(single_simplex(n));
    for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
      for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin}) {
        for (int k = 0; k <= n; ++k) {
          const bool natural = boundary == BoundaryCondition::natural;
          const std::string label = std::string(natural ? "natural" : "dirichlet") + " " + to_string(star) +
                                    " n=" + std::to_string(n) + " k=" + std::to_string(k);
          Eigen::VectorXd omega(scene.complex.num_simplices(k));
          for (Index i = 0; i < omega.size(); ++i) omega[i] = 1.0 + 0.5 * i - 0.25 * i * i;
          if (!natural) omega = zero_on_boundary(scene.complex, k, omega);
          HodgeOptions options;
          options.boundary = boundary;
          options.star = star;
          const HodgeDecomposition h = hodge_decomposition(scene.geometry, k, omega, options);
          EXPECT_EQ(h.harmonic_basis.star, star) << label;
          const double size = omega.cwiseAbs().maxCoeff();
          EXPECT_LT((omega - h.exact - h.coexact - h.harmonic).cwiseAbs().maxCoeff(), 1e-12 * size + 1e-300) << label;
          EXPECT_LT(h.reconstruction_error, 1e-12) << label;
          EXPECT_EQ(h.potential.size(), k > 0 ? scene.complex.num_simplices(k - 1) : 0) << label;
          EXPECT_EQ(h.copotential.size(), k < n ? scene.complex.num_simplices(k + 1) : 0) << label;
          if (k > 0)
            EXPECT_LT((SparseMatrix(scene.complex.coboundary(k - 1)) * h.potential - h.exact).cwiseAbs().maxCoeff(),
                      1e-12 * size + 1e-300)
                << label;
          // Natural: only constants (k = 0) are harmonic, so a nonconstant ω
          // has a coexact part there, and every k > 0 cochain of a simplex is
          // exact or coexact. Dirichlet: the top value is harmonic (H^n(Δ, ∂Δ)
          // = Q), everything below is 0.
          const double harmonic = h.harmonic.cwiseAbs().maxCoeff();
          if (natural && k > 0) EXPECT_LT(harmonic, 1e-12 * size) << label;
          if (!natural) {
            EXPECT_EQ(h.harmonic_basis.count(), k == n ? 1 : 0) << label;
            EXPECT_LT((h.harmonic - omega).cwiseAbs().maxCoeff(), 1e-12 * size + 1e-300) << label;
          }
        }
      }
  }
}

// --- the decomposition ------------------------------------------------

TEST(HodgeDecomposition, TwistedTorusOneFormHasAllThreeParts) {
  const Scene& scene = twisted();
  const Eigen::VectorXd omega = circulation(scene.complex);
  const HodgeDecomposition h = hodge_decomposition(scene.geometry, 1, omega);
  ASSERT_EQ(h.harmonic_basis.count(), 2);
  EXPECT_GT(h.harmonic_coefficients.cwiseAbs().minCoeff(), 1e-3 * star_norm(scene.geometry, 1, omega));
  expect_decomposition(scene, 1, omega, h, {true, true, true}, "twisted torus k=1 grounded");
  // Both systems grounded (one component, closed and orientable: one
  // constant, one oriented all-±1 2-cochain) and factored.
  EXPECT_EQ(h.exact_solve.method, Method::cholmod);
  EXPECT_EQ(h.exact_solve.rank, h.exact_solve.rows - 1);
  EXPECT_EQ(h.coexact_solve.method, Method::cholmod);
  EXPECT_EQ(h.coexact_solve.rank, h.coexact_solve.rows - 1);
  // SPQR's basic solution gives the same parts (the potentials differ by
  // closed cochains only).
  HodgeOptions spqr;
  spqr.solver.method = Method::spqr;
  const HodgeDecomposition q = hodge_decomposition(scene.geometry, 1, omega, spqr);
  expect_decomposition(scene, 1, omega, q, {true, true, true}, "twisted torus k=1 spqr");
  EXPECT_EQ(q.exact_solve.method, Method::spqr);
  const double size = omega.cwiseAbs().maxCoeff();
  EXPECT_LT((q.exact - h.exact).cwiseAbs().maxCoeff(), 1e-9 * size);
  EXPECT_LT((q.coexact - h.coexact).cwiseAbs().maxCoeff(), 1e-9 * size);
  EXPECT_LT((q.harmonic - h.harmonic).cwiseAbs().maxCoeff(), 1e-9 * size);
}

TEST(HodgeDecomposition, ZeroAndTwoFormsOnTheTorus) {
  const Scene& scene = twisted();
  const PositionMatrix& x = scene.complex.positions();
  // A function: its mean is harmonic, the rest coexact (⋆⁻¹ d_0ᵀ b).
  const Eigen::VectorXd f = (x.col(0).array() * x.col(2).array() + x.col(1).array().square() + 1).matrix();
  expect_decomposition(scene, 0, f, hodge_decomposition(scene.geometry, 0, f), {false, true, true}, "torus k=0");
  // A 2-form: its total is harmonic, the rest exact.
  const Eigen::VectorXd w = flux(scene.complex);
  expect_decomposition(scene, 2, w, hodge_decomposition(scene.geometry, 2, w), {true, false, true}, "torus k=2");
}

TEST(HodgeDecomposition, ExactInputHasNoOtherPart) {
  const Scene& scene = twisted();
  const PositionMatrix& x = scene.complex.positions();
  const Eigen::VectorXd alpha = (x.col(0).array().sin() + x.col(1).array() * x.col(2).array()).matrix();
  const Eigen::VectorXd omega = SparseMatrix(scene.complex.coboundary(0)) * alpha;
  const HodgeDecomposition h = hodge_decomposition(scene.geometry, 1, omega);
  expect_decomposition(scene, 1, omega, h, {true, false, false}, "torus exact input");
  EXPECT_LT(star_norm(scene.geometry, 1, h.exact - omega) / star_norm(scene.geometry, 1, omega), 1e-10);
  // The potential is α up to a constant (the kernel of d_0).
  const Eigen::VectorXd shift = h.potential - alpha;
  EXPECT_LT((shift.array() - shift.mean()).abs().maxCoeff(), 1e-9 * alpha.cwiseAbs().maxCoeff());
}

TEST(HodgeDecomposition, HarmonicInputIsReproduced) {
  const Scene& scene = twisted();
  const HarmonicForms basis = harmonic_forms(scene.geometry, 1);
  const Eigen::VectorXd omega = basis.forms * Eigen::Vector2d(1.0, -2.0);
  const HodgeDecomposition h = hodge_decomposition(scene.geometry, 1, omega);
  expect_decomposition(scene, 1, omega, h, {false, false, true}, "torus harmonic input");
  EXPECT_LT(star_norm(scene.geometry, 1, h.harmonic - omega) / star_norm(scene.geometry, 1, omega), 1e-10);
}

TEST(HodgeDecomposition, SolidTorusAbsoluteAndRelative) {
  const Scene& scene = bcc_solid_torus();
  const Eigen::VectorXd omega = circulation(scene.complex);
  expect_decomposition(scene, 1, omega, hodge_decomposition(scene.geometry, 1, omega), {true, true, true},
                       "bcc solid torus k=1 natural");
  HodgeOptions relative;
  relative.boundary = BoundaryCondition::dirichlet;
  // Relative 1-forms: H^1(M, ∂M) = 0, so no harmonic part.
  const Eigen::VectorXd omega_0 = zero_on_boundary(scene.complex, 1, omega);
  const HodgeDecomposition h1 = hodge_decomposition(scene.geometry, 1, omega_0, relative);
  expect_decomposition(scene, 1, omega_0, h1, {true, true, false}, "bcc solid torus k=1 dirichlet");
  for (Index i = 0; i < h1.potential.size(); ++i)
    if (scene.complex.on_boundary(0)[i]) ASSERT_EQ(h1.potential[i], 0.0);
  // Relative 2-forms: H^2(M, ∂M) ≅ H_1(M), one harmonic form.
  const Eigen::VectorXd flux_0 = zero_on_boundary(scene.complex, 2, flux(scene.complex));
  const HodgeDecomposition h2 = hodge_decomposition(scene.geometry, 2, flux_0, relative);
  ASSERT_EQ(h2.harmonic_basis.count(), 1);
  expect_decomposition(scene, 2, flux_0, h2, {true, true, true}, "bcc solid torus k=2 dirichlet");
  // Absolute 2-forms: H^2(M) = 0.
  const Eigen::VectorXd w = flux(scene.complex);
  expect_decomposition(scene, 2, w, hodge_decomposition(scene.geometry, 2, w), {true, true, false},
                       "bcc solid torus k=2 natural");
}

TEST(HodgeDecomposition, RefusalsNameTheReason) {
  const Scene& scene = twisted();
  const Eigen::VectorXd omega = circulation(scene.complex);
  // The Whitney coexact system d_k M_k⁻¹ d_kᵀ is dense: CG only.
  HodgeOptions galerkin_spqr;
  galerkin_spqr.star = InnerProduct::galerkin;
  galerkin_spqr.solver.method = Method::spqr;
  dec::test::expect_input_error([&] { hodge_decomposition(scene.geometry, 1, omega, galerkin_spqr); },
                                {"M_k⁻¹", "dense", "use cg or automatic"});
  HodgeOptions cholmod;
  cholmod.solver.method = Method::cholmod;
  dec::test::expect_input_error([&] { hodge_decomposition(scene.geometry, 1, omega, cholmod); }, {"singular", "cholmod", "cg, spqr"});
  dec::test::expect_input_error([&] { hodge_decomposition(scene.geometry, 3, omega); }, {"degree k = 3"});
  // The Schur CG's preconditioner needs d_k and M_k, not a matrix.
  SolverOptions lumped;
  lumped.method = Method::cg;
  lumped.preconditioner = Preconditioner::lumped_schur;
  LinearSolver solver(lumped);
  dec::test::expect_input_error([&] { solver.factor(whitney_mass_matrix(scene.geometry, 1), MatrixKind::spd); },
                                {"lumped_schur", "diagonal or incomplete_cholesky"});
  dec::test::expect_input_error([&] { hodge_decomposition(scene.geometry, 2, omega); }, {"ω has 216 values", "144 2-simplices"});
  Eigen::VectorXd nan = omega;
  nan[3] = std::nan("");
  EXPECT_THROW(hodge_decomposition(scene.geometry, 1, nan), InputError);
  // Dirichlet takes relative cochains only.
  const Scene& solid = bcc_solid_torus();
  HodgeOptions relative;
  relative.boundary = BoundaryCondition::dirichlet;
  dec::test::expect_input_error([&] { hodge_decomposition(solid.geometry, 1, circulation(solid.complex), relative); }, {"nonzero on", "boundary 1-simplices"});
  // An explicitly diagonal star with zeros on the unknowns (torus_surface's
  // diagonals); automatic takes M_1 there instead.
  const Scene plain(torus_surface(12, 6));
  HodgeOptions diagonal;
  diagonal.star = InnerProduct::diagonal;
  dec::test::expect_input_error([&] { hodge_decomposition(plain.geometry, 1, circulation(plain.complex), diagonal); },
                                {"⋆_1", "72 entries are zero", "positive diagonal star", "InnerProduct::galerkin"});
  EXPECT_EQ(hodge_decomposition(plain.geometry, 1, circulation(plain.complex)).harmonic_basis.star, InnerProduct::galerkin);
}

// --- the decomposition with the Whitney mass matrix (mixed form) ----------

// The closed-form identities of a decomposition in the M_k inner product,
// re-derived here: d(coexact) = d ω (d kills the other two parts), the
// coexact part is M-orthogonal to every exact cochain (d_{k−1}ᵀ M c = 0 on
// the interior rows), the harmonic part closed and M-co-closed, and the
// three parts M-orthogonal to 1e-10 of ‖ω‖²_M. Tolerances are relative to
// the terms of each product.
void expect_whitney_identities(const Scene& scene, int k, const Eigen::VectorXd& omega, const HodgeDecomposition& h,
                               const std::string& label) {
  const SimplicialComplex& complex = scene.complex;
  const int n = complex.dimension();
  ASSERT_EQ(h.harmonic_basis.star, InnerProduct::galerkin) << label;
  const bool dirichlet = h.harmonic_basis.boundary == BoundaryCondition::dirichlet;
  const SparseMatrix M = whitney_mass_matrix(scene.geometry, k);
  const double size = omega.dot(M * omega);
  EXPECT_LT(h.reconstruction_error, 1e-10) << label;
  EXPECT_LT(std::max({h.orthogonality_exact_coexact, h.orthogonality_exact_harmonic, h.orthogonality_coexact_harmonic}),
            1e-10)
      << label;
  EXPECT_LT(std::abs(h.exact.dot(M * h.coexact)) / size, 1e-10) << label;
  if (k < n) {
    const SparseMatrix d = SparseMatrix(complex.coboundary(k));
    const Eigen::VectorXd terms = d.cwiseAbs() * omega.cwiseAbs();
    EXPECT_LT((d * h.coexact - d * omega).cwiseAbs().maxCoeff(), 1e-10 * terms.maxCoeff()) << label << " d c = d ω";
    EXPECT_LT((d * h.harmonic).cwiseAbs().maxCoeff(), 1e-10 * terms.maxCoeff()) << label << " d h = 0";
  }
  if (k > 0) {
    const SparseMatrix d_transpose = SparseMatrix(complex.coboundary(k - 1)).transpose();
    for (const auto& [part, name] : {std::pair{&h.coexact, "coexact"}, std::pair{&h.harmonic, "harmonic"}}) {
      Eigen::VectorXd codifferential = d_transpose * (M * *part);
      const Eigen::VectorXd terms = d_transpose.cwiseAbs() * (M.cwiseAbs() * omega.cwiseAbs());
      if (dirichlet) codifferential = zero_on_boundary(complex, k - 1, codifferential);
      EXPECT_LT(codifferential.cwiseAbs().maxCoeff(), 1e-10 * terms.maxCoeff())
          << label << " " << name << " M-co-closed";
    }
  }
  std::printf("[ whitney  ] %-36s CG %d it (res %.1e, M factor %.3f s, CG %.3f s), exact %d it, %.3f s total\n",
              label.c_str(), h.coexact_solve.iterations, h.coexact_solve.relative_residual,
              h.coexact_solve.factor_seconds, h.coexact_solve.solve_seconds, h.exact_solve.iterations, h.seconds);
}

HodgeOptions hodge_with(InnerProduct star, BoundaryCondition boundary) {
  HodgeOptions options;
  options.star = star;
  options.boundary = boundary;
  return options;
}

TEST(HodgeDecomposition, WhitneyMassOnAJitteredTorusWithNegativeStarEntries) {
  const Scene scene(jittered(torus_surface(16, 8), 0.3, 7));
  ASSERT_GT(scene.geometry.star_report(1).negative, 0);  // the diagonal decomposition is refused here
  const Eigen::VectorXd omega = circulation(scene.complex);
  for (InnerProduct star : {InnerProduct::galerkin, InnerProduct::automatic}) {
    const HodgeDecomposition h =
        hodge_decomposition(scene.geometry, 1, omega, hodge_with(star, BoundaryCondition::natural));
    ASSERT_EQ(h.harmonic_basis.count(), 2);
    const std::string label = std::string("jittered torus k=1 ") + to_string(star);
    expect_decomposition(scene, 1, omega, h, {true, true, true}, label);
    expect_whitney_identities(scene, 1, omega, h, label);
    EXPECT_EQ(h.coexact_solve.method, Method::cg);
    EXPECT_GT(h.coexact_solve.iterations, 0);
  }
  // 0- and 2-forms: a function's mean is harmonic, a 2-form's total.
  const PositionMatrix& x = scene.complex.positions();
  const Eigen::VectorXd f = (x.col(0).array() * x.col(2).array() + x.col(1).array().square() + 1).matrix();
  const HodgeDecomposition h0 =
      hodge_decomposition(scene.geometry, 0, f, hodge_with(InnerProduct::galerkin, BoundaryCondition::natural));
  expect_decomposition(scene, 0, f, h0, {false, true, true}, "jittered torus k=0 galerkin");
  expect_whitney_identities(scene, 0, f, h0, "jittered torus k=0 galerkin");
  const Eigen::VectorXd w = flux(scene.complex);
  const HodgeDecomposition h2 =
      hodge_decomposition(scene.geometry, 2, w, hodge_with(InnerProduct::galerkin, BoundaryCondition::natural));
  expect_decomposition(scene, 2, w, h2, {true, false, true}, "jittered torus k=2 galerkin");
  expect_whitney_identities(scene, 2, w, h2, "jittered torus k=2 galerkin");
}

TEST(HodgeDecomposition, WhitneyMassOnTheHollowBallAbsoluteAndRelative) {
  // CGAL's hollow ball: negative entries in ⋆_1 and ⋆_2; b = (1, 0, 1, 0),
  // relative (0, 1, 0, 1).
  const Scene scene(io::read_mesh(path("hollow-ball.mesh")));
  ASSERT_GT(scene.geometry.star_report(1).negative, 0);
  ASSERT_GT(scene.geometry.star_report(2).negative, 0);
  const HodgeOptions natural = hodge_with(InnerProduct::automatic, BoundaryCondition::natural),
                     relative = hodge_with(InnerProduct::automatic, BoundaryCondition::dirichlet);
  const Eigen::VectorXd omega1 = circulation(scene.complex), omega2 = flux(scene.complex);
  const HodgeDecomposition a1 = hodge_decomposition(scene.geometry, 1, omega1, natural);
  expect_decomposition(scene, 1, omega1, a1, {true, true, false}, "hollow ball k=1 natural");
  expect_whitney_identities(scene, 1, omega1, a1, "hollow ball k=1 natural");
  const HodgeDecomposition a2 = hodge_decomposition(scene.geometry, 2, omega2, natural);
  expect_decomposition(scene, 2, omega2, a2, {true, true, true}, "hollow ball k=2 natural");
  expect_whitney_identities(scene, 2, omega2, a2, "hollow ball k=2 natural");
  const Eigen::VectorXd omega1_0 = zero_on_boundary(scene.complex, 1, omega1);
  const HodgeDecomposition r1 = hodge_decomposition(scene.geometry, 1, omega1_0, relative);
  // H^1(M, ∂M) = Q: d of a function 0 on one boundary sphere and 1 on the
  // other, which is not d of a relative 0-form.
  ASSERT_EQ(r1.harmonic_basis.count(), 1);
  expect_decomposition(scene, 1, omega1_0, r1, {true, true, true}, "hollow ball k=1 dirichlet");
  expect_whitney_identities(scene, 1, omega1_0, r1, "hollow ball k=1 dirichlet");
  const Eigen::VectorXd omega2_0 = zero_on_boundary(scene.complex, 2, omega2);
  const HodgeDecomposition r2 = hodge_decomposition(scene.geometry, 2, omega2_0, relative);
  expect_decomposition(scene, 2, omega2_0, r2, {true, true, false}, "hollow ball k=2 dirichlet");
  expect_whitney_identities(scene, 2, omega2_0, r2, "hollow ball k=2 dirichlet");
}

TEST(HodgeDecomposition, WhitneyMassExactAndHarmonicInputsAreReproduced) {
  const Scene scene(jittered(torus_surface(16, 8), 0.3, 7));
  const HodgeOptions galerkin = hodge_with(InnerProduct::galerkin, BoundaryCondition::natural);
  const PositionMatrix& x = scene.complex.positions();
  const Eigen::VectorXd alpha = (x.col(0).array().sin() + x.col(1).array() * x.col(2).array()).matrix();
  const Eigen::VectorXd exact = SparseMatrix(scene.complex.coboundary(0)) * alpha;
  const HodgeDecomposition e = hodge_decomposition(scene.geometry, 1, exact, galerkin);
  expect_decomposition(scene, 1, exact, e, {true, false, false}, "jittered torus exact input");
  EXPECT_EQ(e.coexact_solve.iterations, 0);  // d(dα) is round-off: no solve
  const HarmonicForms basis = harmonic_forms(scene.geometry, 1, galerkin);
  const Eigen::VectorXd harmonic = basis.forms * Eigen::Vector2d(1.0, -2.0);
  const HodgeDecomposition g = hodge_decomposition(scene.geometry, 1, harmonic, galerkin);
  expect_decomposition(scene, 1, harmonic, g, {false, false, true}, "jittered torus harmonic input");
  const SparseMatrix M = whitney_mass_matrix(scene.geometry, 1);
  EXPECT_LT(w_norm(M, g.harmonic - harmonic) / w_norm(M, harmonic), 1e-10);
}

// Where both stars apply (positive ⋆ everywhere) the two decompositions use
// different inner products, so their parts differ; both must reconstruct,
// and their harmonic parts have the same dimension, b_k.
TEST(HodgeDecomposition, DiagonalAndWhitneyBothDecomposeWhereBothApply) {
  struct Case {
    const Scene* scene;
    int k;
    Eigen::VectorXd omega;
    std::array<bool, 3> parts;
    BoundaryCondition boundary;
    const char* name;
  };
  const Scene& torus = twisted();
  const Scene& solid = bcc_solid_torus();
  const std::vector<Case> cases = {
      {&torus, 1, circulation(torus.complex), {true, true, true}, BoundaryCondition::natural, "twisted torus k=1"},
      {&solid, 1, circulation(solid.complex), {true, true, true}, BoundaryCondition::natural, "bcc solid torus k=1"},
      {&solid,
       2,
       zero_on_boundary(solid.complex, 2, flux(solid.complex)),
       {true, true, true},
       BoundaryCondition::dirichlet,
       "bcc solid torus k=2 dirichlet"}};
  for (const Case& c : cases) {
    ASSERT_TRUE(diagonal_star_positive(c.scene->geometry, c.k)) << c.name;
    const HodgeDecomposition d =
        hodge_decomposition(c.scene->geometry, c.k, c.omega, hodge_with(InnerProduct::diagonal, c.boundary));
    const HodgeDecomposition g =
        hodge_decomposition(c.scene->geometry, c.k, c.omega, hodge_with(InnerProduct::galerkin, c.boundary));
    EXPECT_EQ(d.harmonic_basis.star, InnerProduct::diagonal) << c.name;
    expect_decomposition(*c.scene, c.k, c.omega, d, c.parts, std::string(c.name) + " diagonal");
    expect_decomposition(*c.scene, c.k, c.omega, g, c.parts, std::string(c.name) + " galerkin");
    expect_whitney_identities(*c.scene, c.k, c.omega, g, std::string(c.name) + " galerkin");
    EXPECT_EQ(d.harmonic_basis.count(), g.harmonic_basis.count()) << c.name;
    EXPECT_EQ(d.harmonic_coefficients.size(), g.harmonic_coefficients.size()) << c.name;
    // Automatic takes the diagonal star here, and so gives its parts exactly.
    const HodgeDecomposition a =
        hodge_decomposition(c.scene->geometry, c.k, c.omega, hodge_with(InnerProduct::automatic, c.boundary));
    EXPECT_EQ(a.harmonic_basis.star, InnerProduct::diagonal) << c.name;
    EXPECT_EQ((a.exact - d.exact).cwiseAbs().maxCoeff(), 0.0) << c.name;
  }
}

// --- a harmonic basis given ---------------------------------------------

// A basis already computed (harmonic_forms with the same options) is used as
// given: with its columns permuted and negated — still an orthonormal basis
// of ℋ¹ — the decomposition keeps that order (a recomputed basis would not)
// and the same parts; bases that do not fit are refused, naming why.
TEST(HodgeDecomposition, GivenHarmonicBasisIsUsedNotRecomputed) {
  const Scene& scene = twisted();
  const Eigen::VectorXd omega = circulation(scene.complex);
  for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin}) {
    const std::string label = std::string("given basis ") + to_string(star);
    const HodgeOptions options = hodge_with(star, BoundaryCondition::natural);
    const HodgeDecomposition computed = hodge_decomposition(scene.geometry, 1, omega, options);
    HarmonicForms basis = harmonic_forms(scene.geometry, 1, options);
    ASSERT_EQ(basis.count(), 2) << label;
    basis.forms.col(0).swap(basis.forms.col(1));
    basis.forms.col(0) *= -1;
    const HodgeDecomposition given = hodge_decomposition(scene.geometry, 1, omega, basis, options);
    EXPECT_EQ((given.harmonic_basis.forms - basis.forms).cwiseAbs().maxCoeff(), 0.0) << label;
    EXPECT_NEAR(given.harmonic_coefficients[0], -computed.harmonic_coefficients[1], 1e-12 * omega.norm()) << label;
    expect_decomposition(scene, 1, omega, given, {true, true, true}, label);
    const double size = omega.cwiseAbs().maxCoeff();
    EXPECT_LT((given.harmonic - computed.harmonic).cwiseAbs().maxCoeff(), 1e-12 * size) << label;
    EXPECT_EQ((given.exact - computed.exact).cwiseAbs().maxCoeff(), 0.0) << label;
    EXPECT_EQ((given.coexact - computed.coexact).cwiseAbs().maxCoeff(), 0.0) << label;
  }
  const HodgeOptions diagonal = hodge_with(InnerProduct::diagonal, BoundaryCondition::natural);
  const HarmonicForms basis = harmonic_forms(scene.geometry, 1, diagonal);
  dec::test::expect_input_error(
      [&] { hodge_decomposition(scene.geometry, 1, omega, basis, hodge_with(InnerProduct::galerkin, BoundaryCondition::natural)); },
      {"does not fit", "star diagonal", "star galerkin"});
  dec::test::expect_input_error(
      [&] { hodge_decomposition(scene.geometry, 1, omega, basis, hodge_with(InnerProduct::diagonal, BoundaryCondition::dirichlet)); },
      {"does not fit", "natural", "dirichlet"});
  HarmonicForms scaled = basis;
  scaled.forms *= 2;
  dec::test::expect_input_error([&] { hodge_decomposition(scene.geometry, 1, omega, scaled, diagonal); },
                                {"not W_1-orthonormal", "another geometry"});
  const Scene other(twisted_torus(14, 6));
  dec::test::expect_input_error(
      [&] { hodge_decomposition(other.geometry, 1, circulation(other.complex), basis, diagonal); },
      {"does not fit", "216 rows", "another complex"});
}

// --- grounding the singular systems ---------------------------------------

// Disjoint copies of `parts` in one mesh (positions shifted apart along x;
// all parts of the same ambient dimension); `first_vertex` receives where
// each part's vertices start.
Mesh disjoint_union(const std::vector<Mesh>& parts, std::vector<Index>& first_vertex) {
  Mesh all;
  Index V = 0, T = 0;
  for (const Mesh& part : parts) V += part.vertices.rows(), T += part.simplices.rows();
  const Index N = parts.front().vertices.cols(), n = parts.front().simplices.cols();
  all.vertices = PositionMatrix::Zero(V, N);
  all.simplices.resize(T, n);
  first_vertex.clear();
  Index v = 0, t = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Mesh& part = parts[p];
    first_vertex.push_back(v);
    all.vertices.middleRows(v, part.vertices.rows()) = part.vertices;
    all.vertices.middleRows(v, part.vertices.rows()).col(0).array() += 4.0 * static_cast<double>(p);
    all.simplices.middleRows(t, part.simplices.rows()) = part.simplices.array() + static_cast<int>(v);
    v += part.vertices.rows();
    t += part.simplices.rows();
  }
  first_vertex.push_back(V);
  all.source = "disjoint union";
  return all;
}

// The equilateral lattice patch in R³ (every triangle equilateral: ⋆_1 > 0
// up to the boundary).
Mesh flat_disk(int n) {
  Mesh disk = regular_plane(n, PlaneLattice::equilateral);
  const double size = (disk.vertices.colwise().maxCoeff() - disk.vertices.colwise().minCoeff()).maxCoeff();
  disk.vertices.conservativeResize(disk.vertices.rows(), 3);
  disk.vertices.col(2).setZero();
  disk.vertices *= 2.0 / size;
  return disk;
}

// The parts agree with those of explicit CG (the Jacobi-preconditioned
// iteration the grounding replaced), to the CG's tolerance.
void expect_same_parts(const Scene& scene, int k, const HodgeDecomposition& h, const HodgeDecomposition& cg,
                       const std::string& label) {
  const SparseMatrix W = inner_product(scene.geometry, k, h.harmonic_basis.star);
  const double size = w_norm(W, h.exact + h.coexact + h.harmonic);
  EXPECT_LT(w_norm(W, h.exact - cg.exact) / size, 1e-8) << label << " exact";
  EXPECT_LT(w_norm(W, h.coexact - cg.coexact) / size, 1e-8) << label << " coexact";
  EXPECT_LT(w_norm(W, h.harmonic - cg.harmonic) / size, 1e-12) << label << " harmonic";
}

// A closed orientable surface (the twisted torus), a disk and a closed
// sphere in one complex. The kernels the grounding relies on, counted here
// by hand: d_0 on edges has the constants of each component (3; for
// dirichlet, only those of the two closed components, since the disk's
// interior vertices are tied to its boundary ones), and d_1ᵀ on
// triangles (the diagonal coexact system and the Whitney preconditioner)
// the oriented all-±1 2-cochain of each closed component (2; for
// dirichlet also the disk's, whose boundary edges are not unknowns: 3).
// A wrong count shows in the ranks; a grounding of a component without
// kernel, or a wrong sign, in the reconstruction and the parts (the
// dropped equation is then not implied by the others).
TEST(HodgeDecomposition, GroundingOnClosedAndBoundedComponentsBothStars) {
  std::vector<Index> first;
  const Scene scene(disjoint_union({twisted_torus(12, 6), flat_disk(6), io::read_mesh(path("sphere.obj"))}, first));
  const SimplicialComplex& complex = scene.complex;
  ASSERT_EQ(absolute_betti_numbers(complex), (std::vector<int>{3, 2, 2}));
  for (int k = 0; k <= 2; ++k) ASSERT_TRUE(diagonal_star_positive(scene.geometry, k)) << k;
  for (BoundaryCondition boundary : {BoundaryCondition::natural, BoundaryCondition::dirichlet})
    for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin}) {
      const bool natural = boundary == BoundaryCondition::natural;
      const std::string label = std::string("three components k=1 ") + to_string(star) + " " + to_string(boundary);
      Eigen::VectorXd omega = circulation(complex);
      if (!natural) omega = zero_on_boundary(complex, 1, omega);
      const HodgeDecomposition h = hodge_decomposition(scene.geometry, 1, omega, hodge_with(star, boundary));
      ASSERT_EQ(h.harmonic_basis.count(), 2) << label;  // the torus's, absolute and relative
      expect_decomposition(scene, 1, omega, h, {true, true, true}, label);
      EXPECT_LT(std::max({h.orthogonality_exact_coexact, h.orthogonality_exact_harmonic,
                          h.orthogonality_coexact_harmonic}),
                1e-10)
          << label;
      // Grounded: CHOLMOD, rank = unknowns − the kernel counted above.
      EXPECT_EQ(h.exact_solve.method, Method::cholmod) << label;
      EXPECT_EQ(h.exact_solve.rows - h.exact_solve.rank, natural ? 3 : 2) << label;
      if (star == InnerProduct::diagonal) {
        EXPECT_EQ(h.coexact_solve.method, Method::cholmod) << label;
      } else {  // the Schur CG's preconditioner d_1 diag(M_1)⁻¹ d_1ᵀ, grounded alike
        EXPECT_EQ(h.coexact_solve.method, Method::cg) << label;
        EXPECT_EQ(h.coexact_solve.preconditioner, Preconditioner::lumped_schur) << label;
      }
      EXPECT_EQ(h.coexact_solve.rows - h.coexact_solve.rank, natural ? 2 : 3) << label;
      // The potential is the minimum-norm one: zero mean on each component
      // whose constants are in the kernel (natural: all three).
      if (natural)
        for (std::size_t c = 0; c + 1 < first.size(); ++c) {
          const Eigen::VectorXd a = h.potential.segment(first[c], first[c + 1] - first[c]);
          EXPECT_LT(std::abs(a.mean()), 1e-12 * h.potential.cwiseAbs().maxCoeff()) << label << " component " << c;
        }
      HodgeOptions cg = hodge_with(star, boundary);
      cg.solver.method = Method::cg;
      const HodgeDecomposition reference = hodge_decomposition(scene.geometry, 1, omega, cg);
      EXPECT_EQ(reference.exact_solve.method, Method::cg) << label;
      EXPECT_GT(reference.exact_solve.iterations, 0) << label;
      if (star == InnerProduct::galerkin) {
        EXPECT_EQ(reference.coexact_solve.preconditioner, Preconditioner::diagonal) << label;
        EXPECT_LT(3 * h.coexact_solve.iterations, reference.coexact_solve.iterations) << label;
      }
      expect_same_parts(scene, 1, h, reference, label);
    }
}

// SolveReport::residual_history of the two solves: CG's (the normal
// equations' and the Whitney Schur CG's) has iterations + 1 entries from 1;
// a grounded CHOLMOD solve's is the residual after the solve and each
// refinement step (≤ 2); a part at round-off (not solved) has none. Each
// ends at its relative_residual.
TEST(HodgeDecomposition, SolveReportsCarryTheirResidualHistories) {
  const Scene& scene = twisted();
  const Eigen::VectorXd omega = circulation(scene.complex);
  const auto expect_cg = [](const SolveReport& r, const std::string& label) {
    EXPECT_EQ(r.method, Method::cg) << label;
    ASSERT_EQ(r.residual_history.size(), static_cast<std::size_t>(r.iterations) + 1) << label;
    EXPECT_GT(r.iterations, 0) << label;
    EXPECT_EQ(r.residual_history.front(), 1.0) << label;
    EXPECT_EQ(r.residual_history.back(), r.relative_residual) << label;
    EXPECT_LT(r.relative_residual, 1e-8) << label;
  };
  const auto expect_grounded = [](const SolveReport& r, const std::string& label) {
    EXPECT_EQ(r.method, Method::cholmod) << label;
    EXPECT_GE(r.residual_history.size(), 1u) << label;
    EXPECT_LE(r.residual_history.size(), 3u) << label;
    if (!r.residual_history.empty()) EXPECT_EQ(r.residual_history.back(), r.relative_residual) << label;
  };
  const HodgeOptions diagonal = hodge_with(InnerProduct::diagonal, BoundaryCondition::natural);
  const HodgeDecomposition grounded = hodge_decomposition(scene.geometry, 1, omega, diagonal);
  expect_grounded(grounded.exact_solve, "diagonal exact, grounded");
  expect_grounded(grounded.coexact_solve, "diagonal coexact, grounded");
  HodgeOptions cg = diagonal;
  cg.solver.method = Method::cg;
  const HodgeDecomposition iterated = hodge_decomposition(scene.geometry, 1, omega, cg);
  expect_cg(iterated.exact_solve, "diagonal exact, cg");
  expect_cg(iterated.coexact_solve, "diagonal coexact, cg");
  const HodgeOptions galerkin = hodge_with(InnerProduct::galerkin, BoundaryCondition::natural);
  const HodgeDecomposition schur = hodge_decomposition(scene.geometry, 1, omega, galerkin);
  expect_cg(schur.coexact_solve, "Whitney coexact, Schur CG");
  // An exact input: d(dα) is round-off, the coexact part is not solved.
  const PositionMatrix& x = scene.complex.positions();
  const Eigen::VectorXd alpha = (x.col(0).array().sin() + x.col(1).array() * x.col(2).array()).matrix();
  const HodgeDecomposition exact =
      hodge_decomposition(scene.geometry, 1, SparseMatrix(scene.complex.coboundary(0)) * alpha, galerkin);
  EXPECT_EQ(exact.coexact_solve.iterations, 0);
  EXPECT_TRUE(exact.coexact_solve.residual_history.empty());
}

// The real projective plane, 6 vertices at the unit vectors of R⁶ (every
// triangle equilateral, every star entry positive): closed but not
// orientable, so going around a loop of triangles reverses the signs of
// d_1ᵀ's relations and d_1ᵀ has no kernel on the triangles (b_2 = 0 over
// Q). Grounding one there would drop an equation that is not implied: the
// coexact system is solved as it is, nonsingular (rank = unknowns); the
// exact part still grounds the one component's constants.
TEST(HodgeDecomposition, NonOrientableClosedSurfaceGroundsNoTriangle) {
  Mesh plane;
  plane.vertices = PositionMatrix::Identity(6, 6);
  plane.simplices.resize(10, 3);
  plane.simplices << 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0, 5, 1, 1, 2, 4, 2, 3, 5, 3, 4, 1, 4, 5, 2, 5, 1, 3;
  plane.source = "RP2";
  const Scene scene(plane);
  ASSERT_FALSE(scene.complex.orientation().orientable);
  ASSERT_EQ(absolute_betti_numbers(scene.complex), (std::vector<int>{1, 0, 0}));
  Eigen::VectorXd omega(scene.complex.num_simplices(1));
  for (Index e = 0; e < omega.size(); ++e) omega[e] = std::sin(1.0 + 3.0 * static_cast<double>(e));
  for (InnerProduct star : {InnerProduct::diagonal, InnerProduct::galerkin}) {
    const std::string label = std::string("RP2 k=1 ") + to_string(star);
    const HodgeDecomposition h =
        hodge_decomposition(scene.geometry, 1, omega, hodge_with(star, BoundaryCondition::natural));
    expect_decomposition(scene, 1, omega, h, {true, true, false}, label);
    EXPECT_EQ(h.exact_solve.method, Method::cholmod) << label;
    EXPECT_EQ(h.exact_solve.rows - h.exact_solve.rank, 1) << label;
    if (star == InnerProduct::diagonal)
      EXPECT_EQ(h.coexact_solve.method, Method::cholmod) << label;
    else
      EXPECT_EQ(h.coexact_solve.preconditioner, Preconditioner::lumped_schur) << label;
    EXPECT_EQ(h.coexact_solve.rank, h.coexact_solve.rows) << label;
    HodgeOptions cg = hodge_with(star, BoundaryCondition::natural);
    cg.solver.method = Method::cg;
    expect_same_parts(scene, 1, h, hodge_decomposition(scene.geometry, 1, omega, cg), label);
  }
}

// Where the kernel is not that of a signed graph (the exact part of 2-forms:
// d_1 has three entries a row; the diagonal coexact part of 0-forms: d_0ᵀ
// has a vertex's degree), automatic keeps CG.
TEST(HodgeDecomposition, UnknownKernelsKeepConjugateGradients) {
  const Scene& scene = twisted();
  const HodgeDecomposition two = hodge_decomposition(scene.geometry, 2, flux(scene.complex));
  EXPECT_EQ(two.exact_solve.method, Method::cg);
  EXPECT_GT(two.exact_solve.iterations, 0);
  const PositionMatrix& x = scene.complex.positions();
  const Eigen::VectorXd f = (x.col(0).array() * x.col(2).array() + x.col(1).array().square() + 1).matrix();
  const HodgeDecomposition zero = hodge_decomposition(scene.geometry, 0, f);
  EXPECT_EQ(zero.coexact_solve.method, Method::cg);
  EXPECT_GT(zero.coexact_solve.iterations, 0);
  // The guard: no direct factor above direct_max_unknowns (here 10 rows).
  HodgeOptions small;
  small.solver.direct_max_unknowns = 10;
  const HodgeDecomposition one = hodge_decomposition(scene.geometry, 1, circulation(scene.complex), small);
  EXPECT_EQ(one.exact_solve.method, Method::cg);
  EXPECT_EQ(one.coexact_solve.method, Method::cg);
  expect_decomposition(scene, 1, circulation(scene.complex), one, {true, true, true}, "twisted torus k=1 guarded");
}

// The Whitney Schur CG preconditioned by the factored lumped Schur
// complement P = d_k diag(M_k)⁻¹ d_kᵀ against the Jacobi diagonal of P
// (explicit cg): the same parts, far fewer iterations — on a surface for
// k = 1 (P grounded: one triangle for the closed torus) and k = 0 (P on
// edges, kernel the cycles: shifted), and in a volume for k = 2 dirichlet
// (P on tetrahedra, grounded: the interior faces of the one component tie
// all of them, and no boundary face is an unknown to anchor them). In a
// volume with an unknown kernel (k = 1) P is not factored: Jacobi.
TEST(HodgeDecomposition, WhitneySchurCgIsPreconditionedByTheLumpedSchurComplement) {
  const Scene torus(jittered(torus_surface(40, 20), 0.3, 11));
  const Scene ball(io::read_mesh(path("hollow-ball.mesh")));
  struct Case {
    const Scene* scene;
    int k;
    BoundaryCondition boundary;
    Index grounded;
    std::array<bool, 3> parts;
    const char* name;
  };
  const std::vector<Case> cases = {
      {&torus, 1, BoundaryCondition::natural, 1, {true, true, true}, "jittered torus(40, 20) k=1"},
      {&torus, 0, BoundaryCondition::natural, 0, {false, true, true}, "jittered torus(40, 20) k=0"},
      {&ball, 2, BoundaryCondition::dirichlet, 1, {true, true, false}, "hollow ball k=2 dirichlet"}};
  for (const Case& c : cases) {
    const std::string label = std::string(c.name) + " galerkin";
    const PositionMatrix& x = c.scene->complex.positions();
    Eigen::VectorXd omega;
    if (c.k == 0)
      omega = (x.col(0).array() * x.col(2).array() + x.col(1).array().square() + 1).matrix();
    else
      omega = zero_on_boundary(c.scene->complex, c.k,
                               c.k == 1 ? circulation(c.scene->complex) : flux(c.scene->complex));
    const HodgeOptions galerkin = hodge_with(InnerProduct::galerkin, c.boundary);
    const HodgeDecomposition h = hodge_decomposition(c.scene->geometry, c.k, omega, galerkin);
    HodgeOptions cg = galerkin;
    cg.solver.method = Method::cg;
    cg.solver.cg_tolerance = 1e-12;
    const HodgeDecomposition jacobi = hodge_decomposition(c.scene->geometry, c.k, omega, cg);
    expect_decomposition(*c.scene, c.k, omega, h, c.parts, label);
    expect_whitney_identities(*c.scene, c.k, omega, h, label);
    EXPECT_EQ(h.coexact_solve.preconditioner, Preconditioner::lumped_schur) << label;
    EXPECT_EQ(jacobi.coexact_solve.preconditioner, Preconditioner::diagonal) << label;
    EXPECT_EQ(h.coexact_solve.rows - h.coexact_solve.rank, c.grounded) << label;
    EXPECT_LT(4 * h.coexact_solve.iterations, jacobi.coexact_solve.iterations) << label;
    expect_same_parts(*c.scene, c.k, h, jacobi, label);
    std::printf("[ schur    ] %-36s lumped Schur %d it, Jacobi %d it\n", label.c_str(), h.coexact_solve.iterations,
                jacobi.coexact_solve.iterations);
  }
  const HodgeDecomposition one = hodge_decomposition(ball.geometry, 1, circulation(ball.complex),
                                                     hodge_with(InnerProduct::galerkin, BoundaryCondition::natural));
  EXPECT_EQ(one.coexact_solve.preconditioner, Preconditioner::diagonal);
}
