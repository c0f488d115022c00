// Circumcentric duals and Hodge stars: closed forms, an independent flag
// computation, cotan Laplacian, adjointness of δ, invariances, zero and
// negative entries, and what a topology-only job leaves out.

#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/homotopy.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <type_traits>

#include "test_support.hpp"

#include <cmath>
#include <functional>
#include <numeric>
#include <random>

using namespace dec;

namespace {

double factorial(int n) { return n < 2 ? 1.0 : n * factorial(n - 1); }

// Circumcenter of the points (rows), by the normal equations in their
// affine hull: c = p0 + E (EᵀE)⁻¹ b, b_i = ½|e_i|².
Eigen::VectorXd circumcenter(const Eigen::MatrixXd& P) {
  const Index k = P.rows() - 1;
  if (k == 0) return P.row(0).transpose();
  Eigen::MatrixXd E(P.cols(), k);
  for (Index i = 0; i < k; ++i) E.col(i) = (P.row(i + 1) - P.row(0)).transpose();
  Eigen::VectorXd b(k);
  for (Index i = 0; i < k; ++i) b[i] = 0.5 * E.col(i).squaredNorm();
  return P.row(0).transpose() + E * (E.transpose() * E).lu().solve(b);
}

// k-volume of the simplex with these points (rows): sqrt(det Gram)/k!.
double simplex_volume(const Eigen::MatrixXd& P) {
  const Index k = P.rows() - 1;
  if (k == 0) return 1;
  Eigen::MatrixXd E(P.cols(), k);
  for (Index i = 0; i < k; ++i) E.col(i) = (P.row(i + 1) - P.row(0)).transpose();
  return std::sqrt(std::max(0.0, (E.transpose() * E).determinant())) / factorial(static_cast<int>(k));
}

// Barycentric coordinate, in simplex P, of point x, for vertex `opposite`.
double barycentric(const Eigen::MatrixXd& P, const Eigen::VectorXd& x, Index opposite) {
  const Index k = P.rows() - 1;
  Eigen::MatrixXd A(P.cols() + 1, k + 1);
  A.topRows(P.cols()) = P.transpose();
  A.row(P.cols()).setOnes();
  Eigen::VectorXd rhs(P.cols() + 1);
  rhs << x, 1;
  return A.colPivHouseholderQr().solve(rhs)[opposite];
}

// Signed dual volumes of every k-simplex by brute force over the flags of
// each top simplex, with explicit circumcenter points (independent of the
// library's height recursion). Also the support volumes, as volumes of
// conv(σ, c(σ^{k+1}), …, c(σ^n)).
struct BruteForce {
  std::vector<Eigen::VectorXd> dual, support;
};

BruteForce brute_force(const SimplicialComplex& K) {
  const int n = K.dimension();
  BruteForce out;
  for (int k = 0; k <= n; ++k) {
    out.dual.push_back(Eigen::VectorXd::Zero(K.num_simplices(k)));
    out.support.push_back(Eigen::VectorXd::Zero(K.num_simplices(k)));
  }
  const IndexMatrixView tops = K.simplices(n);
  for (Index t = 0; t < tops.rows(); ++t) {
    std::vector<int> all(tops.row(t).data(), tops.row(t).data() + n + 1);
    // Flags as chains of vertex subsets, built by removing one vertex at a time.
    std::function<void(std::vector<std::vector<int>>&)> walk = [&](std::vector<std::vector<int>>& chain) {
      const std::vector<int> lowest = chain.back();  // a copy: chain grows below
      const int k = static_cast<int>(lowest.size()) - 1;
      // Record the flag from `lowest` up to the top.
      Eigen::MatrixXd C(n - k + 1, K.ambient_dimension());
      double sign = 1;
      for (int j = k; j <= n; ++j) {
        const std::vector<int>& s = chain[n - j];
        Eigen::MatrixXd P(s.size(), K.ambient_dimension());
        for (std::size_t i = 0; i < s.size(); ++i) P.row(static_cast<Index>(i)) = K.positions().row(s[i]);
        C.row(j - k) = circumcenter(P).transpose();
        if (j < n) {  // sign of c(σ^{j+1}) against the face σ^j
          const std::vector<int>& up = chain[n - j - 1];
          Eigen::MatrixXd Q(up.size(), K.ambient_dimension());
          Index opposite = 0;
          for (std::size_t i = 0; i < up.size(); ++i) {
            Q.row(static_cast<Index>(i)) = K.positions().row(up[i]);
            if (std::find(s.begin(), s.end(), up[i]) == s.end()) opposite = static_cast<Index>(i);
          }
          sign *= barycentric(Q, circumcenter(Q), opposite) >= 0 ? 1 : -1;
        }
      }
      const Index id = K.find_simplex(lowest);
      out.dual[k][id] += sign * simplex_volume(C);
      Eigen::MatrixXd S(k + 1 + n - k, K.ambient_dimension());
      for (int i = 0; i <= k; ++i) S.row(i) = K.positions().row(lowest[i]);
      S.bottomRows(n - k) = C.bottomRows(n - k);
      out.support[k][id] += sign * simplex_volume(S);
      if (k == 0) return;
      for (int drop = 0; drop <= k; ++drop) {
        std::vector<int> next = lowest;
        next.erase(next.begin() + drop);
        chain.push_back(next);
        walk(chain);
        chain.pop_back();
      }
    };
    std::vector<std::vector<int>> chain{all};
    walk(chain);
  }
  out.dual[n].setOnes();  // |⋆σ^n| = 1 by convention
  return out;
}

SimplicialComplex perturbed(Mesh m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (Index v = 0; v < m.vertices.rows(); ++v)
    for (Index a = 0; a < m.vertices.cols(); ++a) m.vertices(v, a) += u(rng);
  return m.complex();
}

double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace

TEST(Geometry, UnitRightTriangleHasItsClosedForm) {
  PositionMatrix V(3, 2);
  V << 0, 0, 1, 0, 0, 1;
  Eigen::MatrixXi T(1, 3);
  T << 0, 1, 2;
  const SimplicialComplex K(T, V);
  const Geometry G(K);
  EXPECT_DOUBLE_EQ(G.volume(2)[0], 0.5);
  EXPECT_NEAR(G.circumcenters(2)(0, 0), 0.5, 1e-15);  // the hypotenuse midpoint
  // ⋆0: the right-angle vertex gets the square [0,½]², the others 1/8.
  EXPECT_NEAR(G.hodge_star(0)[0], 0.25, 1e-15);
  EXPECT_NEAR(G.hodge_star(0)[1], 0.125, 1e-15);
  EXPECT_NEAR(G.hodge_star(0)[2], 0.125, 1e-15);
  // ⋆1: legs ½ (dual edge ½ over length 1), hypotenuse 0 (circumcenter on it).
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({0, 1})], 0.5, 1e-15);
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({0, 2})], 0.5, 1e-15);
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({1, 2})], 0.0, 1e-15);
  EXPECT_EQ(G.zero_star_entries(1), (Eigen::VectorXi(1) << K.find_simplex({1, 2})).finished());
  EXPECT_DOUBLE_EQ(G.hodge_star(2)[0], 2.0);
}

TEST(Geometry, RegularTetrahedronHasItsClosedForm) {
  PositionMatrix V(4, 3);
  V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;  // edge a = 2√2
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  const SimplicialComplex K(T, V);
  const Geometry G(K);
  const double a = 2 * std::sqrt(2.0);
  const double volume = a * a * a / (6 * std::sqrt(2.0)), area = std::sqrt(3.0) / 4 * a * a;
  const double inradius = a / (2 * std::sqrt(6.0)), face_inradius = a / (2 * std::sqrt(3.0));
  EXPECT_NEAR(G.volume(3)[0], volume, 1e-14 * volume);
  for (Index i = 0; i < 4; ++i) EXPECT_NEAR(G.hodge_star(0)[i], volume / 4, 1e-14);
  for (Index e = 0; e < 6; ++e) EXPECT_NEAR(G.hodge_star(1)[e], face_inradius * inradius / a, 1e-14);
  for (Index f = 0; f < 4; ++f) EXPECT_NEAR(G.hodge_star(2)[f], inradius / area, 1e-14);
  EXPECT_TRUE(G.well_centered());
}

TEST(Geometry, DualVolumesMatchAnIndependentFlagComputation) {
  for (const SimplicialComplex& K :
       {perturbed(box(2, CubeSplit::kuhn), 0.1, 1), perturbed(kuhn_grid(2, 3), 0.1, 2), icosphere(1).complex(),
        perturbed(kuhn_grid(4, 1), 0.05, 3)}) {
    const Geometry G(K);
    const BruteForce b = brute_force(K);
    for (int k = 0; k <= K.dimension(); ++k) {
      EXPECT_LT(max_abs(G.dual_volume(k) - b.dual[k]), 1e-12) << "k=" << k << " n=" << K.dimension();
      EXPECT_LT(max_abs(G.support_volume(k) - b.support[k]), 1e-12) << "support, k=" << k;
    }
  }
}

TEST(Geometry, SupportVolumesAndVertexDualsSumToTheVolume) {
  for (const SimplicialComplex& K : {perturbed(box(3), 0.05, 4), perturbed(kuhn_grid(2, 4), 0.08, 5)}) {
    const Geometry G(K);
    const double total = G.volume(K.dimension()).sum();
    EXPECT_NEAR(G.dual_volume(0).sum(), total, 1e-13 * total);
    for (int k = 0; k <= K.dimension(); ++k) EXPECT_NEAR(G.support_volume(k).sum(), total, 1e-13 * total) << k;
  }
}

TEST(Geometry, TriangleStarGivesTheCotanLaplacian) {
  const SimplicialComplex K = perturbed(kuhn_grid(2, 4), 0.08, 6);
  const Geometry G(K);
  const SparseMatrix L = G.weak_laplacian(0);  // d0ᵀ ⋆1 d0
  // Independent: −½(cot α + cot β) off the diagonal, per triangle.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(K.num_vertices(), K.num_vertices());
  const IndexMatrixView T = K.simplices(2);
  for (Index t = 0; t < T.rows(); ++t)
    for (int i = 0; i < 3; ++i) {
      const int a = T(t, i), b = T(t, (i + 1) % 3), o = T(t, (i + 2) % 3);
      const Eigen::Vector2d u = K.positions().row(a) - K.positions().row(o), w = K.positions().row(b) - K.positions().row(o);
      const double cot = u.dot(w) / std::abs(u.x() * w.y() - u.y() * w.x());
      C(a, b) -= cot / 2, C(b, a) -= cot / 2, C(a, a) += cot / 2, C(b, b) += cot / 2;
    }
  EXPECT_LT((Eigen::MatrixXd(L) - C).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT(max_abs(L * Eigen::VectorXd::Ones(L.rows())), 1e-13);  // constants in the kernel
}

TEST(Geometry, KuhnTetrahedronIsNotTheP1Element) {
  // One Kuhn tetrahedron 000–100–110–111: circumcentric ⋆1 gives 1/8, 1/4,
  // 1/8 on the path edges where the P1 (dihedral-cotan) element gives 1/6.
  PositionMatrix V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 1;
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  const SimplicialComplex K(T, V);
  const Geometry G(K);
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({0, 1})], 1.0 / 8, 1e-15);
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({1, 2})], 1.0 / 4, 1e-15);
  EXPECT_NEAR(G.hodge_star(1)[K.find_simplex({2, 3})], 1.0 / 8, 1e-15);
  // P1: −K_ij = |T| ∇λ_i·∇λ_j summed with the sign of the stiffness.
  const Eigen::MatrixXd g = G.gradient_inner_products(0);
  EXPECT_NEAR(-g(0, 1) * G.volume(3)[0], 1.0 / 6, 1e-15);
  EXPECT_NEAR(-g(1, 2) * G.volume(3)[0], 1.0 / 6, 1e-15);
}

TEST(Geometry, KuhnCubeAgreesWithP1AroundInteriorEdges) {
  const SimplicialComplex K = box(2, CubeSplit::kuhn).complex();
  const Geometry G(K);
  const SparseMatrix L = G.weak_laplacian(0);
  Eigen::MatrixXd P1 = Eigen::MatrixXd::Zero(K.num_vertices(), K.num_vertices());
  const IndexMatrixView T = K.simplices(3);
  for (Index t = 0; t < T.rows(); ++t) {
    const Eigen::MatrixXd g = G.gradient_inner_products(t) * G.volume(3)[t];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) P1(T(t, i), T(t, j)) += g(i, j);
  }
  const IndexMatrixView E = K.simplices(1);
  for (Index e = 0; e < E.rows(); ++e)
    if (!K.on_boundary(1)[e]) EXPECT_NEAR(L.coeff(E(e, 0), E(e, 1)), P1(E(e, 0), E(e, 1)), 1e-14) << K.describe(1, e);
}

TEST(Geometry, HodgeStarsComposeToTheSign) {
  const SimplicialComplex K = icosphere(2).complex();
  const Geometry G(K);
  for (int k = 0; k <= 2; ++k) {
    const SparseMatrix SS = G.dual_hodge_star(k) * G.hodge_star_matrix(k);
    const double sign = (k * (2 - k)) % 2 ? -1.0 : 1.0;
    EXPECT_LT((Eigen::MatrixXd(SS) - sign * Eigen::MatrixXd::Identity(SS.rows(), SS.cols())).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST(Geometry, CodifferentialIsTheAdjointOfDOnClosedSurfaces) {
  // ⟨dα, β⟩ = ⟨α, δβ⟩ wherever δ exists (the torus's diagonal edges have
  // ⋆1 = 0, so δ_2 = ⋆1⁻¹ d1ᵀ ⋆2 does not).
  for (const SimplicialComplex& K : {icosphere(2).complex(), torus_surface(12, 6).complex()}) {
    const Geometry G(K);
    for (int k = 0; k < 2; ++k) {
      if (G.zero_star_entries(k).size() > 0) continue;
      const Eigen::VectorXd a = Eigen::VectorXd::Random(K.num_simplices(k));
      const Eigen::VectorXd b = Eigen::VectorXd::Random(K.num_simplices(k + 1));
      const Cochain alpha(K, k, a), beta(K, k + 1, b);
      const Cochain da(K, k + 1, K.coboundary(k) * a), db(K, k, G.codifferential(k + 1) * b);
      const double lhs = G.inner_product(da, beta), rhs = G.inner_product(alpha, db);
      EXPECT_NEAR(lhs, rhs, 1e-12 * (std::abs(lhs) + 1)) << "k=" << k;
      // And δ = ⋆⁻¹ dᵀ ⋆ (the sign convention of the dual d makes it so).
      const SparseMatrix direct =
          G.inverse_hodge_star(k) * SparseMatrix(SparseMatrix(K.coboundary(k)).transpose()) * G.hodge_star_matrix(k + 1);
      EXPECT_LT((Eigen::MatrixXd(G.codifferential(k + 1)) - Eigen::MatrixXd(direct)).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  const SimplicialComplex sphere = icosphere(2).complex();
  EXPECT_EQ(Geometry(sphere).zero_star_entries(1).size(), 0);
}

TEST(Geometry, LaplacianOfSquaredRadiusIsMinusTwoN) {
  const SimplicialComplex K = box(3).complex();
  const Geometry G(K);
  Eigen::VectorXd f(K.num_vertices());
  for (Index v = 0; v < f.size(); ++v) f[v] = K.positions().row(v).squaredNorm();
  const Eigen::VectorXd Lf = G.laplacian(0) * f;
  for (Index v = 0; v < f.size(); ++v)
    if (!K.on_boundary(0)[v]) EXPECT_NEAR(Lf[v], -6.0, 1e-12) << v;
}

TEST(Geometry, InvariantUnderRigidMotionAndScaling) {
  Mesh m = box(2, CubeSplit::kuhn);
  const SimplicialComplex K = perturbed(m, 0.05, 8);
  const Geometry G(K);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double s = 3.5;
  PositionMatrix X = (K.positions() * Q.transpose() * s).rowwise() + Eigen::RowVector3d(5, -2, 7);
  const SimplicialComplex M(K.simplices(3), X);
  const Geometry H(M);
  for (int k = 0; k <= 3; ++k) {
    const double factor = std::pow(s, 3 - 2 * k);  // ⋆_k scales as length^{n−2k}
    EXPECT_LT(max_abs(H.hodge_star(k) - factor * G.hodge_star(k)), 1e-12 * max_abs(factor * G.hodge_star(k))) << k;
  }
}

TEST(Geometry, DyadicTranslationBy2To27IsExactAndBy1e8WithinInputRounding) {
  const Mesh m = box(4, CubeSplit::kuhn);  // coordinates i/4: dyadic
  const SimplicialComplex K = m.complex();
  const Geometry G(K);
  PositionMatrix X = m.vertices.array() + std::ldexp(1.0, 27);
  const SimplicialComplex K2(m.simplices, X);
  const Geometry G2(K2);
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(G2.hodge_star(k), G.hodge_star(k)) << k;
  // By 1e8 the input itself is rounded by ulp(1e8) ≈ 1.5e-8 against h = 1/4.
  PositionMatrix Y = m.vertices.array() + 1e8;
  const SimplicialComplex K3(m.simplices, Y);
  const Geometry G3(K3);
  const double tolerance = 4 * 1.5e-8 / 0.25;
  for (int k = 0; k <= 3; ++k)
    EXPECT_LT(max_abs(G3.hodge_star(k) - G.hodge_star(k)), tolerance * max_abs(G.hodge_star(k))) << k;
}

TEST(Geometry, ZeroEntriesOnStructuredMeshesAreRecognised) {
  for (CubeSplit split : {CubeSplit::kuhn, CubeSplit::example42}) {
    const SimplicialComplex K = box(3, split).complex();
    const Geometry G(K);
    const StarReport r1 = G.star_report(1), r2 = G.star_report(2);
    EXPECT_GT(r1.zero, K.num_simplices(1) / 4) << to_string(split);
    EXPECT_GT(r2.zero, K.num_simplices(2) / 4) << to_string(split);
    EXPECT_EQ(r1.negative, 0);
    EXPECT_TRUE(G.delaunay());
    EXPECT_FALSE(G.well_centered());
    test::expect_input_error([&] { G.inverse_hodge_star(1); }, {"entries are zero", "weak form"});
    // The same zeros from edge lengths alone (Gram-based frames).
    Eigen::VectorXd lengths(K.num_simplices(1));
    for (Index e = 0; e < lengths.size(); ++e)
      lengths[e] = (K.positions().row(K.simplices(1)(e, 0)) - K.positions().row(K.simplices(1)(e, 1))).norm();
    const Geometry I(K, lengths);
    EXPECT_EQ(I.zero_star_entries(1), G.zero_star_entries(1));
    EXPECT_LT(max_abs(I.hodge_star(1) - G.hodge_star(1)), 1e-12);
  }
}

TEST(Geometry, NonDelaunayPairHasANegativeDualEdge) {
  PositionMatrix V(4, 2);
  V << 0, 0, 2, 0, 1, 0.2, 1, -0.2;
  Eigen::MatrixXi T(2, 3);
  T << 0, 1, 2, 0, 3, 1;
  const SimplicialComplex K(T, V);
  const Geometry G(K);
  const Index shared = K.find_simplex({0, 1});
  EXPECT_LT(G.dual_volume(1)[shared], 0);
  const StarReport r = G.star_report(1);
  EXPECT_EQ(r.negative, 1);
  EXPECT_EQ(r.argmin, shared);
  EXPECT_FALSE(G.delaunay());
}

TEST(Geometry, TopologyOnlyWorkNeverComputesAMetric) {
  const SimplicialComplex K(box(2).simplices);  // no positions: any metric request throws
  test::expect_input_error([&] { Geometry G(K); }, {"no vertex positions"});
  // d, ∂ and exactness run on it all the same.
  const SparseMatrix dd = SparseMatrix(K.coboundary(1)) * SparseMatrix(K.coboundary(0));
  EXPECT_TRUE(test::exactly_zero(dd));
  const HomotopyOperator H(K);
  EXPECT_TRUE(H.perfect());
  const Eigen::VectorXd a = K.coboundary(0) * Eigen::VectorXd::LinSpaced(K.num_vertices(), 0, 1);
  EXPECT_LT((K.coboundary(0) * H.cocone(0, a) - a).cwiseAbs().maxCoeff(), 1e-14);
  const SimplicialComplex P = box(2).complex();
  const Geometry G(P);
  EXPECT_TRUE(G.computed_quantities().empty());
  G.volume(1);  // the edge lengths alone, no circumcentres
  EXPECT_EQ(G.computed_quantities(), (std::vector<std::string>{"volume(1)"}));
  G.circumcenters(1);
  EXPECT_EQ(G.computed_quantities(), (std::vector<std::string>{"volume(1)", "circumcenter(1)"}));
  G.hodge_star(2);
  const auto names = G.computed_quantities();
  EXPECT_NE(std::find(names.begin(), names.end(), "hodge_star(2)"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "hodge_star(1)"), names.end());
}

TEST(Geometry, EdgeVectorFramesStayAccurateOnSliversWhereGramFramesDoNot) {
  // A needle tetrahedron of aspect 1e6, its long edges at the frame's
  // base vertex: volume from positions (QR of edge vectors) against the
  // exact value, and from lengths (Gram / Cholesky, ~ε·aspect²).
  const double eps = 1e-6;
  PositionMatrix V(4, 3);
  V << 1, 0, 0, 0, 0, 0, 0, eps, 0, 0, 0, eps;
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  const SimplicialComplex K(T, V);
  const double exact = eps * eps / 6;
  const Geometry Gp(K);
  EXPECT_LT(std::abs(Gp.volume(3)[0] - exact) / exact, 1e-14);
  Eigen::VectorXd lengths(6);
  for (Index e = 0; e < 6; ++e) lengths[e] = (V.row(K.simplices(1)(e, 0)) - V.row(K.simplices(1)(e, 1))).norm();
  const Geometry Gl(K, lengths);
  const double gram_error = std::abs(Gl.volume(3)[0] - exact) / exact;
  EXPECT_LT(gram_error, 10 * 2.2e-16 / (eps * eps));  // ≤ 10 ε·aspect² (measured 8.9e-5): documented
  RecordProperty("gram_relative_volume_error_at_aspect_1e6", std::to_string(gram_error));
}

TEST(GeometryInput, BadLengthsAndDegenerateSimplicesAreRefused) {
  const SimplicialComplex K = kuhn_grid(2, 1).complex();
  test::expect_input_error([&] { Geometry G(K, Eigen::VectorXd::Ones(2)); }, {"2 edge lengths", "5 edges"});
  Eigen::VectorXd l = Eigen::VectorXd::Ones(5);
  l[0] = -1;
  test::expect_input_error([&] { Geometry G(K, l); }, {"length -1", "edge 0"});
  l.setOnes();
  l[K.find_simplex({0, 3})] = 5;  // triangle inequality violated
  test::expect_input_error([&] { Geometry(K, l).volume(2); }, {"zero volume", "triangle inequality"});
  PositionMatrix V(3, 2);
  V << 0, 0, 1, 1, 2, 2;  // collinear
  Eigen::MatrixXi T(1, 3);
  T << 0, 1, 2;
  const SimplicialComplex C(T, V);
  test::expect_input_error([&] { Geometry(C).volume(2); }, {"zero volume", "[0 1 2]"});
}

TEST(Geometry, DualCodifferentialIsTheAdjointOfTheDualD) {
  // On dual cochains the product is ⟨β, γ⟩ = βᵀ ⋆̃ γ with ⋆̃ = (−1)^{k(n−k)} ⋆_k⁻¹
  // (dual (n−k) → primal k) taken positive: βᵀ ⋆_k⁻¹ γ.
  const SimplicialComplex K = icosphere(2).complex();
  const Geometry G(K);
  const int n = 2;
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd b = Eigen::VectorXd::Random(K.num_simplices(n - j));
    const Eigen::VectorXd c = Eigen::VectorXd::Random(K.num_simplices(n - j - 1));
    auto product = [&](int jj, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
      return x.dot(G.hodge_star(n - jj).cwiseInverse().cwiseProduct(y));
    };
    const double lhs = product(j + 1, G.dual_coboundary(j) * b, c);
    const double rhs = product(j, b, G.dual_codifferential(j + 1) * c);
    EXPECT_NEAR(lhs, rhs, 1e-10 * (std::abs(lhs) + 1)) << "j=" << j;
  }
  // Δ̃ on dual 0-forms (per triangle) annihilates constants and is positive
  // semidefinite in that product. A dual 0-cell is oriented by its
  // triangle's sorted vertex order, so "constant" is the consistent
  // orientation's sign per triangle.
  const SparseMatrix L = G.dual_laplacian(0);
  EXPECT_LT(max_abs(L * K.orientation().sign.cast<double>()), 1e-10);
  EXPECT_GT(max_abs(L * Eigen::VectorXd::Ones(L.cols())), 1.0);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(L.cols());
  EXPECT_GE(x.dot(G.hodge_star(2).cwiseInverse().cwiseProduct(L * x)), -1e-12);
}

TEST(Geometry, DivergenceOfThePositionFieldIsN) {
  // X = x, X♭ = d(|x|²/2): div X = −δ X♭ = 3 at interior vertices.
  const SimplicialComplex K = box(3).complex();
  const Geometry G(K);
  Eigen::VectorXd half_r2(K.num_vertices());
  for (Index v = 0; v < half_r2.size(); ++v) half_r2[v] = 0.5 * K.positions().row(v).squaredNorm();
  const Eigen::VectorXd div = G.divergence() * (K.coboundary(0) * half_r2);
  for (Index v = 0; v < div.size(); ++v)
    if (!K.on_boundary(0)[v]) EXPECT_NEAR(div[v], 3.0, 1e-12) << v;
}

TEST(Geometry, StarsScaleExactlyForExtremeScales) {
  // libigl's habit: rerun a mesh scaled by 1e8 and 1e-8.
  const Mesh m = box(2, CubeSplit::kuhn);
  const SimplicialComplex K = perturbed(m, 0.05, 9);
  const Geometry G(K);
  for (double s : {1e8, 1e-8}) {
    const SimplicialComplex S(K.simplices(3), PositionMatrix(K.positions() * s));
    const Geometry H(S);
    for (int k = 0; k <= 3; ++k) {
      const double factor = std::pow(s, 3 - 2 * k);
      EXPECT_LT(max_abs(H.hodge_star(k) / factor - G.hodge_star(k)), 1e-12 * max_abs(G.hodge_star(k))) << s << " " << k;
    }
  }
}

namespace {

// weak_laplacian(0) is assembled from the edge list; it must be the
// product d0ᵀ ⋆1 d0 it stands for: same pattern (zero weights included),
// same values up to the order of summation on the diagonal.
TEST(Geometry, WeakLaplacianOfZeroFormsIsTheProductD0tStar1D0) {
  for (const SimplicialComplex& K :
       {perturbed(box(3), 0.05, 7), box(3, CubeSplit::kuhn).complex(), perturbed(kuhn_grid(2, 5), 0.08, 8)}) {
    const Geometry G(K);
    const SparseMatrix d(K.coboundary(0));
    const SparseMatrix product = SparseMatrix(d.transpose()) * G.hodge_star_matrix(1) * d;
    const SparseMatrix L = G.weak_laplacian(0);
    ASSERT_EQ(L.nonZeros(), product.nonZeros());
    const double scale = G.hodge_star(1).cwiseAbs().maxCoeff();
    for (int j = 0; j < L.outerSize(); ++j) {
      SparseMatrix::InnerIterator a(L, j), b(product, j);
      for (; a && b; ++a, ++b) {
        ASSERT_EQ(a.row(), b.row());
        EXPECT_NEAR(a.value(), b.value(), 1e-14 * scale);
      }
      EXPECT_FALSE(a || b) << "column " << j;
    }
  }
}

}  // namespace

TEST(Geometry, WeightedStarIsLinearInTheWeightsAndReducesToTheStar) {
  const SimplicialComplex K = perturbed(box(3, CubeSplit::kuhn), 0.15, 5);
  const Geometry G(K);
  const Index T = K.num_top_simplices();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  Eigen::VectorXd a(T), b(T);
  for (Index t = 0; t < T; ++t) a[t] = weight(rng), b[t] = weight(rng);
  for (int k = 0; k <= 3; ++k) {
    const double scale = G.hodge_star(k).cwiseAbs().maxCoeff();
    EXPECT_LE((G.weighted_hodge_star(k, Eigen::VectorXd::Ones(T)) - G.hodge_star(k)).cwiseAbs().maxCoeff(),
              1e-14 * scale);
    const Eigen::VectorXd sum = G.weighted_hodge_star(k, a + 3 * b);
    const Eigen::VectorXd parts = G.weighted_hodge_star(k, a) + 3 * G.weighted_hodge_star(k, b);
    EXPECT_LE((sum - parts).cwiseAbs().maxCoeff(), 1e-13 * scale) << "k = " << k;
  }
  // ⋆_n: one top simplex, its own weight.
  EXPECT_LE((G.weighted_hodge_star(3, a) - a.cwiseQuotient(G.volume(3))).cwiseAbs().maxCoeff(),
            1e-14 * G.hodge_star(3).maxCoeff());
}

TEST(Geometry, WeightedStarRefusesBadWeights) {
  const Mesh mesh = box(1);
  const SimplicialComplex K = mesh.complex();
  const Geometry G(K);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(K.num_top_simplices());
  EXPECT_THROW(G.weighted_hodge_star(1, Eigen::VectorXd::Ones(2)), InputError);
  w[4] = 0;
  try {
    G.weighted_hodge_star(1, w);
    FAIL() << "a zero weight was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is 0"), std::string::npos) << e.what();
  }
  w[4] = std::nan("");
  EXPECT_THROW(G.weighted_hodge_star(1, w), InputError);
}

// A layered conductivity with contrast 1e6 on a mesh aligned with the
// layers: −div(κ∇u) = 0, u = 0 at z = 0, u = 1 at z = 1, natural on the
// sides. The exact solution is piecewise linear in z with the flux κu'
// continuous, and the circumcentric weighted star reproduces it: each
// dual cell's flux balance is exact for a field constant in each layer.
TEST(Geometry, WeightedStarReproducesTheLayeredSolutionToRoundOff) {
  for (const CubeSplit split : {CubeSplit::kuhn, CubeSplit::example42}) {
    const Mesh mesh = box(6, split);
    const SimplicialComplex K = mesh.complex();
    const Geometry G(K);
    const double k_low = 1, k_high = 1e6;
    Eigen::VectorXd kappa(K.num_top_simplices());
    const IndexMatrixView tets = K.simplices(3);
    for (Index t = 0; t < tets.rows(); ++t) {
      double z = 0;
      for (int i = 0; i < 4; ++i) z += K.positions()(tets(t, i), 2) / 4;
      kappa[t] = z < 0.5 ? k_low : k_high;
    }
    const SparseMatrix d0 = K.coboundary(0);
    const SparseMatrix A = d0.transpose() * G.weighted_hodge_star(1, kappa).asDiagonal() * d0;
    const double flux = 2 / (1 / k_low + 1 / k_high);
    const auto exact = [&](double z) { return z < 0.5 ? flux * z / k_low : flux * (0.5 / k_low + (z - 0.5) / k_high); };
    std::vector<Index> free;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(K.num_vertices());
    for (Index v = 0; v < K.num_vertices(); ++v) {
      const double z = K.positions()(v, 2);
      if (z == 0 || z == 1) u[v] = z;
      else free.push_back(v);
    }
    const Index m = static_cast<Index>(free.size());
    std::vector<Index> position(K.num_vertices(), -1);
    for (Index i = 0; i < m; ++i) position[free[i]] = i;
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
    for (Index c = 0; c < A.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
        if (position[it.row()] < 0) continue;
        if (position[c] >= 0) entries.emplace_back(position[it.row()], position[c], it.value());
        else rhs[position[it.row()]] -= it.value() * u[c];
      }
    SparseMatrix A_II(m, m);
    A_II.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<SparseMatrix> solver(A_II);
    ASSERT_EQ(solver.info(), Eigen::Success);
    const Eigen::VectorXd x = solver.solve(rhs);
    double worst = 0;
    for (Index i = 0; i < m; ++i) worst = std::max(worst, std::abs(x[i] - exact(K.positions()(free[i], 2))));
    // u is O(1); the system's condition grows with the contrast (1e6) and
    // n² — round-off of ε·1e6·n² ~ 1e-8 at worst, far below the O(h²) = 3e-2
    // error of a scheme that only approximates the layers.
    EXPECT_LE(worst, 1e-8) << to_string(split);
  }
}

// --- the code paths of the flag sums ---------------------------------------
//
// Dual volumes are summed per top simplex by one of three paths:
// closed-form heights (cotangents, the tetrahedron's circumcenter) for
// triangles in R^2 and R^3 and tetrahedra in R^3 with positions; the
// frame recursion with QR frames (positions in other dimensions); the
// frame recursion with Cholesky frames (edge lengths). Each must match
// the explicit flag simplices, and the others.

namespace {

// The same complex in R^{N+extra}: its positions [x, 0], rotated by a
// random orthogonal map unless seed is 0. Forces the QR-frame recursion.
SimplicialComplex lifted(const SimplicialComplex& K, int extra, unsigned seed) {
  const int N = K.ambient_dimension();
  PositionMatrix X = PositionMatrix::Zero(K.num_vertices(), N + extra);
  X.leftCols(N) = K.positions();
  if (seed != 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    Eigen::MatrixXd A(N + extra, N + extra);
    for (Index i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
    X = X * Q.transpose();
  }
  return SimplicialComplex(K.simplices(K.dimension()), X);
}

Eigen::VectorXd edge_lengths(const SimplicialComplex& K) {
  Eigen::VectorXd l(K.num_simplices(1));
  for (Index e = 0; e < l.size(); ++e)
    l[e] = (K.positions().row(K.simplices(1)(e, 0)) - K.positions().row(K.simplices(1)(e, 1))).norm();
  return l;
}

}  // namespace

TEST(Geometry, EveryFlagSumPathMatchesTheExplicitFlags) {
  // Perturbed far enough for obtuse angles and negative dual volumes (the
  // signs of the heights), in 2D, on surfaces in R^3 and in 3D. (Support
  // volumes are |σ||⋆σ| times a constant whatever the path.)
  for (const SimplicialComplex& K :
       {perturbed(box(3, CubeSplit::kuhn), 0.12, 11), perturbed(box(2, CubeSplit::example42), 0.15, 12),
        perturbed(kuhn_grid(2, 4), 0.08, 13), icosphere(1).complex(), torus_surface(8, 5).complex()}) {
    const BruteForce b = brute_force(K);
    const SimplicialComplex L = lifted(K, 4 - K.ambient_dimension(), 14);  // into R^4
    const Geometry closed_form(K), qr_frames(L), gram_frames(K, edge_lengths(K));
    const int n = K.dimension();
    bool negative = false;
    for (int k = 0; k <= n; ++k) {
      const double scale = max_abs(b.dual[k]);
      for (const Geometry* G : {&closed_form, &qr_frames, &gram_frames}) {
        EXPECT_LT(max_abs(G->dual_volume(k) - b.dual[k]), 1e-13 * scale)
            << "k=" << k << " n=" << n << " N=" << G->complex().ambient_dimension()
            << (G->from_positions() ? " positions" : " lengths");
      }
      negative = negative || (k < n && b.dual[k].minCoeff() < -1e-3 * scale);
    }
    if (K.ambient_dimension() == n) EXPECT_TRUE(negative) << "n=" << n << ": no negative dual volume to check signs on";
  }
}

TEST(Geometry, ClosedFormFlagSumsAreExactUnderDyadicTranslationIn2DAndOnSurfaces) {
  // Only coordinate differences enter: a shift by 2^27 of dyadic
  // coordinates changes no bit; a shift by 1e8 only what rounding the
  // input costs.
  for (const Mesh& m : {kuhn_grid(2, 4), icosphere(1)}) {
    const SimplicialComplex K = m.complex();
    const Geometry G(K);
    Mesh dyadic = m;  // coordinates rounded to multiples of 2^-20 (the grid's already are)
    dyadic.vertices = (m.vertices.array() * std::ldexp(1.0, 20)).round() * std::ldexp(1.0, -20);
    const SimplicialComplex D = dyadic.complex();
    const Geometry GD(D);
    PositionMatrix X = dyadic.vertices.array() + std::ldexp(1.0, 27);
    const SimplicialComplex S(dyadic.simplices, X);
    const Geometry GS(S);
    for (int k = 0; k <= K.dimension(); ++k) EXPECT_EQ(GS.dual_volume(k), GD.dual_volume(k)) << k;
    PositionMatrix Y = m.vertices.array() + 1e8;
    const SimplicialComplex F(m.simplices, Y);
    const Geometry GF(F);
    const double h = G.volume(1).minCoeff();
    for (int k = 0; k <= K.dimension(); ++k)
      EXPECT_LT(max_abs(GF.hodge_star(k) - G.hodge_star(k)), 8 * 1.5e-8 / h * max_abs(G.hodge_star(k))) << k;
  }
}

TEST(Geometry, ClosedFormFlagSumsLeaveSliversToTheQRFrames) {
  // On needles and slivers the closed-form circumcenter cancels (errors
  // up to ε·aspect² where the QR frames stay backward stable), so they go
  // to the frame recursion: the same numbers as the same mesh in R^4
  // (padded with zeros, so no rounding of its own), which always takes
  // it. A needle of aspect 1e6 with its long edges at the base vertex (the
  // worst case for the formula), its mirror image, a flat sliver and a
  // cap (a vertex nearly on the opposite face), in R^3 and in the plane.
  const double eps = 1e-6;
  std::vector<PositionMatrix> shapes(4, PositionMatrix(4, 3));
  shapes[0] << 1, 0, 0, 0, 0, 0, 0, eps, 0, 0, 0, eps;
  shapes[1] << 0, 0, 0, 1, 0, 0, 1, eps, 0, 1, 0, eps;
  shapes[2] << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1e-4;
  shapes[3] << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1e-5;
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  for (const PositionMatrix& V : shapes) {
    const SimplicialComplex K(T, V), L = lifted(K, 1, 0);
    const Geometry G(K), R(L);
    for (int k = 0; k <= 3; ++k)
      EXPECT_LT(max_abs(G.dual_volume(k) - R.dual_volume(k)), 1e-14 * max_abs(R.dual_volume(k))) << k;
  }
  PositionMatrix P(3, 2);
  P << 0, 0, 1, 0, 0.5, 1e-5;  // a cap triangle
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const SimplicialComplex C(F, P), D = lifted(C, 2, 0);
  const Geometry GC(C), GD(D);
  for (int k = 0; k <= 2; ++k)
    EXPECT_LT(max_abs(GC.dual_volume(k) - GD.dual_volume(k)), 1e-14 * max_abs(GD.dual_volume(k))) << k;
}

TEST(Geometry, DegenerateSimplicesAreNamedByEveryStar) {
  // Flat tetrahedron [0 1 2 4] (its fourth vertex in the plane z = 0) among
  // good ones: each star refuses it, naming it, as volume(3) does.
  PositionMatrix V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0;
  Eigen::MatrixXi T(2, 4);
  T << 0, 1, 2, 3, 0, 1, 2, 4;
  const SimplicialComplex K(T, V);
  for (int k = 0; k <= 3; ++k)
    test::expect_input_error([&] { Geometry(K).hodge_star(k); }, {"tetrahedron 1 [0 1 2 4]", "zero volume"});
  // A collinear triangle in 2D, and a zero-length edge of a surface.
  PositionMatrix P(4, 2);
  P << 0, 0, 1, 0, 0, 1, 2, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 1, 3;
  const SimplicialComplex C(F, P);
  test::expect_input_error([&] { Geometry(C).dual_volume(0); }, {"triangle 1 [0 1 3]", "zero volume"});
  PositionMatrix S(3, 3);
  S << 0, 0, 0, 0, 0, 0, 0, 1, 0;
  Eigen::MatrixXi one(1, 3);
  one << 0, 1, 2;
  const SimplicialComplex Z(one, S);
  test::expect_input_error([&] { Geometry(Z).dual_volume(2); }, {"edge 0 [0 1]", "zero volume"});
}

TEST(Geometry, DualVolumesNeedNoPerFaceTablesOfOtherDegrees) {
  // ⋆1 needs |σ^1| and the flag sums; the flag sums compute each face's
  // volume and circumcenter on the spot, so volume(2) and volume(3) (with
  // their circumcenter tables) stay unbuilt, and |σ^1| needs no
  // circumcentre table either.
  const SimplicialComplex K = perturbed(box(2, CubeSplit::kuhn), 0.05, 16);
  const Geometry G(K);
  G.hodge_star(1);
  const auto names = G.computed_quantities();
  for (const char* built : {"volume(1)", "dual_volume(0)", "dual_volume(3)", "hodge_star(1)"})
    EXPECT_NE(std::find(names.begin(), names.end(), built), names.end()) << built;
  for (const char* unbuilt : {"volume(2)", "volume(3)", "circumcenter(1)", "circumcenter(2)", "hodge_star(0)"})
    EXPECT_EQ(std::find(names.begin(), names.end(), unbuilt), names.end()) << unbuilt;
}

// A geometry or homotopy operator on a temporary complex would dangle: it
// does not compile (both keep a reference to their complex).
static_assert(!std::is_constructible_v<dec::Geometry, dec::SimplicialComplex&&>);
static_assert(!std::is_constructible_v<dec::Geometry, dec::SimplicialComplex&&, Eigen::VectorXd>);
static_assert(std::is_constructible_v<dec::Geometry, const dec::SimplicialComplex&>);
static_assert(!std::is_constructible_v<dec::HomotopyOperator, dec::SimplicialComplex&&>);
static_assert(std::is_constructible_v<dec::HomotopyOperator, dec::SimplicialComplex&>);


namespace {

// The mesh with its top simplices in random order and its vertices
// renumbered at random: the threads' ranges then share most faces.
Mesh shuffled(Mesh m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<int> order(static_cast<std::size_t>(m.simplices.rows())), label(static_cast<std::size_t>(m.vertices.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::shuffle(label.begin(), label.end(), rng);
  Mesh out = m;
  for (Index t = 0; t < m.simplices.rows(); ++t)
    for (Index i = 0; i < m.simplices.cols(); ++i) out.simplices(t, i) = label[m.simplices(order[t], i)];
  for (Index v = 0; v < m.vertices.rows(); ++v) out.vertices.row(label[v]) = m.vertices.row(v);
  return out;
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Index i = 0; i < a.size(); ++i)
    if (!test::same_bits(a[i], b[i])) return false;
  return true;
}

GeometryOptions with_threads(int threads, GeometryOptions o = {}) {
  o.threads = threads;
  return o;
}

}  // namespace

TEST(Geometry, ThreadsGiveTheStarsOfOneThreadBitForBit) {
  // Volumes, dual volumes, stars and their zero tests with 2, 3 and 7
  // threads against one: on a jittered box (closed forms and, on its
  // flattened tetrahedra, the frames), the same box numbered at random
  // (the ranges share most faces: deferral gives up), a 4-dimensional
  // grid (the frames' recursion only), power weights, an intrinsic
  // geometry from edge lengths and a surface in R³.
  std::mt19937 rng(7);
  const SimplicialComplex box_k = perturbed(box(7, CubeSplit::kuhn), 0.08, 11);
  Mesh jittered = box(7, CubeSplit::kuhn);
  {
    std::uniform_real_distribution<double> u(-0.08, 0.08);
    for (Index v = 0; v < jittered.vertices.rows(); ++v)
      for (Index a = 0; a < 3; ++a) jittered.vertices(v, a) += u(rng);
  }
  const SimplicialComplex random_order = shuffled(jittered, 3).complex();
  const SimplicialComplex grid4 = perturbed(kuhn_grid(4, 2), 0.05, 5);
  const SimplicialComplex surface = irregular_icosphere(3).complex();
  Eigen::VectorXd weights(box_k.num_vertices());
  {
    std::uniform_real_distribution<double> w(0, 0.002);
    for (Index v = 0; v < weights.size(); ++v) weights[v] = w(rng);
  }
  GeometryOptions weighted;
  weighted.vertex_weights = weights;
  struct Case {
    const char* name;
    const SimplicialComplex* K;
    GeometryOptions options;
    bool intrinsic;
  };
  const std::vector<Case> cases{{"jittered box", &box_k, {}, false},
                                {"random order", &random_order, {}, false},
                                {"4-d grid", &grid4, {}, false},
                                {"power weights", &box_k, weighted, false},
                                {"edge lengths", &box_k, {}, true},
                                {"surface", &surface, {}, false}};
  for (const Case& c : cases) {
    const SimplicialComplex& K = *c.K;
    auto make = [&](int threads) {
      return c.intrinsic ? std::make_unique<Geometry>(K, Geometry(K).volume(1), with_threads(threads, c.options))
                         : std::make_unique<Geometry>(K, with_threads(threads, c.options));
    };
    const auto one = make(1);
    const Eigen::VectorXd material = Eigen::VectorXd::LinSpaced(K.num_top_simplices(), 1.0, 3.0);
    for (int threads : {2, 3, 7}) {
      const auto many = make(threads);
      for (int k = 0; k <= K.dimension(); ++k) {
        SCOPED_TRACE(std::string(c.name) + ", " + std::to_string(threads) + " threads, degree " + std::to_string(k));
        EXPECT_TRUE(same_bits(many->volume(k), one->volume(k)));
        EXPECT_TRUE(same_bits(many->dual_volume(k), one->dual_volume(k)));
        EXPECT_TRUE(same_bits(many->hodge_star(k), one->hodge_star(k)));
        EXPECT_TRUE(same_bits(many->weighted_hodge_star(k, material), one->weighted_hodge_star(k, material)));
        EXPECT_EQ(many->zero_star_entries(k), one->zero_star_entries(k));
      }
    }
  }
  // The sums must be able to differ: summed in another order (the top
  // simplices reversed), some entry of the jittered box's stars changes.
  Mesh reversed = jittered;
  for (Index t = 0; t < jittered.simplices.rows(); ++t)
    reversed.simplices.row(t) = jittered.simplices.row(jittered.simplices.rows() - 1 - t);
  const SimplicialComplex K_reversed = reversed.complex();
  const SimplicialComplex K_jittered = jittered.complex();
  const Geometry forward(K_jittered, with_threads(1)), backward(K_reversed, with_threads(1));
  bool differs = false;
  for (int k = 0; k < 3; ++k) differs = differs || !same_bits(forward.hodge_star(k), backward.hodge_star(k));
  EXPECT_TRUE(differs) << "summation order never matters on this mesh: the comparison above proves nothing";
}

TEST(Geometry, ThreadsNameTheSameDegenerateSimplex) {
  // Flattened tetrahedra far apart in the order: with any number of
  // threads the first one (in the order of the top simplices) is named.
  Mesh m = box(4, CubeSplit::kuhn);
  const Index late = m.simplices.rows() - 2, early = m.simplices.rows() / 3;
  for (Index t : {late, early}) m.vertices.row(m.simplices(t, 3)) = m.vertices.row(m.simplices(t, 0)) * 0.5 +
                                                                    m.vertices.row(m.simplices(t, 1)) * 0.5;
  const SimplicialComplex K = m.complex();
  std::string expected;
  try {
    Geometry(K, with_threads(1)).hodge_star(0);
  } catch (const InputError& e) {
    expected = e.what();
  }
  ASSERT_FALSE(expected.empty());
  for (int threads : {2, 3, 5}) {
    std::string got;
    try {
      Geometry(K, with_threads(threads)).hodge_star(0);
    } catch (const InputError& e) {
      got = e.what();
    }
    EXPECT_EQ(got, expected) << threads << " threads";
  }
}
