// The Galerkin (Whitney-form mass matrix) star: M_k against an independent
// brute-force integration of the Whitney forms from positions, the P1
// mass and stiffness matrices, reproduction of constant forms, d W = W d,
// positive definiteness where the circumcentric star has bad signs, and
// the intrinsic (edge-length) metric.

#include <dec/de_rham.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/sharp.hpp>
#include <dec/whitney.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <gtest/gtest.h>

#include <Eigen/QR>

#include "test_support.hpp"

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace dec;

namespace {

double factorial(int n) { return n < 2 ? 1.0 : n * factorial(n - 1); }

// Each vertex moved by a uniform random vector in [−amount, amount]^N
// (absolute units).
Mesh perturbed(Mesh m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (Index v = 0; v < m.vertices.rows(); ++v)
    for (Index c = 0; c < m.vertices.cols(); ++c) m.vertices(v, c) += u(rng);
  m.source += " (perturbed)";
  return m;
}

// A complex with its geometry (the geometry refers to the complex).
struct Case {
  std::string name;
  std::unique_ptr<SimplicialComplex> complex;
  std::unique_ptr<Geometry> geometry;
  Case(std::string n, const Mesh& m)
      : name(std::move(n)), complex(new SimplicialComplex(m.complex())), geometry(new Geometry(*complex)) {}
  const SimplicialComplex& K() const { return *complex; }
  const Geometry& g() const { return *geometry; }
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.emplace_back("regular_plane(3)", regular_plane(3));
  c.emplace_back("kuhn_grid(2,3) perturbed", perturbed(kuhn_grid(2, 3), 0.06, 1));
  c.emplace_back("box(2,kuhn)", box(2, CubeSplit::kuhn));
  c.emplace_back("box(2,ex42) perturbed", perturbed(box(2, CubeSplit::example42), 0.06, 2));
  c.emplace_back("icosphere(1) perturbed", perturbed(icosphere(1), 0.05, 3));
  c.emplace_back("star_ball(3,2)", star_ball(3, 2));
  c.emplace_back("kuhn_grid(4,1) perturbed", perturbed(kuhn_grid(4, 1), 0.04, 4));
  return c;
}

// --- independent computations from positions --------------------------

// Gradients of the barycentric coordinates of top simplex t (rows, in its
// sorted vertex order), (n+1) × N: for i ≥ 1 the rows of the
// pseudo-inverse (EᵀE)⁻¹Eᵀ of the edge-vector matrix E = [v_i − v_0]
// (its inverse when N = n); ∇λ_0 = −Σ_{i≥1} ∇λ_i.
Eigen::MatrixXd gradients(const SimplicialComplex& K, Index t, double* volume = nullptr) {
  const int n = K.dimension();
  const IndexMatrixView s = K.simplices(n);
  const Eigen::MatrixXd& X = K.positions();
  Eigen::MatrixXd E(X.cols(), n);
  for (int i = 0; i < n; ++i) E.col(i) = (X.row(s(t, i + 1)) - X.row(s(t, 0))).transpose();
  const Eigen::MatrixXd EtE = E.transpose() * E;
  Eigen::MatrixXd grad(n + 1, X.cols());
  grad.bottomRows(n) = E.cols() == E.rows() ? Eigen::MatrixXd(E.inverse()) : Eigen::MatrixXd(EtE.inverse() * E.transpose());
  grad.row(0) = -grad.bottomRows(n).colwise().sum();
  if (volume) *volume = std::sqrt(EtE.determinant()) / factorial(n);
  return grad;
}

// Subsets of size k of {0..m−1}, lexicographic.
std::vector<std::vector<int>> subsets(int m, int k) {
  std::vector<std::vector<int>> out;
  std::vector<int> s(k);
  for (int i = 0; i < k; ++i) s[i] = i;
  if (k > m) return out;
  while (true) {
    out.push_back(s);
    int i = k - 1;
    while (i >= 0 && s[i] == m - k + i) --i;
    if (i < 0) break;
    ++s[i];
    for (int j = i + 1; j < k; ++j) s[j] = s[j - 1] + 1;
  }
  return out;
}

// Components, in the basis dx^I (I: k-subsets of {0..N−1}), of the wedge
// of the rows `rows` of `grad`: the k × k minors (Cauchy–Binet makes the
// Euclidean norm of this vector the Gram determinant; computed here
// without it).
Eigen::VectorXd wedge(const Eigen::MatrixXd& grad, const std::vector<int>& rows,
                      const std::vector<std::vector<int>>& I) {
  const int k = static_cast<int>(rows.size());
  Eigen::VectorXd w(I.size());
  for (std::size_t m = 0; m < I.size(); ++m) {
    Eigen::MatrixXd minor(k, k);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) minor(a, b) = grad(rows[a], I[m][b]);
    w[m] = k == 0 ? 1.0 : minor.determinant();
  }
  return w;
}

// Brute force ∫_K ⟨W_σ, W_τ⟩: the Whitney k-forms evaluated in components
// at the points of a degree-2 Grundmann–Möller rule (exact for the
// quadratic integrand), dense.
Eigen::MatrixXd brute_force_mass(const SimplicialComplex& K, int k) {
  const int n = K.dimension(), N = K.ambient_dimension();
  const auto I = subsets(N, k);
  const auto faces = subsets(n + 1, k + 1);
  const IndexMatrixView ids = K.top_simplex_faces(k);
  const SimplexQuadrature q = grundmann_moller(n, 2);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(K.num_simplices(k), K.num_simplices(k));
  for (Index t = 0; t < K.num_top_simplices(); ++t) {
    double vol = 0;
    const Eigen::MatrixXd grad = gradients(K, t, &vol);
    // W_a at each quadrature point: k! Σ_i (−1)^i λ_{a_i} dλ_{a∖a_i}.
    std::vector<std::vector<Eigen::VectorXd>> W(faces.size());
    for (std::size_t a = 0; a < faces.size(); ++a)
      for (Index p = 0; p < q.weights.size(); ++p) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(I.size());
        for (int i = 0; i <= k; ++i) {
          std::vector<int> rest;
          for (int j = 0; j <= k; ++j)
            if (j != i) rest.push_back(faces[a][j]);
          w += (i % 2 ? -1.0 : 1.0) * q.barycentric(p, faces[a][i]) * wedge(grad, rest, I);
        }
        W[a].push_back(factorial(k) * w);
      }
    // Σ weights = 1/n! = volume of the reference simplex.
    for (std::size_t a = 0; a < faces.size(); ++a)
      for (std::size_t b = 0; b < faces.size(); ++b) {
        double sum = 0;
        for (Index p = 0; p < q.weights.size(); ++p) sum += q.weights[p] * W[a][p].dot(W[b][p]);
        M(ids(t, a), ids(t, b)) += sum * factorial(n) * vol;
      }
  }
  return M;
}

// Σ_T |T| ⟨d W_σ, d W_τ⟩ with d W_σ = (k+1)! dλ_{σ_0} ∧ … ∧ dλ_{σ_k}
// (constant on T), from positions, dense. k = 0: the P1 stiffness.
Eigen::MatrixXd brute_force_stiffness(const SimplicialComplex& K, int k) {
  const int n = K.dimension(), N = K.ambient_dimension();
  const auto I = subsets(N, k + 1);
  const auto faces = subsets(n + 1, k + 1);
  const IndexMatrixView ids = K.top_simplex_faces(k);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(K.num_simplices(k), K.num_simplices(k));
  const double c = factorial(k + 1) * factorial(k + 1);
  for (Index t = 0; t < K.num_top_simplices(); ++t) {
    double vol = 0;
    const Eigen::MatrixXd grad = gradients(K, t, &vol);
    std::vector<Eigen::VectorXd> dW;
    for (const auto& f : faces) dW.push_back(wedge(grad, f, I));
    for (std::size_t a = 0; a < faces.size(); ++a)
      for (std::size_t b = 0; b < faces.size(); ++b) S(ids(t, a), ids(t, b)) += c * vol * dW[a].dot(dW[b]);
  }
  return S;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// ‖a − b‖_max ≤ tol · ‖b‖_max.
::testing::AssertionResult close(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return ::testing::AssertionFailure() << "shapes differ";
  const double err = max_abs(a - b), scale = max_abs(b);
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max error " << err << " vs scale " << scale << " (relative "
                                       << err / scale << " > " << tol << ")";
}

bool exactly_symmetric(const SparseMatrix& M) {
  const SparseMatrix Mt = M.transpose();
  if (Mt.nonZeros() != M.nonZeros()) return false;
  for (int c = 0; c < M.outerSize(); ++c) {
    SparseMatrix::InnerIterator a(M, c), b(Mt, c);
    for (; a && b; ++a, ++b)
      if (a.row() != b.row() || a.value() != b.value()) return false;
    if (a || b) return false;
  }
  return true;
}

double smallest_eigenvalue(const SparseMatrix& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(M), Eigen::EigenvaluesOnly};
  return es.eigenvalues()[0];
}

}  // namespace

// --- the matrix itself ----------------------------------------------------

TEST(Whitney, MatchesBruteForceIntegrationInEveryDegree) {
  for (const Case& c : cases()) {
    const int n = c.K().dimension();
    for (int k = 0; k <= n; ++k) {
      const SparseMatrix M = whitney_mass_matrix(c.g(), k);
      ASSERT_EQ(M.rows(), c.K().num_simplices(k));
      ASSERT_EQ(M.cols(), c.K().num_simplices(k));
      EXPECT_TRUE(exactly_symmetric(M)) << c.name << " k=" << k;
      EXPECT_TRUE(close(Eigen::MatrixXd(M), brute_force_mass(c.K(), k), 1e-12)) << c.name << " k=" << k;
    }
  }
}

TEST(Whitney, ZeroFormsGiveTheP1MassMatrix) {
  for (const Case& c : cases()) {
    const SimplicialComplex& K = c.K();
    const int n = K.dimension();
    const IndexMatrixView s = K.simplices(n);
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(K.num_vertices(), K.num_vertices());
    Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(K.num_vertices());
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      double vol = 0;
      gradients(K, t, &vol);
      for (int i = 0; i <= n; ++i) {
        row_sums[s(t, i)] += vol / (n + 1);
        for (int j = 0; j <= n; ++j) expected(s(t, i), s(t, j)) += vol * (1 + (i == j)) / ((n + 1.0) * (n + 2.0));
      }
    }
    const SparseMatrix M = whitney_mass_matrix(c.g(), 0);
    EXPECT_TRUE(close(Eigen::MatrixXd(M), expected, 1e-13)) << c.name;
    const Eigen::VectorXd sums = M * Eigen::VectorXd::Ones(M.cols());
    EXPECT_LE((sums - row_sums).cwiseAbs().maxCoeff(), 1e-13 * row_sums.maxCoeff()) << c.name;
    // Σ_ij M_ij = |K|.
    EXPECT_NEAR(sums.sum(), c.g().volume(n).sum(), 1e-13 * c.g().volume(n).sum()) << c.name;
  }
}

TEST(Whitney, TopFormsGiveTheInverseVolumes) {
  for (const Case& c : cases()) {
    const int n = c.K().dimension();
    const SparseMatrix M = whitney_mass_matrix(c.g(), n);
    ASSERT_EQ(M.nonZeros(), c.K().num_top_simplices()) << c.name;  // diagonal
    for (Index t = 0; t < c.K().num_top_simplices(); ++t) {
      double vol = 0;
      gradients(c.K(), t, &vol);
      EXPECT_NEAR(M.coeff(t, t) * vol, 1.0, 1e-12) << c.name << " simplex " << t;
    }
  }
}

TEST(Whitney, SparsityIsTheTopSimplexAdjacency) {
  // σ ≠ τ couple iff they lie in a common top simplex.
  const Case c("box(2,kuhn)", box(2, CubeSplit::kuhn));
  for (int k = 0; k <= 3; ++k) {
    const IndexMatrixView f = c.K().top_simplex_faces(k);
    Eigen::MatrixXi share = Eigen::MatrixXi::Zero(c.K().num_simplices(k), c.K().num_simplices(k));
    for (Index t = 0; t < f.rows(); ++t)
      for (Index a = 0; a < f.cols(); ++a)
        for (Index b = 0; b < f.cols(); ++b) share(f(t, a), f(t, b)) = 1;
    const SparseMatrix M = whitney_mass_matrix(c.g(), k);
    EXPECT_EQ(M.nonZeros(), share.sum()) << "k=" << k;
  }
}

TEST(Whitney, ReferenceOrientationNotInputOrder) {
  // Reversing the vertex order of every input row flips input
  // orientations, not the reference ones: the same matrices.
  Mesh m = perturbed(box(1, CubeSplit::example42), 0.05, 7);
  Mesh r = m;
  r.simplices = m.simplices.rowwise().reverse().eval();
  const Case a("box", m), b("box reversed", r);
  for (int k = 0; k <= 3; ++k)
    EXPECT_EQ(Eigen::MatrixXd(whitney_mass_matrix(a.g(), k)), Eigen::MatrixXd(whitney_mass_matrix(b.g(), k)))
        << "k=" << k;
}

TEST(Whitney, DegreeOutOfRange) {
  const Case c("plane", regular_plane(1));
  test::expect_input_error([&] { whitney_mass_matrix(c.g(), 3); }, {"whitney_mass_matrix", "degree 3"});
  test::expect_input_error([&] { whitney_mass_matrix(c.g(), -1); }, {"whitney_mass_matrix", "degree -1"});
}

// --- P1 stiffness and d W = W d --------------------------------------------

TEST(Whitney, CoboundaryOfZeroFormsGivesTheP1Stiffness) {
  std::vector<Case> all = cases();
  all.emplace_back("regular_plane(4,right) perturbed", perturbed(regular_plane(4, PlaneLattice::right), 0.08, 11));
  all.emplace_back("icosphere(2)", icosphere(2));
  all.emplace_back("box(3,kuhn) perturbed", perturbed(box(3, CubeSplit::kuhn), 0.05, 12));
  for (const Case& c : all) {
    const Eigen::MatrixXd P1 = brute_force_stiffness(c.K(), 0);
    const SparseMatrix d0(c.K().coboundary(0));
    const SparseMatrix M1 = whitney_mass_matrix(c.g(), 1);
    const SparseMatrix L = SparseMatrix(d0.transpose()) * M1 * d0;
    EXPECT_TRUE(close(Eigen::MatrixXd(L), P1, 1e-12)) << c.name;
    const SparseMatrix S = p1_stiffness(c.g());
    EXPECT_TRUE(exactly_symmetric(S)) << c.name;
    EXPECT_TRUE(close(Eigen::MatrixXd(S), P1, 1e-12)) << c.name;
    // Constants are in the kernel.
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(S.cols());
    EXPECT_LE((S * ones).cwiseAbs().maxCoeff(), 1e-12 * max_abs(P1)) << c.name;
  }
}

TEST(Whitney, CoboundaryCommutesInEveryDegree) {
  // d W_σ = W(d σ): d_kᵀ M_{k+1} d_k = ∫ ⟨d W_σ, d W_τ⟩, with
  // d W_σ = (k+1)! dλ_{σ_0} ∧ … ∧ dλ_{σ_k} from positions.
  for (const Case& c : cases()) {
    const int n = c.K().dimension();
    for (int k = 0; k < n; ++k) {
      const SparseMatrix d(c.K().coboundary(k));
      const SparseMatrix L = SparseMatrix(d.transpose()) * whitney_mass_matrix(c.g(), k + 1) * d;
      EXPECT_TRUE(close(Eigen::MatrixXd(L), brute_force_stiffness(c.K(), k), 1e-12)) << c.name << " k=" << k;
    }
  }
}

// --- reproduction of constant forms -----------------------------------------

TEST(Whitney, ReproducesConstantForms) {
  // On a flat mesh (n = N), W R ω = ω for constant ω, so
  // R(ω)ᵀ M_k R(ω) = |ω|² |K| (|ω|² = Σ_I ω_I², dx^I orthonormal).
  std::vector<Case> flat;
  flat.emplace_back("regular_plane(3) perturbed", perturbed(regular_plane(3), 0.04, 21));
  flat.emplace_back("box(2,ex42) perturbed", perturbed(box(2), 0.05, 22));
  flat.emplace_back("box(2,kuhn)", box(2, CubeSplit::kuhn));
  flat.emplace_back("star_ball(3,2)", star_ball(3, 2));
  flat.emplace_back("kuhn_grid(4,1) perturbed", perturbed(kuhn_grid(4, 1), 0.04, 23));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Case& c : flat) {
    const int n = c.K().dimension();
    const double area = c.g().volume(n).sum();
    for (int k = 1; k <= n; ++k) {
      Eigen::VectorXd omega(form_components(n, k));
      for (Index i = 0; i < omega.size(); ++i) omega[i] = u(rng);
      const Cochain R = de_rham(c.K(), k, [&](const double*, double* w) {
        for (Index i = 0; i < omega.size(); ++i) w[i] = omega[i];
      });
      const double norm2 = R.values().dot(whitney_mass_matrix(c.g(), k) * R.values());
      EXPECT_NEAR(norm2, omega.squaredNorm() * area, 1e-12 * omega.squaredNorm() * area) << c.name << " k=" << k;
    }
  }
}

TEST(Whitney, ReproducesConstantTangentFormsOnATiltedPlane) {
  // A flat triangulated patch rotated into R^3: R(a·dx) sees only the
  // tangential part of a, and R(ω)ᵀ M_1 R(ω) = |P a|² |K|.
  Mesh m = perturbed(regular_plane(3), 0.04, 31);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::MatrixXd X(m.vertices.rows(), 3);
  for (Index v = 0; v < X.rows(); ++v)
    X.row(v) = (Q * Eigen::Vector3d(m.vertices(v, 0), m.vertices(v, 1), 0)).transpose() + Eigen::RowVector3d(1, -2, 0.5);
  m.vertices = X;
  const Case c("tilted plane", m);
  const Eigen::Vector3d a(0.3, -1.1, 0.8);
  const Cochain R = de_rham(c.K(), 1, [&](const Eigen::VectorXd&) { return Eigen::VectorXd(a); });
  const double tangential = std::pow(a.dot(Q.col(0)), 2) + std::pow(a.dot(Q.col(1)), 2);
  const double area = c.g().volume(2).sum();
  EXPECT_NEAR(R.values().dot(whitney_mass_matrix(c.g(), 1) * R.values()), tangential * area, 1e-12 * area);
}

TEST(Whitney, LinearFormsWithConstantDerivative) {
  // ω = ½ (b × x) · dx has dω = curl-form of b, constant, |dω|² = |b|²;
  // R(dω) = d R(ω) (Stokes), and W reproduces the constant 2-form:
  // (d R ω)ᵀ M_2 (d R ω) = |b|² |K|. In 2D the same with ½(−y dx + x dy).
  {
    const Case c("box(2,ex42) perturbed", perturbed(box(2), 0.05, 41));
    const Eigen::Vector3d b(0.4, -0.9, 1.3);
    const Cochain R = de_rham(c.K(), 1, [&](const Eigen::VectorXd& x) {
      return Eigen::VectorXd(0.5 * b.cross(Eigen::Vector3d(x[0], x[1], x[2])));
    });
    const Cochain dR = exterior_derivative(c.K(), R);
    const double vol = c.g().volume(3).sum();
    EXPECT_NEAR(dR.values().dot(whitney_mass_matrix(c.g(), 2) * dR.values()), b.squaredNorm() * vol,
                1e-12 * b.squaredNorm() * vol);
  }
  {
    const Case c("regular_plane(3) perturbed", perturbed(regular_plane(3), 0.04, 42));
    const Cochain R = de_rham(c.K(), 1, [](const Eigen::VectorXd& x) { return Eigen::VectorXd(Eigen::Vector2d(-x[1], x[0]) / 2); });
    const Cochain dR = exterior_derivative(c.K(), R);
    const double area = c.g().volume(2).sum();
    EXPECT_NEAR(dR.values().dot(whitney_mass_matrix(c.g(), 2) * dR.values()), area, 1e-12 * area);
  }
}

// --- positive definite where the circumcentric star is not ----------------------

TEST(Whitney, PositiveDefiniteWhereTheCircumcentricStarHasNegativeEntries) {
  std::vector<Case> bad;
  bad.emplace_back("regular_plane(5,right) perturbed", perturbed(regular_plane(5, PlaneLattice::right), 0.06, 51));
  bad.emplace_back("box(3,ex42) perturbed", perturbed(box(3), 0.06, 52));
  bad.emplace_back("icosphere(2) perturbed", perturbed(icosphere(2), 0.09, 53));
  for (const Case& c : bad) {
    const int n = c.K().dimension();
    ASSERT_GT(c.g().star_report(n - 1).negative, 0) << c.name << ": the diagonal star should be bad here";
    EXPECT_FALSE(c.g().delaunay()) << c.name;
    for (int k = 0; k <= n; ++k) {
      const SparseMatrix M = whitney_mass_matrix(c.g(), k);
      const Eigen::SimplicialLLT<SparseMatrix> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success) << c.name << " k=" << k;
      const double lo = smallest_eigenvalue(M);
      EXPECT_GT(lo, 1e-8 * max_abs(Eigen::MatrixXd(M))) << c.name << " k=" << k;
    }
    // d_0ᵀ M_1 d_0 stays positive semidefinite with only the constants in
    // its kernel (connected mesh).
    const SparseMatrix d0(c.K().coboundary(0));
    const Eigen::MatrixXd L = Eigen::MatrixXd(SparseMatrix(d0.transpose()) * whitney_mass_matrix(c.g(), 1) * d0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L, Eigen::EigenvaluesOnly);
    EXPECT_GT(es.eigenvalues()[0], -1e-12 * max_abs(L)) << c.name;
    EXPECT_GT(es.eigenvalues()[1], 1e-8 * max_abs(L)) << c.name;
  }
}

// --- intrinsic metric ------------------------------------------------------------

TEST(Whitney, IntrinsicGeometryGivesTheSameMatrices) {
  for (const Case& c : cases()) {
    const SimplicialComplex& K = c.K();
    const IndexMatrixView e = K.simplices(1);
    Eigen::VectorXd lengths(e.rows());
    for (Index i = 0; i < e.rows(); ++i) lengths[i] = (K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm();
    // A purely combinatorial complex with the same top simplices.
    const SimplicialComplex abstract(Eigen::MatrixXi(K.simplices(K.dimension())), K.num_vertices());
    ASSERT_EQ(Eigen::MatrixXi(abstract.simplices(1)), Eigen::MatrixXi(e));
    const Geometry intrinsic(abstract, lengths);
    for (int k = 0; k <= K.dimension(); ++k) {
      const SparseMatrix Mi = whitney_mass_matrix(intrinsic, k);
      EXPECT_TRUE(exactly_symmetric(Mi)) << c.name << " k=" << k;
      EXPECT_TRUE(close(Eigen::MatrixXd(Mi), Eigen::MatrixXd(whitney_mass_matrix(c.g(), k)), 1e-10))
          << c.name << " k=" << k;
    }
    EXPECT_TRUE(close(Eigen::MatrixXd(p1_stiffness(intrinsic)), Eigen::MatrixXd(p1_stiffness(c.g())), 1e-10)) << c.name;
  }
}

TEST(Whitney, WeightedMassMatrixScalesEachTopSimplex) {
  const Mesh mesh = box(2, CubeSplit::kuhn);
  const SimplicialComplex K = mesh.complex();
  const Geometry G(K);
  const Index T = K.num_top_simplices();
  Eigen::VectorXd w(T);
  for (Index t = 0; t < T; ++t) w[t] = 1.0 + t % 5;
  for (int k = 0; k <= 3; ++k) {
    const SparseMatrix plain = whitney_mass_matrix(G, k);
    EXPECT_LE((SparseMatrix(whitney_mass_matrix(G, k, Eigen::VectorXd::Ones(T)) - plain)).norm(), 1e-14 * plain.norm());
    const SparseMatrix weighted = whitney_mass_matrix(G, k, w);
    EXPECT_EQ((SparseMatrix(weighted) - SparseMatrix(weighted.transpose())).norm(), 0.0) << "exactly symmetric, k = " << k;
    // Constant 0-form 1: 1ᵀ M_0^w 1 = ∫ w = Σ_t w_t |t|.
    if (k == 0)
      EXPECT_NEAR(Eigen::VectorXd::Ones(K.num_vertices()).dot(weighted * Eigen::VectorXd::Ones(K.num_vertices())),
                  w.dot(G.volume(3)), 1e-13);
  }
  w[0] = -1;
  EXPECT_THROW(whitney_mass_matrix(G, 1, w), InputError);
  EXPECT_THROW(whitney_mass_matrix(G, 1, Eigen::VectorXd::Ones(3)), InputError);
}

namespace dec {
namespace {

// The de Rham map of the constant 1-form X·dx: α_e = X·(x_b − x_a).
Eigen::VectorXd constant_one_form(const SimplicialComplex& K, const Eigen::RowVectorXd& X) {
  const auto edges = K.simplices(1);
  Eigen::VectorXd alpha(edges.rows());
  for (Index e = 0; e < edges.rows(); ++e) alpha[e] = X.dot(K.positions().row(edges(e, 1)) - K.positions().row(edges(e, 0)));
  return alpha;
}

TEST(WhitneySharp, ReproducesConstantFieldsAndTheirTangentialPartOnSurfaces) {
  // Flat: a Kuhn box in R^3 and a 4D Kuhn grid give X itself.
  for (const Mesh& m : {kuhn_grid(3, 3), kuhn_grid(4, 2), kuhn_grid(2, 4)}) {
    const SimplicialComplex K = m.complex();
    const Index N = K.ambient_dimension();
    Eigen::RowVectorXd X(N);
    for (Index c = 0; c < N; ++c) X[c] = 0.5 + c - 0.3 * c * c;
    const Eigen::MatrixXd sharp = whitney_sharp(K, constant_one_form(K, X));
    ASSERT_EQ(sharp.rows(), K.num_top_simplices());
    EXPECT_LT((sharp.rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << "n = " << K.dimension();
  }
  // On a sphere: the tangential part of X in each triangle's plane.
  const SimplicialComplex S = icosphere(2).complex();
  const Eigen::RowVector3d X(1.0, -2.0, 0.5);
  const Eigen::MatrixXd sharp = whitney_sharp(S, constant_one_form(S, X));
  const auto tri = S.simplices(2);
  double worst = 0;
  for (Index t = 0; t < tri.rows(); ++t) {
    const Eigen::RowVector3d a = S.positions().row(tri(t, 0)), b = S.positions().row(tri(t, 1)),
                             c = S.positions().row(tri(t, 2));
    const Eigen::RowVector3d normal = (b - a).cross(c - a).normalized();
    const Eigen::RowVector3d tangential = X - X.dot(normal) * normal;
    worst = std::max(worst, (sharp.row(t) - tangential).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(WhitneySharp, BadInputIsRefused) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex();
  dec::test::expect_input_error([&] { whitney_sharp(K, Eigen::VectorXd::Zero(3)); }, {"whitney_sharp", "3 values"});
  const SimplicialComplex abstract(K.simplices(2), K.num_vertices());
  dec::test::expect_input_error([&] { whitney_sharp(abstract, Eigen::VectorXd::Zero(abstract.num_simplices(1))); },
                                {"whitney_sharp", "no positions"});
}

// On any cochain (not the de Rham image of a field) the ♯ of a simplex with
// every edge known is the minimum-norm least-squares fit of its edges:
// checked against a per-simplex complete orthogonal decomposition, flat
// (n = 2, 3, jittered) and on a sphere (the tangential fit), where the
// library takes Whitney's closed form.
TEST(LeastSquaresSharp, IsTheMinimumNormFitOfAnyCochain) {
  for (const Mesh& m : {dec::test::jittered(kuhn_grid(3, 3), 1.0 / 3, 4), dec::test::jittered(kuhn_grid(2, 4), 0.25, 5),
                        icosphere(2)}) {
    const SimplicialComplex K = m.complex();
    const Eigen::VectorXd alpha = dec::test::random_cochain(K, 1, 9);
    const Eigen::MatrixXd sharp = least_squares_sharp(K, alpha);
    const IndexMatrixView faces = K.top_simplex_faces(1), edges = K.simplices(1);
    double worst = 0;
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      Eigen::MatrixXd A(faces.cols(), K.ambient_dimension());
      Eigen::VectorXd b(faces.cols());
      for (Index j = 0; j < faces.cols(); ++j) {
        A.row(j) = K.positions().row(edges(faces(t, j), 1)) - K.positions().row(edges(faces(t, j), 0));
        b[j] = alpha[faces(t, j)];
      }
      const Eigen::VectorXd fit = A.completeOrthogonalDecomposition().solve(b);
      worst = std::max(worst, (sharp.row(t).transpose() - fit).cwiseAbs().maxCoeff() / fit.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-11) << "n = " << K.dimension();
  }
}

// The least-squares ♯ is exact for constant fields, with or without some
// edges left out, and agrees with the Whitney ♯ on a full cochain (flat and
// on a sphere, where both give the tangential part).
TEST(LeastSquaresSharp, ReproducesConstantFieldsWithEdgesLeftOutAndAgreesWithWhitney) {
  for (const Mesh& m : {kuhn_grid(3, 3), kuhn_grid(4, 2), kuhn_grid(2, 4), icosphere(2)}) {
    const SimplicialComplex K = m.complex();
    const Index N = K.ambient_dimension();
    Eigen::RowVectorXd X(N);
    for (Index c = 0; c < N; ++c) X[c] = 0.5 + c - 0.3 * c * c;
    const Eigen::VectorXd alpha = constant_one_form(K, X);
    const Eigen::MatrixXd full = least_squares_sharp(K, alpha);
    EXPECT_LT((full - whitney_sharp(K, alpha)).cwiseAbs().maxCoeff(), 1e-12) << "n = " << K.dimension();
    if (K.dimension() == N) EXPECT_LT((full.rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << "n = " << K.dimension();
    // Every third edge unknown (and its value spoiled): the fit does not see it.
    std::vector<int> out;
    Eigen::VectorXd spoiled = alpha;
    for (Index e = 0; e < K.num_simplices(1); e += 3) out.push_back(static_cast<int>(e)), spoiled[e] = 1e6;
    const Eigen::MatrixXd partial =
        least_squares_sharp(K, spoiled, Eigen::Map<const Eigen::VectorXi>(out.data(), static_cast<Index>(out.size())));
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      Index known = 0;
      for (Index j = 0; j < K.top_simplex_faces(1).cols(); ++j) known += K.top_simplex_faces(1)(t, j) % 3 != 0;
      // With n known edges that span the simplex the fit is exact; the
      // code's rule (fewer than n known: zero) is checked where it applies.
      if (known < K.dimension()) EXPECT_EQ(partial.row(t).norm(), 0) << t;
    }
  }
  const SimplicialComplex K = kuhn_grid(3, 2).complex();
  const Eigen::RowVector3d X(1, 2, 3);
  std::vector<int> out;
  Eigen::VectorXd spoiled = constant_one_form(K, X);
  // Leave out one edge of each tetrahedron: 5 of 6 still determine X.
  for (Index t = 0; t < K.num_top_simplices(); ++t) out.push_back(static_cast<int>(K.top_simplex_faces(1)(t, 0)));
  for (int e : out) spoiled[e] = -7;
  const Eigen::MatrixXd partial =
      least_squares_sharp(K, spoiled, Eigen::Map<const Eigen::VectorXi>(out.data(), static_cast<Index>(out.size())));
  EXPECT_LT((partial.rowwise() - X).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((least_squares_sharp(K, spoiled).rowwise() - X).cwiseAbs().maxCoeff(), 1);  // the spoiled values count without
  // Several cochains at once: each column as on its own.
  Eigen::MatrixXd columns(spoiled.size(), 2);
  columns << constant_one_form(K, X), spoiled;
  const std::vector<Eigen::MatrixXd> each = least_squares_sharp_columns(K, columns);
  ASSERT_EQ(each.size(), 2u);
  EXPECT_LT((each[0].rowwise() - X).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((each[1] - least_squares_sharp(K, spoiled)).cwiseAbs().maxCoeff(), 1e-12);
  dec::test::expect_input_error([&] { least_squares_sharp(K, Eigen::VectorXd::Zero(3)); }, {"least_squares_sharp", "3 values"});
  dec::test::expect_input_error([&] { least_squares_sharp(K, spoiled, Eigen::VectorXi::Constant(1, -1)); },
                                {"left-out edge -1"});
}

}  // namespace
}  // namespace dec

// The element matrices sum to the assembled mass matrix, entry by entry
// (the same kernel, summed over the top simplices in the same order), each
// symmetric positive definite; bad arguments are refused by name.
TEST(WhitneyMass, ElementMatricesSumToTheMassMatrix) {
  for (const Mesh& m : {perturbed(box(2), 0.05, 3), perturbed(kuhn_grid(2, 3), 0.05, 4)}) {
    const SimplicialComplex K = m.complex();
    const Geometry G(K);
    for (int k = 0; k <= K.dimension(); ++k) {
      const IndexMatrixView faces = K.top_simplex_faces(k);
      std::vector<Eigen::Triplet<double>> entries;
      for (Index t = 0; t < K.num_top_simplices(); ++t) {
        const Eigen::MatrixXd local = whitney_mass_element(G, k, t);
        ASSERT_EQ(local.rows(), faces.cols());
        EXPECT_EQ(local, local.transpose());
        EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(local).info(), Eigen::Success) << m.source << ", t = " << t;
        for (Index a = 0; a < local.rows(); ++a)
          for (Index b = 0; b < local.cols(); ++b) entries.emplace_back(faces(t, a), faces(t, b), local(a, b));
      }
      SparseMatrix sum(K.num_simplices(k), K.num_simplices(k));
      sum.setFromTriplets(entries.begin(), entries.end());
      EXPECT_EQ((Eigen::MatrixXd(sum) - Eigen::MatrixXd(whitney_mass_matrix(G, k))).cwiseAbs().maxCoeff(), 0.0)
          << m.source << ", k = " << k;
    }
  }
  const SimplicialComplex K = box(1).complex();
  const Geometry G(K);
  test::expect_input_error([&] { whitney_mass_element(G, 4, 0); }, {"whitney_mass_element", "degree 4"});
  test::expect_input_error([&] { whitney_mass_element(G, 1, 99); }, {"whitney_mass_element", "top simplex 99"});
}
