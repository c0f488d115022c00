// The Laplace–Beltrami spectrum on an irregular sphere
// (dec::irregular_icosphere): the input's
// circumcentric ⋆0 is not a mass (negative entries), while on the intrinsic
// Delaunay triangulation the first 25 eigenvalues converge to l(l+1) at
// second order (intrinsic.hpp, inner_product.hpp).

#include <dec/examples.hpp>
#include <dec/inner_product.hpp>
#include <dec/intrinsic.hpp>
#include <dec/solvers/eigen.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace dec {
namespace {

// Largest relative error of the first 25 eigenvalues against l(l+1)
// (l = 1..4; the 0 eigenvalue against 0 in absolute terms).
double spectrum_error(const Eigen::VectorXd& values) {
  double worst = 0;
  for (Index i = 1; i < values.size(); ++i) {
    int l = 0;
    while ((l + 1) * (l + 1) <= i) ++l;
    worst = std::max(worst, std::abs(values[i] - l * (l + 1.0)) / (l * (l + 1.0)));
  }
  return std::max(worst, std::abs(values[0]));
}

TEST(IntrinsicSpectrum, FirstTwentyFiveEigenvaluesOfAnIrregularSphereConvergeAtSecondOrder) {
  std::vector<double> h, error;
  for (int s = 1; s <= 4; ++s) {
    const SimplicialComplex K = irregular_icosphere(s).complex();
    ASSERT_EQ(K.num_top_simplices(), 60 << (2 * s));
    ASSERT_EQ(K.euler_characteristic(), 2);
    ASSERT_TRUE(K.orientation().orientable);
    // The input: ⋆0 has negative entries, so d0ᵀ⋆1d0 u = λ⋆0 u is no
    // definite pencil and the eigensolver refuses it.
    const Geometry input(K);
    EXPECT_LT(input.hodge_star(0).minCoeff(), 0) << "level " << s;
    EXPECT_THROW(solvers::smallest_eigenpairs(input.weak_laplacian(0), input.hodge_star_matrix(0), 25),
                 std::exception);
    const Discretization D(K, InnerProduct::automatic, {0}, {1});
    ASSERT_NE(D.intrinsic(), nullptr);
    ASSERT_FALSE(D.galerkin(0));
    EXPECT_GT(D.geometry().hodge_star(0).minCoeff(), 0);
    EXPECT_EQ(D.geometry().star_report(1).negative, 0);
    const SparseMatrix d0 = D.complex().coboundary(0);
    const SparseMatrix stiffness = SparseMatrix(d0.transpose()) * D.mass_matrix(1) * d0;
    const solvers::EigenResult r = solvers::smallest_eigenpairs(stiffness, D.mass_matrix(0), 25);
    ASSERT_TRUE(r.verified);
    double longest = 0;
    const auto edges = K.simplices(1);
    for (Index e = 0; e < edges.rows(); ++e)
      longest = std::max(longest, (K.positions().row(edges(e, 0)) - K.positions().row(edges(e, 1))).norm());
    h.push_back(longest);
    error.push_back(spectrum_error(r.eigenvalues));
    std::printf("level %d: %d vertices, %d flips, h %.4g, max relative error of the first 25 eigenvalues %.4g\n", s,
                static_cast<int>(K.num_vertices()), static_cast<int>(D.intrinsic()->report().flips), h.back(),
                error.back());
  }
  for (std::size_t i = 1; i < error.size(); ++i) {
    const double order = std::log(error[i - 1] / error[i]) / std::log(h[i - 1] / h[i]);
    std::printf("order %zu: %.3f\n", i, order);
    if (i + 1 == error.size()) EXPECT_GE(order, 1.8);
  }
}

}  // namespace
}  // namespace dec
