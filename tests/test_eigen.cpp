// smallest_eigenpairs (docs/solvers.md, "Eigenproblems"): the path
// Laplacian against its closed form, the DEC Laplace–Beltrami spectrum of
// the unit sphere against l(l+1) and its h² convergence, an interior
// shift factored without CHOLMOD, bad input.

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/geometry.hpp>
#include <dec/solvers/eigen.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace dec;
using namespace dec::solvers;

namespace {

constexpr double pi = 3.14159265358979323846;

// The Dirichlet path Laplacian tridiag(−1, 2, −1) on n vertices:
// λ_k = 2 − 2 cos(kπ/(n + 1)), k = 1..n.
SparseMatrix path_laplacian(Index n) {
  std::vector<Eigen::Triplet<double>> entries;
  for (Index i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 2.0);
    if (i + 1 < n) {
      entries.emplace_back(i, i + 1, -1.0);
      entries.emplace_back(i + 1, i, -1.0);
    }
  }
  SparseMatrix K(n, n);
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}
double path_eigenvalue(Index n, Index k) { return 2 - 2 * std::cos(k * pi / (n + 1)); }

SparseMatrix identity(Index n) {
  SparseMatrix I(n, n);
  I.setIdentity();
  return I;
}

struct Pencil {
  SparseMatrix K, M;  // weak Laplacian d0ᵀ⋆1d0, lumped mass ⋆0
};

Pencil sphere(int level) {
  const Mesh mesh = icosphere(level);
  const SimplicialComplex complex(mesh.simplices, mesh.vertices);
  const Geometry geometry(complex);
  return {geometry.weak_laplacian(0), geometry.hodge_star_matrix(0)};
}
const Pencil& sphere_level(int level) {
  static const Pencil level3 = sphere(3), level4 = sphere(4);
  return level == 3 ? level3 : level4;
}

double max_deviation_from_identity(const Eigen::MatrixXd& G) {
  return (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
}

template <typename F>
std::string input_error_message(F&& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace

TEST(Eigen, PathLaplacianMatchesClosedForm) {
  const Index n = 200;
  const SparseMatrix K = path_laplacian(n);
  const EigenResult r = smallest_eigenpairs(K, identity(n), 6);
  ASSERT_EQ(r.eigenvalues.size(), 6);
  for (Index k = 1; k <= 6; ++k)
    EXPECT_NEAR(r.eigenvalues[k - 1], path_eigenvalue(n, k), 1e-10 * path_eigenvalue(n, k)) << "k = " << k;
  EXPECT_EQ(r.factorization.method, Method::cholmod);
  EXPECT_EQ(r.factorization.kind, MatrixKind::spd);
  EXPECT_LT(r.shift, 0);
  EXPECT_EQ(r.count_below_shift, 0);
  EXPECT_EQ(r.count_above_shift, 6);
  EXPECT_LE(r.relative_residuals.maxCoeff(), 1e-10);
  EXPECT_TRUE(r.verified);
  EXPECT_LE(max_deviation_from_identity(r.eigenvectors.transpose() * r.eigenvectors), 1e-10);
}

// libigl's habit: the same problem scaled by 1e8 and 1e-8 (K only, so λ
// scales; and the pencil as a whole, so λ does not).
TEST(Eigen, PathLaplacianEigenvaluesScaleWithK) {
  const Index n = 200;
  for (double scale : {1e8, 1e-8}) {
    const EigenResult scaled_K = smallest_eigenpairs(scale * path_laplacian(n), identity(n), 4);
    const EigenResult scaled_pencil = smallest_eigenpairs(scale * path_laplacian(n), scale * identity(n), 4);
    for (Index k = 1; k <= 4; ++k) {
      const double exact = path_eigenvalue(n, k);
      EXPECT_NEAR(scaled_K.eigenvalues[k - 1], scale * exact, 1e-10 * scale * exact) << scale;
      EXPECT_NEAR(scaled_pencil.eigenvalues[k - 1], exact, 1e-10 * exact) << scale;
    }
    // M-orthonormal: UᵀMU = I with M = scale·I.
    EXPECT_LE(max_deviation_from_identity(scale * scaled_pencil.eigenvectors.transpose() *
                                          scaled_pencil.eigenvectors),
              1e-10);
  }
}

// Δ on the unit sphere: eigenvalues l(l+1), multiplicity 2l+1. The first
// 16 are 0, 2 (×3), 6 (×5), 12 (×7). Measured discretisation error
// (relative to l(l+1); mean over the cluster / worst member; level 3: 642
// vertices, level 4: 2562):
//   l = 1: 4.1e-7 / 4.1e-7 → 2.8e-8 / 2.8e-8   (superconvergent: the
//          coordinate functions; ratio 14.6)
//   l = 2: 5.7e-3 / 5.7e-3 → 1.4e-3 / 1.4e-3   (ratio 3.99)
//   l = 3: 1.4e-2 / 1.6e-2 → 3.6e-3 / 4.1e-3   (ratio 3.98)
// The tolerances are ~1.5× the worst member. The icosahedral symmetry
// splits l = 3 into 3 + 4 exact copies: the deflated check must find all.
TEST(Eigen, SphereSpectrumIsLTimesLPlusOne) {
  const int first[] = {0, 1, 4, 9, 16};  // cluster l is [first[l], first[l+1])
  const double tolerance[2][4] = {{0, 1e-6, 8.5e-3, 2.5e-2}, {0, 1e-7, 2.1e-3, 6.2e-3}};
  double error[2][4] = {};
  for (int level : {3, 4}) {
    const Pencil& p = sphere_level(level);
    const EigenResult r = smallest_eigenpairs(p.K, p.M, 16);
    ASSERT_EQ(r.eigenvalues.size(), 16);
    EXPECT_EQ(r.factorization.method, Method::cholmod);
    EXPECT_TRUE(r.verified);
    EXPECT_LE(r.relative_residuals.maxCoeff(), 1e-10) << "level " << level;
    EXPECT_LE(max_deviation_from_identity(r.eigenvectors.transpose() * p.M * r.eigenvectors), 1e-10);
    // The constant: λ₀ = 0 up to roundoff of the stiffness.
    EXPECT_LE(std::abs(r.eigenvalues[0]), 1e-10) << "level " << level;
    for (int l = 1; l <= 3; ++l) {
      const double exact = l * (l + 1);
      const Eigen::VectorXd cluster = r.eigenvalues.segment(first[l], first[l + 1] - first[l]);
      ASSERT_EQ(cluster.size(), 2 * l + 1);
      error[level - 3][l] = std::abs(cluster.mean() - exact) / exact;
      const double worst = (cluster.array() - exact).abs().maxCoeff() / exact;
      std::printf("level %d  l %d  mean %.10f  relative error %.3e  worst member %.3e\n", level, l,
                  cluster.mean(), error[level - 3][l], worst);
      EXPECT_LE(worst, tolerance[level - 3][l]) << "level " << level << " l " << l;
    }
    std::printf("level %d: n = %d, factor %.4f s, solves %.4f s (%lld), total %.4f s, restarts %d, "
                "deflation rounds %d\n",
                level, static_cast<int>(p.K.rows()), r.factor_seconds, r.solve_seconds, r.operator_applications,
                r.total_seconds, r.iterations, r.deflation_rounds);
    if (level == 3) {  // all 16, copies included, against the dense generalized eigensolver
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(Eigen::MatrixXd(p.K),
                                                                            Eigen::MatrixXd(p.M));
      for (Index i = 1; i < 16; ++i)
        EXPECT_NEAR(r.eigenvalues[i], dense.eigenvalues()[i], 1e-10 * dense.eigenvalues()[i]) << "i = " << i;
    }
  }
  // Order 2 in h for l = 2, 3: halving h divides the error by about 4;
  // l = 1 converges faster (order ≈ 3.9 here).
  for (int l = 2; l <= 3; ++l) {
    const double ratio = error[0][l] / error[1][l];
    EXPECT_GT(ratio, 3.5) << "l = " << l;
    EXPECT_LT(ratio, 4.5) << "l = " << l;
  }
  EXPECT_GT(error[0][1] / error[1][1], 4.0);
}

// σ between λ₁₀ and λ₁₁ of the path: K − σM is indefinite, so it must be
// factored by UMFPACK (or LDLᵀ when asked), never CHOLMOD; the result is
// the eigenvalues nearest σ.
TEST(Eigen, InteriorShiftReturnsNearestWithoutCholmod) {
  const Index n = 200;
  const SparseMatrix K = path_laplacian(n);
  EigenOptions options;
  options.shift = 0.5 * (path_eigenvalue(n, 10) + path_eigenvalue(n, 11));
  for (Method method : {Method::automatic, Method::ldlt, Method::umfpack}) {
    options.method = method;
    const EigenResult r = smallest_eigenpairs(K, identity(n), 4, options);
    EXPECT_NE(r.factorization.method, Method::cholmod);
    EXPECT_EQ(r.factorization.method, method == Method::ldlt ? Method::ldlt : Method::umfpack);
    EXPECT_EQ(r.factorization.kind, MatrixKind::symmetric_indefinite);
    EXPECT_EQ(r.shift, *options.shift);
    EXPECT_EQ(r.count_below_shift, 2);
    EXPECT_EQ(r.count_above_shift, 2);
    EXPECT_TRUE(r.verified);
    for (Index k = 9; k <= 12; ++k)
      EXPECT_NEAR(r.eigenvalues[k - 9], path_eigenvalue(n, k), 1e-10 * path_eigenvalue(n, k)) << "k = " << k;
  }
  // On the sphere, σ = 3 lies between λ = 0, 2 and 6: the three nearest are
  // the l = 1 triple.
  const Pencil& p = sphere_level(3);
  options.shift = 3.0;
  options.method = Method::automatic;
  const EigenResult r = smallest_eigenpairs(p.K, p.M, 3, options);
  EXPECT_EQ(r.factorization.method, Method::umfpack);
  EXPECT_EQ(r.count_below_shift, 3);
  for (Index i = 0; i < 3; ++i) EXPECT_NEAR(r.eigenvalues[i], 2.0, 4e-3 * 2.0);
  // CHOLMOD cannot factor an indefinite matrix: refused up front.
  options.method = Method::cholmod;
  const std::string message = input_error_message([&] { smallest_eigenpairs(p.K, p.M, 3, options); });
  EXPECT_NE(message.find("cholmod"), std::string::npos) << message;
}

TEST(Eigen, BadArgumentsNameTheSizes) {
  const Index n = 50;
  const SparseMatrix K = path_laplacian(n), M = identity(n);
  for (Index count : {0, -1, 50, 60}) {
    const std::string message = input_error_message([&] { smallest_eigenpairs(K, M, count); });
    EXPECT_NE(message.find("count = " + std::to_string(count)), std::string::npos) << message;
    EXPECT_NE(message.find("n = 50"), std::string::npos) << message;
  }
  const std::string mismatch = input_error_message([&] { smallest_eigenpairs(K, identity(40), 3); });
  EXPECT_NE(mismatch.find("50 × 50"), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("40 × 40"), std::string::npos) << mismatch;
  EigenOptions options;
  options.ncv = 3;
  const std::string ncv = input_error_message([&] { smallest_eigenpairs(K, M, 3, options); });
  EXPECT_NE(ncv.find("ncv = 3"), std::string::npos) << ncv;

  SparseMatrix nan_K = K;
  nan_K.coeffRef(7, 7) = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = input_error_message([&] { smallest_eigenpairs(nan_K, M, 3); });
  EXPECT_NE(nan.find("(7, 7)"), std::string::npos) << nan;
  SparseMatrix asymmetric_M = M;
  asymmetric_M.coeffRef(0, 1) = 0.5;
  const std::string asymmetric = input_error_message([&] { smallest_eigenpairs(K, asymmetric_M, 3); });
  EXPECT_NE(asymmetric.find("symmetric"), std::string::npos) << asymmetric;
  SparseMatrix singular_M = M;
  singular_M.coeffRef(4, 4) = 0;
  const std::string singular = input_error_message([&] { smallest_eigenpairs(K, singular_M, 3); });
  EXPECT_NE(singular.find("M(4, 4)"), std::string::npos) << singular;
}

TEST(Eigen, NonConvergenceSaysWhatConverged) {
  const Pencil& p = sphere_level(3);
  EigenOptions options;
  options.max_iterations = 1;
  options.ncv = 17;
  options.tolerance = 1e-14;
  try {
    smallest_eigenpairs(p.K, p.M, 16, options);
    FAIL() << "no SolverError";
  } catch (const SolverError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("of 16 eigenpairs converged"), std::string::npos) << message;
    EXPECT_NE(message.find("max_iterations"), std::string::npos) << message;
  }
}
