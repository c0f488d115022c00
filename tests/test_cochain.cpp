// Chains, cochains, the pairing, d and ∂ on them: Stokes, degrees, sides.

#include <dec/cochain.hpp>
#include <dec/error.hpp>
#include <dec/generators.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace dec;
using dec::test::expect_input_error;

namespace {
Eigen::VectorXd random_integers(Index size, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(-50, 50);
  Eigen::VectorXd v(size);
  for (Index i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}
}  // namespace

TEST(Cochain, StokesHoldsExactlyOnIntegerData) {
  std::mt19937 rng(5);
  for (const Mesh& m : {box(2), hollow_cube(3, 1, CubeSplit::kuhn), kuhn_grid(4, 2)}) {
    const SimplicialComplex K = m.complex();
    for (int k = 0; k < K.dimension(); ++k) {
      const Cochain alpha(K, k, random_integers(K.num_simplices(k), rng));
      const Chain c(K, k + 1, random_integers(K.num_simplices(k + 1), rng));
      // ⟨dα, c⟩ = ⟨α, ∂c⟩, in integers: exact.
      EXPECT_EQ(pairing(exterior_derivative(K, alpha), c), pairing(alpha, boundary(K, c))) << m.source << " k=" << k;
    }
  }
}

TEST(Cochain, ExteriorDerivativeSquaresToZeroOnBothSides) {
  std::mt19937 rng(9);
  const SimplicialComplex K = kuhn_grid(4, 2).complex();
  for (Side side : {Side::primal, Side::dual})
    for (int k = 0; k + 2 <= 4; ++k) {
      const Cochain a(K, k, random_integers(cell_count(K, k, side), rng), side);
      const Cochain dda = exterior_derivative(K, exterior_derivative(K, a));
      EXPECT_EQ(dda.degree(), k + 2);
      EXPECT_EQ(dda.side(), side);
      EXPECT_EQ(dda.values().cwiseAbs().maxCoeff(), 0.0);
    }
}

TEST(Cochain, DualDerivativeIsSignedTransposeOfPrimal) {
  // d̃ on dual (n−k)-cochains = (−1)^k d_{k−1}ᵀ (docs/conventions.md).
  std::mt19937 rng(2);
  const SimplicialComplex K = box(2).complex();
  for (int k = 1; k <= 3; ++k) {
    const Cochain a(K, 3 - k, random_integers(K.num_simplices(k), rng), Side::dual);
    const Eigen::VectorXd expected = (k % 2 ? -1.0 : 1.0) * (K.coboundary(k - 1).transpose() * a.values());
    EXPECT_EQ((exterior_derivative(K, a).values() - expected).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Cochain, DualCellsAreCountedByTheComplementaryDegree) {
  const SimplicialComplex K = box(1).complex();
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(cell_count(K, k, Side::dual), K.num_simplices(3 - k));
  EXPECT_EQ(Cochain(K, 1, Side::dual).size(), K.num_simplices(2));
}

TEST(CochainInput, WrongSizeIsRefused) {
  const SimplicialComplex K = box(1).complex();
  expect_input_error([&] { Cochain(K, 1, Eigen::VectorXd::Zero(3)); }, {"cochain", "degree 1", "3 values"});
  expect_input_error([&] { Cochain(K, 4); }, {"degree 4"});
}

TEST(CochainInput, PairingNeedsTheSameDegreeAndSide) {
  const SimplicialComplex K = box(1).complex();
  const Cochain a(K, 1);
  expect_input_error([&] { pairing(a, Chain(K, 2)); }, {"1-cochain", "2-chain"});
  expect_input_error([&] { pairing(a, Chain(K, 2, Side::dual)); }, {"dual"});
}

TEST(CochainInput, TopDegreeHasNoDerivative) {
  const SimplicialComplex K = box(1).complex();
  expect_input_error([&] { exterior_derivative(K, Cochain(K, 3)); }, {"no derivative"});
  expect_input_error([&] { boundary(K, Chain(K, 0)); }, {"0-chain"});
  const SimplicialComplex other = box(2).complex();
  expect_input_error([&] { exterior_derivative(other, Cochain(K, 1)); }, {"values"});
}
