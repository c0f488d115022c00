// The de Rham map: quadrature exactness, orientation, and commutation
// d R(ω) = R(dω) for polynomial forms of every degree on perturbed meshes.

#include <dec/de_rham.hpp>
#include <dec/generators.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <map>

using namespace dec;

namespace {

double factorial(int n) { return n < 2 ? 1.0 : n * factorial(n - 1); }

// A polynomial in N variables: exponent vector → coefficient.
using Polynomial = std::map<std::vector<int>, double>;

double evaluate(const Polynomial& p, const double* x) {
  double sum = 0;
  for (const auto& [e, c] : p) {
    double term = c;
    for (std::size_t i = 0; i < e.size(); ++i) term *= std::pow(x[i], e[i]);
    sum += term;
  }
  return sum;
}

Polynomial derivative(const Polynomial& p, int j) {
  Polynomial d;
  for (const auto& [e, c] : p)
    if (e[j] > 0) {
      auto f = e;
      --f[j];
      d[f] += c * e[j];
    }
  return d;
}

Polynomial random_polynomial(int N, int degree, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, N - 1);
  Polynomial p;
  for (int term = 0; term < 6; ++term) {
    std::vector<int> e(N, 0);
    const int total = term % (degree + 1);
    for (int i = 0; i < total; ++i) ++e[pick(rng)];
    p[e] += u(rng);
  }
  return p;
}

// A polynomial k-form: one polynomial per multi-index I (lexicographic).
struct PolynomialForm {
  int N, k;
  std::vector<std::vector<int>> indices;
  std::vector<Polynomial> components;
};

std::vector<std::vector<int>> multi_indices(int N, int k) {
  std::vector<std::vector<int>> out;
  for (int mask = 0; mask < (1 << N); ++mask) {
    if (__builtin_popcount(mask) != k) continue;
    std::vector<int> I;
    for (int i = 0; i < N; ++i)
      if (mask >> i & 1) I.push_back(i);
    out.push_back(I);
  }
  std::sort(out.begin(), out.end());
  return out;
}

PolynomialForm random_form(int N, int k, int degree, std::mt19937& rng) {
  PolynomialForm w{N, k, multi_indices(N, k), {}};
  for (std::size_t m = 0; m < w.indices.size(); ++m) w.components.push_back(random_polynomial(N, degree, rng));
  return w;
}

// dω = Σ_I Σ_j ∂_j ω_I dx^j ∧ dx^I, and dx^j ∧ dx^I = (−1)^{#{i ∈ I: i < j}} dx^{I ∪ j}.
PolynomialForm exterior_derivative(const PolynomialForm& w) {
  PolynomialForm d{w.N, w.k + 1, multi_indices(w.N, w.k + 1), {}};
  d.components.resize(d.indices.size());
  for (std::size_t m = 0; m < w.indices.size(); ++m)
    for (int j = 0; j < w.N; ++j) {
      const auto& I = w.indices[m];
      if (std::find(I.begin(), I.end(), j) != I.end()) continue;
      std::vector<int> J = I;
      J.push_back(j);
      std::sort(J.begin(), J.end());
      const int before = static_cast<int>(std::count_if(I.begin(), I.end(), [&](int i) { return i < j; }));
      const double sign = before % 2 ? -1.0 : 1.0;
      const std::size_t at = std::find(d.indices.begin(), d.indices.end(), J) - d.indices.begin();
      for (const auto& [e, c] : derivative(w.components[m], j)) d.components[at][e] += sign * c;
    }
  return d;
}

FormField field(const PolynomialForm& w) {
  return [w](const double* x, double* out) {
    for (std::size_t m = 0; m < w.components.size(); ++m) out[m] = evaluate(w.components[m], x);
  };
}

// A mesh with every vertex moved randomly by up to 20% of the cell size.
SimplicialComplex perturbed(Mesh m, double cell, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.2 * cell, 0.2 * cell);
  for (Index v = 0; v < m.vertices.rows(); ++v)
    for (Index a = 0; a < m.vertices.cols(); ++a) m.vertices(v, a) += u(rng);
  return m.complex();
}

}  // namespace

TEST(DeRham, GrundmannMollerIntegratesMonomialsExactly) {
  // ∫_{T_n} λ^α = α! n! / (|α| + n)! · |T_n|, with |T_n| = 1/n!.
  for (int n = 0; n <= 4; ++n)
    for (int degree = 0; degree <= 7; ++degree) {
      const SimplexQuadrature q = grundmann_moller(n, degree);
      EXPECT_NEAR(q.weights.sum(), 1.0 / factorial(n), 1e-14) << "n=" << n;
      std::mt19937 rng(n * 10 + degree);
      std::uniform_int_distribution<int> pick(0, n);
      for (int trial = 0; trial < 5; ++trial) {
        std::vector<int> alpha(n + 1, 0);
        for (int i = 0; i < degree; ++i) ++alpha[pick(rng)];
        double exact = 1.0 / factorial(degree + n);
        for (int a : alpha) exact *= factorial(a);
        double sum = 0;
        for (Index p = 0; p < q.weights.size(); ++p) {
          double f = 1;
          for (int j = 0; j <= n; ++j) f *= std::pow(q.barycentric(p, j), alpha[j]);
          sum += q.weights[p] * f;
        }
        EXPECT_NEAR(sum, exact, 1e-13 * exact * 100) << "n=" << n << " degree=" << degree;
      }
    }
}

TEST(DeRham, CommutesWithTheExteriorDerivativeInEveryDegree) {
  std::mt19937 rng(17);
  struct Case {
    Mesh mesh;
    double cell;
  };
  for (Case c : {Case{kuhn_grid(2, 3), 1.0 / 3}, Case{box(2, CubeSplit::example42), 0.5},
                 Case{box(2, CubeSplit::kuhn), 0.5}, Case{kuhn_grid(4, 1), 1.0}}) {
    const SimplicialComplex K = perturbed(c.mesh, c.cell, rng);
    const int N = K.ambient_dimension();
    for (int k = 0; k < K.dimension(); ++k)
      for (int degree = 0; degree <= 3; ++degree) {
        const PolynomialForm w = random_form(N, k, degree, rng);
        const Cochain lhs = dec::exterior_derivative(K, de_rham(K, k, field(w), degree));
        const Cochain rhs = de_rham(K, k + 1, field(exterior_derivative(w)), degree);
        const double scale = std::max(1.0, rhs.values().cwiseAbs().maxCoeff());
        EXPECT_LT((lhs.values() - rhs.values()).cwiseAbs().maxCoeff(), 1e-12 * scale)
            << c.mesh.source << " k=" << k << " degree=" << degree;
      }
  }
}

TEST(DeRham, IntegratesInTheReferenceOrientation) {
  // ∫ dx over the edge [0, 1] from (0,0) to (2,0) is +2; reversing the input
  // order does not change it (simplices are sorted).
  PositionMatrix V(3, 2);
  V << 0, 0, 2, 0, 0, 3;
  Eigen::MatrixXi T(1, 3);
  T << 2, 1, 0;  // negatively ordered input
  const SimplicialComplex K(T, V);
  const Cochain a = de_rham(K, 1, [](const Eigen::VectorXd&) { return Eigen::Vector2d(1, 0); });
  EXPECT_DOUBLE_EQ(a[K.find_simplex({0, 1})], 2.0);
  EXPECT_DOUBLE_EQ(a[K.find_simplex({0, 2})], 0.0);
  // ∫ dx∧dy over [v0, v1, v2] (counter-clockwise) is its area, 3.
  const Cochain area = de_rham(K, 2, [](const Eigen::VectorXd&) { return Eigen::VectorXd::Ones(1); });
  EXPECT_DOUBLE_EQ(area[0], 3.0);
}

TEST(DeRham, BadRequestsAreRefused) {
  const SimplicialComplex K = box(1).complex();
  test::expect_input_error([&] { de_rham(K, 4, [](const double*, double*) {}); }, {"degree 4"});
  test::expect_input_error([&] { de_rham(K, 1, [](const Eigen::VectorXd&) { return Eigen::VectorXd(2); }); },
                           {"2 components", "has 3"});
  const SimplicialComplex C(box(1).simplices);
  test::expect_input_error([&] { de_rham(C, 0, [](const double*, double*) {}); }, {"no vertex positions"});
}

TEST(DeRham, ZeroFormsAreExactPointValues) {
  PositionMatrix V(2, 1);
  V << 0.1, 0.7;
  Eigen::MatrixXi T(1, 2);
  T << 0, 1;
  const SimplicialComplex K(T, V);
  const Cochain f = de_rham(K, 0, [](const double* x, double* out) { out[0] = x[0]; });
  EXPECT_EQ(f[0], 0.1);
  EXPECT_EQ(f[1], 0.7);
}
