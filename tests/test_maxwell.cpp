// The discrete Maxwell cavity (docs/maxwell.md): on the structured grids,
// once the zero-⋆1 edges are removed or condensed, DEC is Yee's scheme and
// reproduces its eigenvalues (4/h²) Σ sin²(k_i h/2) to roundoff, also after
// relabelling the vertices and permuting the simplices; the inertia count
// agrees with the modes found; the null space is the gradients plus b_{n−1}
// harmonic fields (a hollow cube has one); the Galerkin star converges to
// the exact cavity; the leapfrog conserves its staggered energy, its bound
// is certified and a step above it grows; and the refusals.

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/solvers/maxwell.hpp>

#include "test_support.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace dec;
using namespace dec::solvers;

namespace {

constexpr double pi = 3.14159265358979323846;

using dec::test::Scene;

// The `count` smallest Yee eigenvalues of the unit cavity with `cells`
// cells per side: (m, n, p) ≥ 0, at most one zero in 3D (two polarisations
// when none is), not both zero in 2D (E in the plane: one per pair).
std::vector<double> yee_values(int dimension, int cells, std::size_t count, bool continuum = false) {
  const double h = 1.0 / cells;
  auto value = [&](int m) {
    return continuum ? (m * pi) * (m * pi) : 4 / (h * h) * std::pow(std::sin(m * pi * h / 2), 2);
  };
  std::vector<double> values;
  const int top = std::min(cells - 1, 12);
  if (dimension == 2) {
    for (int m = 0; m <= top; ++m)
      for (int n = 0; n <= top; ++n)
        if (m + n > 0) values.push_back(value(m) + value(n));
  } else {
    for (int m = 0; m <= top; ++m)
      for (int n = 0; n <= top; ++n)
        for (int p = 0; p <= top; ++p) {
          const int zeros = (m == 0) + (n == 0) + (p == 0);
          if (zeros > 1) continue;
          const double v = value(m) + value(n) + value(p);
          values.push_back(v);
          if (zeros == 0) values.push_back(v);
        }
  }
  std::sort(values.begin(), values.end());
  values.resize(count);
  return values;
}

// Random relabelling of the vertices and permutation of the top simplices
// (and of the vertices inside each), so nothing can key on the grid.
Mesh shuffled(const Mesh& mesh, unsigned seed) {
  std::mt19937 generator(seed);
  const Index V = static_cast<Index>(mesh.vertices.rows());
  std::vector<int> label(static_cast<std::size_t>(V));
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(label.begin(), label.end(), generator);
  Mesh out = mesh;
  for (Index v = 0; v < V; ++v) out.vertices.row(label[static_cast<std::size_t>(v)]) = mesh.vertices.row(v);
  std::vector<int> order(static_cast<std::size_t>(mesh.simplices.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), generator);
  for (Index t = 0; t < static_cast<Index>(order.size()); ++t) {
    std::vector<int> row;
    for (Index c = 0; c < mesh.simplices.cols(); ++c)
      row.push_back(label[static_cast<std::size_t>(mesh.simplices(order[static_cast<std::size_t>(t)], c))]);
    std::shuffle(row.begin(), row.end(), generator);
    for (Index c = 0; c < mesh.simplices.cols(); ++c) out.simplices(t, c) = row[static_cast<std::size_t>(c)];
  }
  return out;
}

double max_relative_difference(const Eigen::VectorXd& computed, const std::vector<double>& expected) {
  double worst = 0;
  for (Eigen::Index i = 0; i < computed.size(); ++i)
    worst = std::max(worst, std::abs(computed[i] - expected[static_cast<std::size_t>(i)]) / expected[static_cast<std::size_t>(i)]);
  return worst;
}

}  // namespace

TEST(MaxwellSystem, SquareGridCondensesEveryDiagonalAndIsYee) {
  const int cells = 8;
  Scene scene(kuhn_grid(2, cells));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  // Every interior diagonal has ⋆1 = 0 and lies in two triangles with ⋆2 = 1/area.
  EXPECT_EQ(system.condensed.size(), cells * cells);
  EXPECT_EQ(system.removed.size(), 0);
  EXPECT_EQ(system.pec.size(), 4 * cells);
  EXPECT_EQ(system.unknowns.size(), 2 * cells * (cells - 1));
  EXPECT_EQ(system.largest_condensed_block, 1);
  EXPECT_EQ(system.harmonic_dimension, 0);
  // The diagonal of the corner cell at (1, 0) joins two wall vertices,
  // (1 − h, 0) and (1, h), but lies in no boundary edge: it is not on the
  // wall (condensed, as every diagonal).
  // kuhn_grid numbers the point (i, j) of the grid i·(cells + 1) + j.
  const int a = scene.complex.vertex_of_input()[(cells - 1) * (cells + 1)];
  const int b = scene.complex.vertex_of_input()[cells * (cells + 1) + 1];
  const Index corner = scene.complex.find_simplex({a, b});
  ASSERT_GE(corner, 0);
  EXPECT_TRUE(scene.complex.on_boundary(0)[a] && scene.complex.on_boundary(0)[b]);
  EXPECT_FALSE(scene.complex.on_boundary(1)[corner]);
  EXPECT_TRUE(std::find(system.condensed.begin(), system.condensed.end(), corner) != system.condensed.end());
  EXPECT_EQ(system.null_space_dimension(), (cells - 1) * (cells - 1));
  // The condensed curl annihilates the gradients.
  EXPECT_LE((system.curl * system.gradient).cwiseAbs().sum(), 1e-12 * cells * cells);
  const CavityModes modes = cavity_modes(system, 10);
  const std::vector<double> yee = yee_values(2, cells, 10);
  EXPECT_LE(max_relative_difference(modes.omega2, yee), 1e-11);
  EXPECT_TRUE(modes.inertia.passed()) << modes.inertia.note;
  EXPECT_LE(modes.divergence.maxCoeff(), 1e-10);
}

TEST(MaxwellSystem, BothBoxSplitsRemoveCubeDiagonalsAndAreYeeAfterShuffling) {
  const int cells = 5;
  for (CubeSplit split : {CubeSplit::kuhn, CubeSplit::example42}) {
    SCOPED_TRACE(to_string(split));
    const Mesh box_mesh = box(cells, split);
    Scene scene(box_mesh);
    const MaxwellSystem system = maxwell_system(scene.geometry);
    EXPECT_GT(system.removed.size(), 0);    // cube diagonals
    EXPECT_GT(system.condensed.size(), 0);  // face diagonals
    // Axis edges off the wall: 3 · cells · (cells−1)².
    EXPECT_EQ(system.unknowns.size(), 3 * cells * (cells - 1) * (cells - 1));
    const std::vector<double> yee = yee_values(3, cells, 14);
    const CavityModes modes = cavity_modes(system, 14);
    EXPECT_LE(max_relative_difference(modes.omega2, yee), 1e-11);
    EXPECT_TRUE(modes.inertia.passed()) << modes.inertia.note;

    Scene other(shuffled(box_mesh, 7));
    const MaxwellSystem shuffled_system = maxwell_system(other.geometry);
    EXPECT_EQ(shuffled_system.unknowns.size(), system.unknowns.size());
    const CavityModes shuffled_modes = cavity_modes(shuffled_system, 14);
    EXPECT_LE(max_relative_difference(shuffled_modes.omega2, yee), 1e-11);
    EXPECT_TRUE(shuffled_modes.inertia.passed()) << shuffled_modes.inertia.note;
  }
}

TEST(MaxwellSystem, HollowCubeHasOneHarmonicField) {
  Scene scene(hollow_cube(6, 2, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  EXPECT_EQ(system.harmonic_dimension, 1);
  const CavityModes modes = cavity_modes(system, 6);
  ASSERT_EQ(modes.harmonic_omega2.size(), 1);
  EXPECT_LE(std::abs(modes.harmonic_omega2[0]), 1e-8 * modes.omega2[0]);
  EXPECT_TRUE(modes.inertia.passed()) << modes.inertia.note;
  EXPECT_EQ(modes.inertia.null_space, system.interior_vertices.size() + 1);
}

TEST(MaxwellSystem, GalerkinConvergesToTheExactCubeAtSecondOrder) {
  std::vector<double> errors;
  const std::vector<double> exact = yee_values(3, 40, 6, true);
  for (int cells : {3, 6}) {
    Scene scene(box(cells, CubeSplit::kuhn));
    MaxwellOptions options;
    options.star = InnerProduct::galerkin;
    const MaxwellSystem system = maxwell_system(scene.geometry, options);
    EXPECT_EQ(system.condensed.size(), 0);
    const CavityModes modes = cavity_modes(system, 6);
    EXPECT_TRUE(modes.inertia.passed()) << modes.inertia.note;
    errors.push_back(max_relative_difference(modes.omega2, exact));
  }
  const double order = std::log2(errors[0] / errors[1]);
  EXPECT_GT(order, 1.8) << errors[0] << " " << errors[1];
  EXPECT_LT(errors[1], 0.05);
}

TEST(MaxwellSystem, UniformPermittivityScalesTheSpectrum) {
  Scene scene(box(4, CubeSplit::kuhn));
  MaxwellOptions options;
  options.permittivity = Eigen::VectorXd::Constant(scene.complex.num_top_simplices(), 4.0);
  const CavityModes vacuum = cavity_modes(maxwell_system(scene.geometry), 5);
  const CavityModes filled = cavity_modes(maxwell_system(scene.geometry, options), 5);
  for (Eigen::Index i = 0; i < 5; ++i) EXPECT_NEAR(filled.omega2[i] * 4, vacuum.omega2[i], 1e-11 * vacuum.omega2[i]);
}

TEST(MaxwellSystem, InertiaCountsSignsExactly) {
  Eigen::VectorXd d(5);
  d << 3, -1, 2, -4, 5;
  SparseMatrix A(5, 5);
  for (int i = 0; i < 5; ++i) A.insert(i, i) = d[i];
  A.insert(0, 1) = 0.5;
  A.insert(1, 0) = 0.5;
  const Inertia inertia = symmetric_inertia(A);
  EXPECT_EQ(inertia.negative, 2);
  EXPECT_EQ(inertia.positive, 3);
}

TEST(MaxwellLeapfrog, StaggeredEnergyIsConservedAndTheNaiveOneOscillates) {
  Scene scene(box(4, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  const StabilityBound bound = stability_bound(system);
  EXPECT_EQ(bound.certificate, "inertia");
  // The certified bound is above the true λ_max and not far above it.
  const Eigen::VectorXd m = system.mass.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = Eigen::MatrixXd(m.asDiagonal() * system.stiffness * m.asDiagonal());
  const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().maxCoeff();
  EXPECT_GE(bound.upper_bound, lambda_max);
  EXPECT_LE(bound.upper_bound, lambda_max * (1 + 1e-6));
  EXPECT_GE(bound.gershgorin, lambda_max);

  MaxwellLeapfrog leapfrog(system, 0.9 * bound.dt_max());
  // An initial B = curl of a smooth potential: divergence-free E stays so.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(system.stiffness.rows());
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = uniform(generator);
  leapfrog.set_state(Eigen::VectorXd::Zero(a.size()), system.curl * a);
  const double start = leapfrog.step_with_energy();
  double drift = 0, naive_low = 1e300, naive_high = 0;
  for (int s = 0; s < 5000; ++s) {
    drift = std::max(drift, std::abs(leapfrog.step_with_energy() - start) / start);
    naive_low = std::min(naive_low, leapfrog.naive_energy());
    naive_high = std::max(naive_high, leapfrog.naive_energy());
  }
  EXPECT_LE(drift, 1e-11);
  EXPECT_GE((naive_high - naive_low) / start, 1e-3);
  EXPECT_LE(((system.gradient.transpose() * (system.mass * leapfrog.e())).norm()), 1e-9 * (system.mass * leapfrog.e()).norm());
}

TEST(MaxwellLeapfrog, AStepJustAboveTheBoundGrows) {
  Scene scene(box(3, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  const StabilityBound bound = stability_bound(system);
  auto growth = [&](double fraction) {
    MaxwellLeapfrog leapfrog(system, fraction * bound.dt_max());
    Eigen::VectorXd a(system.stiffness.rows());
    std::mt19937 generator(5);
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = uniform(generator);
    leapfrog.set_state(Eigen::VectorXd::Zero(a.size()), system.curl * a);
    const double start = leapfrog.naive_energy();
    leapfrog.step(2000);
    return leapfrog.naive_energy() / start;
  };
  EXPECT_LT(growth(0.99), 10);
  const double above = growth(1.02);
  EXPECT_FALSE(above < 1e6) << above;  // grows (possibly to inf)
}

TEST(MaxwellSystem, GalerkinStabilityBoundIsCertified) {
  Scene scene(box(3, CubeSplit::kuhn));
  MaxwellOptions options;
  options.star = InnerProduct::galerkin;
  const MaxwellSystem system = maxwell_system(scene.geometry, options);
  const StabilityBound bound = stability_bound(system);
  EXPECT_EQ(bound.certificate, "inertia");
  const double lambda_max = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(
                                Eigen::MatrixXd(system.stiffness), Eigen::MatrixXd(system.mass))
                                .eigenvalues()
                                .maxCoeff();
  EXPECT_GE(bound.upper_bound, lambda_max);
  EXPECT_LE(bound.upper_bound, lambda_max * (1 + 1e-6));
}

TEST(MaxwellSystem, StabilityBoundNamesTheEdgeThatSetsIt) {
  // The diagonal star: on the box the named edge is an unknown (not on the
  // wall). (A pulled vertex, below, makes Kuhn stars negative.)
  {
    Scene scene(box(4, CubeSplit::kuhn));
    const MaxwellSystem system = maxwell_system(scene.geometry);
    const StabilityBound bound = stability_bound(system);
    ASSERT_GE(bound.dominant_edge, 0);
    EXPECT_FALSE(scene.complex.on_boundary(1)[bound.dominant_edge]);
    EXPECT_GT(bound.dominant_share, 0);
  }
  // Whitney mass (any mesh): one interior vertex pulled 0.8 of the way
  // toward a neighbour; the short edge's vertex carries the fastest mode.
  for (const auto& [star, pull] : {std::pair{InnerProduct::galerkin, 0.8}}) {
    Mesh mesh = box(4, CubeSplit::kuhn);
    int moved = -1, neighbour = -1;
    const Eigen::RowVector3d centre(0.5, 0.5, 0.5), toward(0.75, 0.5, 0.5);
    for (Index v = 0; v < mesh.vertices.rows(); ++v) {
      if ((mesh.vertices.row(v) - centre).norm() < 1e-12) moved = static_cast<int>(v);
      if ((mesh.vertices.row(v) - toward).norm() < 1e-12) neighbour = static_cast<int>(v);
    }
    ASSERT_GE(moved, 0);
    ASSERT_GE(neighbour, 0);
    mesh.vertices.row(moved) = centre + pull * (toward - centre);
    Scene scene(mesh);
    ASSERT_GE(scene.complex.find_simplex({moved, neighbour}), 0);
    MaxwellOptions options;
    options.star = star;
    const StabilityBound bound = stability_bound(maxwell_system(scene.geometry, options));
    ASSERT_GE(bound.dominant_edge, 0);
    const auto edge = scene.complex.simplices(1).row(bound.dominant_edge);
    EXPECT_TRUE(edge(0) == moved || edge(1) == moved)
        << scene.complex.describe(1, bound.dominant_edge) << " (share " << bound.dominant_share
        << "), expected an edge of vertex " << moved << ", pull " << pull;
    EXPECT_GT(bound.dominant_share, 0);
    EXPECT_LE(bound.dominant_share, 1 + 1e-12);
  }
}

TEST(MaxwellSystem, Refusals) {
  {
    Scene closed(icosphere(1));
    try {
      maxwell_system(closed.geometry);
      FAIL() << "a closed surface was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no boundary"), std::string::npos) << e.what();
    }
  }
  Scene scene(box(3, CubeSplit::kuhn));
  MaxwellOptions options;
  options.permittivity = Eigen::VectorXd::Ones(scene.complex.num_top_simplices());
  options.permittivity[5] = -1;
  try {
    maxwell_system(scene.geometry, options);
    FAIL() << "a negative permittivity was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("permittivity"), std::string::npos) << e.what();
  }
  const MaxwellSystem system = maxwell_system(scene.geometry);
  try {
    cavity_modes(system, 10000);
    FAIL() << "too many modes were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nonzero modes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MaxwellLeapfrog(system, -1), InputError);
}

// What breaks with negative ⋆1 entries: the pencil (S, M) with an
// indefinite diagonal M has negative eigenvalues, i.e. imaginary
// frequencies, so the leapfrog would grow at any Δt; the Galerkin mass
// stays positive definite and the spectrum nonnegative.
TEST(MaxwellSystem, NegativeStarsGiveImaginaryFrequenciesAndGalerkinDoesNot) {
  Mesh mesh = box(3, CubeSplit::kuhn);
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const SimplicialComplex plain = mesh.complex();
  for (Index v = 0; v < plain.num_vertices(); ++v)
    if (!plain.on_boundary(0)[v])
      for (int c = 0; c < 3; ++c) mesh.vertices(plain.input_vertex()[v], c) += 0.3 / 3 / std::sqrt(3.0) * uniform(generator);
  Scene scene(mesh);
  // Automatic (the default) takes the diagonal stars on the plain box and
  // the Whitney masses here, where the stars are negative.
  EXPECT_GT(negative_cavity_stars(scene.geometry).count, 0);
  EXPECT_EQ(maxwell_system(scene.geometry).star, InnerProduct::galerkin);
  EXPECT_EQ(maxwell_system(Scene(box(3, CubeSplit::kuhn)).geometry).star, InnerProduct::diagonal);
  MaxwellOptions diagonal_star;
  diagonal_star.star = InnerProduct::diagonal;
  const MaxwellSystem diagonal = maxwell_system(scene.geometry, diagonal_star);
  ASSERT_GT(diagonal.negative_mass, 0);
  EXPECT_NE(diagonal.negative_mass_edge.find("⋆1 = -"), std::string::npos) << diagonal.negative_mass_edge;
  EXPECT_THROW(cavity_modes(diagonal, 3), InputError);
  EXPECT_THROW(MaxwellLeapfrog(diagonal, 0.01), InputError);
  // Dense: with S = LLᵀ (L = Q_r Λ_r^½ from S's eigendecomposition), the
  // nonzero eigenvalues of M⁻¹S are those of the symmetric LᵀM⁻¹L, so they
  // are real, and with M indefinite some are negative.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> stiffness{Eigen::MatrixXd(diagonal.stiffness)};
  const double top = stiffness.eigenvalues().maxCoeff();
  std::vector<Eigen::Index> range;
  for (Eigen::Index i = 0; i < stiffness.eigenvalues().size(); ++i)
    if (stiffness.eigenvalues()[i] > 1e-10 * top) range.push_back(i);
  Eigen::MatrixXd L(diagonal.stiffness.rows(), static_cast<Eigen::Index>(range.size()));
  for (std::size_t j = 0; j < range.size(); ++j)
    L.col(static_cast<Eigen::Index>(j)) = stiffness.eigenvectors().col(range[j]) * std::sqrt(stiffness.eigenvalues()[range[j]]);
  const Eigen::VectorXd inverse_mass = diagonal.mass.diagonal().cwiseInverse();
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L.transpose() * inverse_mass.asDiagonal() * L).eigenvalues();
  int negative = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) negative += lambda[i] < -1e-10 * lambda.cwiseAbs().maxCoeff();
  EXPECT_GT(negative, 0);
  MaxwellOptions options;
  options.star = InnerProduct::galerkin;
  const MaxwellSystem galerkin = maxwell_system(scene.geometry, options);
  const double lowest = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(galerkin.stiffness),
                                                                                Eigen::MatrixXd(galerkin.mass))
                            .eigenvalues()
                            .minCoeff();
  EXPECT_GE(lowest, -1e-9);
  std::printf("negative star1: %d of %d unknowns; negative eigenvalues of M^-1 S: %d of %d nonzero\n",
              static_cast<int>(diagonal.negative_mass), static_cast<int>(diagonal.unknowns.size()), negative,
              static_cast<int>(lambda.size()));
}

// A current source: the discrete Gauss law. Gᵀ M e changes only by the
// injected charge, Gᵀ M e^n = −Δt Σ Gᵀ j (the curl term is divergence-free,
// C G = 0), to roundoff.
TEST(MaxwellLeapfrog, ACurrentSourceChangesTheChargeByExactlyWhatItInjects) {
  Scene scene(box(3, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  const StabilityBound bound = stability_bound(system);
  MaxwellLeapfrog leapfrog(system, 0.5 * bound.dt_max());
  Eigen::VectorXd j = Eigen::VectorXd::Zero(system.stiffness.rows());
  j[j.size() / 2] = 1;
  Eigen::VectorXd injected = Eigen::VectorXd::Zero(system.gradient.cols());
  for (int s = 0; s < 400; ++s) {
    const double t = (s + 0.5) * leapfrog.dt();
    const double amplitude = std::exp(-std::pow((t - 3) / 0.8, 2));
    leapfrog.step(1);
    leapfrog.inject_current(amplitude * j);
    injected -= leapfrog.dt() * (system.gradient.transpose() * (amplitude * j));
  }
  const Eigen::VectorXd charge = system.gradient.transpose() * (system.mass * leapfrog.e());
  EXPECT_GT(injected.cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LE((charge - injected).cwiseAbs().maxCoeff(), 1e-12 * injected.cwiseAbs().maxCoeff());
  EXPECT_GT(leapfrog.naive_energy(), 0) << "the source radiated";
}

// Twelve modes of the cube end inside the 6π² sextet: the inertia shift
// still goes into a gap, after computing more eigenvalues.
TEST(MaxwellSystem, InertiaShiftGoesPastAMultipletCutByTheModeCount) {
  Scene scene(box(6, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  const CavityModes modes = cavity_modes(system, 12);
  EXPECT_TRUE(modes.inertia.passed()) << modes.inertia.note;
  EXPECT_GE(modes.inertia.computed_below, 17) << "past the six copies of 6π²";
  EXPECT_EQ(modes.omega2.size(), 12);
}

TEST(MaxwellLeapfrog, ThreadsGiveTheSameStepsBitForBit) {
  Scene scene(box(5, CubeSplit::kuhn));
  const MaxwellSystem system = maxwell_system(scene.geometry);
  const double dt = 0.5 * stability_bound(system).dt_max();
  Eigen::VectorXd a(system.stiffness.rows());
  std::mt19937 generator(9);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = uniform(generator);
  MaxwellLeapfrog one(system, dt), three(system, dt);
  three.set_threads(3);
  EXPECT_EQ(three.threads(), 3);
  for (MaxwellLeapfrog* l : {&one, &three}) {
    l->set_state(Eigen::VectorXd::Zero(a.size()), system.curl * a);
    l->step(50);
  }
  EXPECT_EQ((one.e() - three.e()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((one.b() - three.b()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(one.set_threads(0), InputError);
}
