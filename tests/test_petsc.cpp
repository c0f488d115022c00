// dec::petsc under MPI (ctest label mpi: run on 1 and 2 ranks): the
// layout owns every simplex once; d_k, ⋆_k and the stiffness matrices
// assembled per partition equal the serial ones entry by entry; the
// Dirichlet Poisson solve with CG + BoomerAMG equals the serial reduced
// system's solution; SLEPc's eigenpairs equal the dense spectrum. The same binary, the same answers, on any number of
// ranks.

#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/petsc.hpp>
#include <dec/whitney.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <cmath>

namespace dec {
namespace {

using petsc::Assembly;
using petsc::Layout;
using petsc::Matrix;
using petsc::Partitioner;

int world_size() {
  int s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

// The owned rows of a PETSc matrix against the serial matrix S (complex
// numbering), entry by entry: the largest difference relative to S's
// largest entry; every rank checks its rows and the maximum is shared.
double difference(const Layout& L, int row_degree, int column_degree, const Matrix& A, const SparseMatrix& S) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> serial = S;
  // PETSc index → complex id, per degree.
  std::vector<Index> row_of(static_cast<std::size_t>(S.rows())), column_of(static_cast<std::size_t>(S.cols()));
  for (Index i = 0; i < S.rows(); ++i) row_of[static_cast<std::size_t>(L.global(row_degree)[i])] = i;
  for (Index i = 0; i < S.cols(); ++i) column_of[static_cast<std::size_t>(L.global(column_degree)[i])] = i;
  double worst = 0;
  PetscInt entries = 0;
  for (PetscInt r = L.begin(row_degree); r < L.end(row_degree); ++r) {
    const Index row = row_of[static_cast<std::size_t>(r)];
    PetscInt count;
    const PetscInt* cols;
    const PetscScalar* values;
    MatGetRow(A.get(), r, &count, &cols, &values);
    Eigen::VectorXd got = Eigen::VectorXd::Zero(S.cols());
    for (PetscInt j = 0; j < count; ++j) got[column_of[static_cast<std::size_t>(cols[j])]] += values[j];
    entries += count;
    MatRestoreRow(A.get(), r, &count, &cols, &values);
    Eigen::VectorXd want = Eigen::VectorXd::Zero(S.cols());
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(serial, row); it; ++it)
      want[it.col()] = it.value();
    worst = std::max(worst, (got - want).cwiseAbs().maxCoeff());
  }
  double all = 0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  const double scale = std::max(1e-300, Eigen::MatrixXd(S).cwiseAbs().maxCoeff());
  return all / scale;
}

// The serial reference: A_II x_I = b_I − A_IB g by a sparse Cholesky
// (LDLᵀ) factorisation, x_B = g; the full vector.
Eigen::VectorXd serial_dirichlet(const SparseMatrix& S, const Eigen::VectorXd& b, const std::vector<Index>& constrained,
                                 const Eigen::VectorXd& g) {
  const Index N = S.rows();
  std::vector<char> fixed(static_cast<std::size_t>(N), 0);
  for (Index c : constrained) fixed[static_cast<std::size_t>(c)] = 1;
  std::vector<Index> free, position(static_cast<std::size_t>(N), -1);
  for (Index v = 0; v < N; ++v)
    if (!fixed[static_cast<std::size_t>(v)])
      position[static_cast<std::size_t>(v)] = static_cast<Index>(free.size()), free.push_back(v);
  Eigen::VectorXd full = Eigen::VectorXd::Zero(N);
  for (std::size_t i = 0; i < constrained.size(); ++i) full[constrained[i]] = g[static_cast<Index>(i)];
  const Eigen::VectorXd lifted = b - S * full;
  std::vector<Eigen::Triplet<double>> entries;
  for (Index c = 0; c < S.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(S, c); it; ++it) {
      const Index i = position[static_cast<std::size_t>(it.row())], j = position[static_cast<std::size_t>(it.col())];
      if (i >= 0 && j >= 0) entries.emplace_back(i, j, it.value());
    }
  SparseMatrix reduced(static_cast<Index>(free.size()), static_cast<Index>(free.size()));
  reduced.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd rhs(static_cast<Index>(free.size()));
  for (std::size_t i = 0; i < free.size(); ++i) rhs[static_cast<Index>(i)] = lifted[free[i]];
  const Eigen::VectorXd interior = Eigen::SimplicialLDLT<SparseMatrix>(reduced).solve(rhs);
  for (std::size_t i = 0; i < free.size(); ++i) full[free[i]] = interior[static_cast<Index>(i)];
  return full;
}

std::vector<Mesh> meshes() {
  return {test::jittered(kuhn_grid(2, 6), 1.0 / 6, 3), test::jittered(kuhn_grid(3, 3), 1.0 / 3, 4)};
}

TEST(PetscLayout, OwnsEverySimplexOnceWithContiguousRanges) {
  for (const Mesh& m : meshes())
    for (Partitioner p : {Partitioner::ptscotch, Partitioner::blocks}) {
      const SimplicialComplex K = m.complex();
      const Layout L(K, PETSC_COMM_WORLD, p);
      for (int k = 0; k <= K.dimension(); ++k) {
        // Every PETSc index is used once, and this rank's are its range.
        std::vector<int> seen(static_cast<std::size_t>(K.num_simplices(k)), 0);
        PetscInt mine = 0;
        for (Index i = 0; i < K.num_simplices(k); ++i) {
          ++seen[static_cast<std::size_t>(L.global(k)[i])];
          if (L.owner(k)[i] == L.rank()) {
            ++mine;
            EXPECT_GE(L.global(k)[i], L.begin(k));
            EXPECT_LT(L.global(k)[i], L.end(k));
          }
        }
        EXPECT_EQ(mine, L.end(k) - L.begin(k));
        EXPECT_EQ(*std::min_element(seen.begin(), seen.end()), 1);
        EXPECT_EQ(*std::max_element(seen.begin(), seen.end()), 1);
        PetscInt total = 0;
        MPI_Allreduce(&mine, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
        EXPECT_EQ(total, K.num_simplices(k));
      }
      // Each rank gets top simplices when there are enough of them.
      const Index own = static_cast<Index>(L.own_top().size());
      EXPECT_GT(own, 0) << "rank " << L.rank() << " of " << world_size();
    }
}

TEST(PetscAssembly, EqualsTheSerialOperatorsEntryByEntry) {
  for (const Mesh& m : meshes()) {
    const SimplicialComplex K = m.complex();
    const Geometry G(K);
    const Layout L(K);
    const Assembly A(G, L);
    const int n = K.dimension();
    for (int k = 0; k < n; ++k)
      EXPECT_EQ(difference(L, k + 1, k, A.exterior_derivative(k), K.coboundary(k)), 0.0) << "d" << k;
    for (int k = 0; k <= n; ++k)
    {
      EXPECT_LT(difference(L, k, k, A.hodge_star_matrix(k), G.hodge_star_matrix(k)), 1e-13) << "star" << k;
      EXPECT_LT(difference(L, k, k, A.whitney_mass(k), whitney_mass_matrix(G, k)), 1e-13) << "Whitney star" << k;
    }
    EXPECT_LT(difference(L, 0, 0, A.stiffness(0), G.weak_laplacian(0)), 1e-13);
    const SparseMatrix curl = SparseMatrix(K.coboundary(1).transpose()) * G.hodge_star_matrix(2) * K.coboundary(1);
    EXPECT_LT(difference(L, 1, 1, A.stiffness(1), curl), 1e-13);
    // A matrix assembled serially, distributed by rows: the same bits.
    EXPECT_EQ(difference(L, 0, 0, L.distribute(0, G.weak_laplacian(0)), G.weak_laplacian(0)), 0.0);
    // A cochain there and back.
    const Eigen::VectorXd x = test::random_cochain(K, 1, 5);
    const petsc::Vector v = A.vector(1, x);
    EXPECT_EQ(A.gather(1, v.get()), x);
  }
}

// −Δu = f on a jittered box, u = x² + y z on the boundary: the PETSc solve
// (CG + BoomerAMG, rtol 1e-12) against the serial reduced system solved
// by a Cholesky factorisation: equal to 1e-10 relative.
TEST(PetscSolve, DirichletPoissonEqualsTheSerialSolution) {
  const SimplicialComplex K = test::jittered(box(6), 1.0 / 6, 8).complex();
  const Geometry G(K);
  const Layout L(K);
  const Assembly A(G, L);
  const SparseMatrix S = G.weak_laplacian(0);
  std::vector<Index> constrained;
  for (Index v = 0; v < K.num_vertices(); ++v)
    if (K.on_boundary(0)[v]) constrained.push_back(v);
  Eigen::VectorXd g(static_cast<Index>(constrained.size())), f(K.num_vertices());
  for (std::size_t i = 0; i < constrained.size(); ++i) {
    const auto p = K.positions().row(constrained[i]);
    g[static_cast<Index>(i)] = p[0] * p[0] + p[1] * p[2];
  }
  for (Index v = 0; v < K.num_vertices(); ++v) f[v] = -2.0 + std::sin(3 * K.positions()(v, 0));
  const Eigen::VectorXd b = G.hodge_star(0).cwiseProduct(f);
  const Eigen::VectorXd full = serial_dirichlet(S, b, constrained, g);

  petsc::SolveOptions options;
  options.relative_tolerance = 1e-13;
  const petsc::SolveReport r = petsc::solve_dirichlet(L, 0, A.stiffness(0), b, constrained, g, options);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT(r.relative_residual, 1e-11);
  EXPECT_LT((r.x - full).cwiseAbs().maxCoeff(), 1e-10 * full.cwiseAbs().maxCoeff())
      << r.iterations << " iterations, " << r.reason;
  EXPECT_LT(r.iterations, 40) << "BoomerAMG on a 1,296-tetrahedron box";
  for (std::size_t i = 0; i < constrained.size(); ++i) EXPECT_EQ(r.x[constrained[i]], g[static_cast<Index>(i)]);
}

// curl curl E + E = f with E × n = g on the boundary (box(6), the Whitney
// mass): CG + hypre AMS against the serial Cholesky solution of the
// reduced system, to 1e-9 relative.
TEST(PetscSolve, CurlCurlWithAmsEqualsTheSerialSolution) {
  const SimplicialComplex K = box(6).complex();
  const Geometry G(K);
  const Layout L(K);
  const SparseMatrix S =
      SparseMatrix(SparseMatrix(K.coboundary(1).transpose()) * G.hodge_star_matrix(2) * K.coboundary(1)) +
      whitney_mass_matrix(G, 1);
  std::vector<Index> constrained;
  for (Index e = 0; e < K.num_simplices(1); ++e)
    if (K.on_boundary(1)[e]) constrained.push_back(e);
  Eigen::VectorXd g(static_cast<Index>(constrained.size()));
  for (std::size_t i = 0; i < constrained.size(); ++i) g[static_cast<Index>(i)] = std::cos(static_cast<double>(i));
  const Eigen::VectorXd b = whitney_mass_matrix(G, 1) * test::random_cochain(K, 1, 9);
  const Eigen::VectorXd full = serial_dirichlet(S, b, constrained, g);

  petsc::SolveOptions options;
  options.preconditioner = "ams";
  options.relative_tolerance = 1e-12;
  const petsc::SolveReport r = petsc::solve_dirichlet(L, 1, L.distribute(1, S), b, constrained, g, options);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT((r.x - full).cwiseAbs().maxCoeff(), 1e-9 * full.cwiseAbs().maxCoeff()) << r.iterations << " iterations";
  EXPECT_LT(r.iterations, 40) << "AMS on box(6)";
  std::printf("curl-curl + mass, box(6), %d rank(s): %d AMS iterations\n", L.size(), static_cast<int>(r.iterations));
}

// MUMPS's inertia of an indefinite shifted Laplacian equals the count of
// its dense eigenvalues below and above zero (exact integers), on one
// process and factored by all ranks together.
TEST(PetscInertia, CountsTheDenseSpectrumExactly) {
  const SimplicialComplex K = test::jittered(kuhn_grid(2, 8), 1.0 / 8, 6).complex();
  const Geometry G(K);
  const SparseMatrix W = G.weak_laplacian(0);
  SparseMatrix I(W.rows(), W.cols());
  I.setIdentity();
  const Eigen::VectorXd spectrum = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(W)).eigenvalues();
  for (double shift : {0.37, 5.3, 41.0})
    for (const MPI_Comm comm : {MPI_COMM_NULL, PETSC_COMM_WORLD}) {  // this process alone, all ranks together
      const SparseMatrix A = W - shift * I;
      const Eigen::VectorXd shifted = spectrum.array() - shift;
      const petsc::Inertia in = petsc::symmetric_inertia(A, comm);
      EXPECT_EQ(in.negative, (shifted.array() < 0).count()) << shift;
      EXPECT_EQ(in.positive, (shifted.array() > 0).count()) << shift;
      EXPECT_EQ(in.zero, 0) << shift;
      EXPECT_GT(in.factor_entries, 0);
    }
  test::expect_input_error([&] { petsc::symmetric_inertia(SparseMatrix(2, 3)); }, {"symmetric_inertia", "not square"});
}

TEST(PetscSolve, BadInputIsRefusedByName) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex();
  const Geometry G(K);
  const Layout L(K);
  const Assembly A(G, L);
  petsc::SolveOptions options;
  options.preconditioner = "magic";
  const Eigen::VectorXd b = Eigen::VectorXd::Zero(K.num_vertices());
  test::expect_input_error(
      [&] { petsc::solve_dirichlet(L, 0, A.stiffness(0), b, {0}, Eigen::VectorXd::Zero(1), options); },
      {"preconditioner", "magic"});
  test::expect_input_error([&] { petsc::solve_dirichlet(L, 0, A.stiffness(0), b, {99}, Eigen::VectorXd::Zero(1)); },
                           {"constrained index 99"});
  test::expect_input_error([&] { A.vector(0, Eigen::VectorXd::Zero(2)); }, {"2 values for 9 0-simplices"});
  test::expect_input_error([&] { L.distribute(0, SparseMatrix(3, 3)); }, {"distribute", "3 x 3", "not 9 x 9"});
  options.preconditioner = "ams";
  test::expect_input_error(
      [&] { petsc::solve_dirichlet(L, 0, A.stiffness(0), b, {0}, Eigen::VectorXd::Zero(1), options); },
      {"ams", "1-forms"});
}

// Rows and columns of A at the given indices.
SparseMatrix restricted(const SparseMatrix& A, const std::vector<Index>& rows, const std::vector<Index>& cols) {
  std::vector<Index> row_of(static_cast<std::size_t>(A.rows()), -1), col_of(static_cast<std::size_t>(A.cols()), -1);
  for (std::size_t i = 0; i < rows.size(); ++i) row_of[static_cast<std::size_t>(rows[i])] = static_cast<Index>(i);
  for (std::size_t i = 0; i < cols.size(); ++i) col_of[static_cast<std::size_t>(cols[i])] = static_cast<Index>(i);
  std::vector<Eigen::Triplet<double>> entries;
  for (Index c = 0; c < A.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
      const Index r = row_of[static_cast<std::size_t>(it.row())], k = col_of[static_cast<std::size_t>(it.col())];
      if (r >= 0 && k >= 0) entries.emplace_back(r, k, it.value());
    }
  SparseMatrix R(static_cast<Index>(rows.size()), static_cast<Index>(cols.size()));
  R.setFromTriplets(entries.begin(), entries.end());
  return R;
}

// ‖UᵀMU − I‖max: the returned vectors' M-orthonormality.
double orthonormality(const Eigen::MatrixXd& U, const SparseMatrix& M) {
  return (U.transpose() * (M * U) - Eigen::MatrixXd::Identity(U.cols(), U.cols())).cwiseAbs().maxCoeff();
}

// SLEPc's Krylov–Schur (shift-and-invert, MUMPS) against the dense
// generalized spectrum of the cotan Laplacian with the Whitney mass on a
// symmetric grid (the cube's Kuhn grid, symmetric under the permutations
// of the axes: double eigenvalues, which one Krylov run from one vector
// sees one copy at a time): below the spectrum
// and inside it, the same values to 1e-10 of the largest returned, every
// copy of each multiple eigenvalue, and K − σM factored once for the run
// and all its deflated checks.
TEST(PetscEigen, PairsNearTheShiftEqualTheDenseSpectrum) {
  const SimplicialComplex K = kuhn_grid(3, 4).complex();
  const Geometry G(K);
  const SparseMatrix W = G.weak_laplacian(0), M = whitney_mass_matrix(G, 0);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(W), Eigen::MatrixXd(M)};
  const Eigen::VectorXd& spectrum = dense.eigenvalues();
  const Index count = 12;
  int repeated = 0;
  for (Index i = 1; i < count; ++i) repeated += spectrum[i] - spectrum[i - 1] < 1e-9 * spectrum[count - 1];
  ASSERT_GE(repeated, 3) << "the test needs multiple eigenvalues among the first " << count;
  for (const double shift : {-0.1, 0.5 * (spectrum[20] + spectrum[21])}) {
    petsc::EigenOptions options;
    options.shift = shift;
    const petsc::EigenReport r = petsc::eigenpairs(W, M, count, options);
    // The dense values nearest σ, ascending.
    std::vector<double> nearest(spectrum.data(), spectrum.data() + spectrum.size());
    std::stable_sort(nearest.begin(), nearest.end(),
                     [&](double a, double b) { return std::abs(a - shift) < std::abs(b - shift); });
    nearest.resize(count);
    std::sort(nearest.begin(), nearest.end());
    ASSERT_EQ(r.eigenvalues.size(), count);
    const double scale = r.eigenvalues.cwiseAbs().maxCoeff();
    for (Index j = 0; j < count; ++j)
      EXPECT_NEAR(r.eigenvalues[j], nearest[static_cast<std::size_t>(j)], 1e-10 * scale)
          << "σ = " << shift << ", pair " << j;
    EXPECT_LT(orthonormality(r.eigenvectors, M), 1e-10);
    EXPECT_LT(r.relative_residuals.maxCoeff(), 1e-10);
    EXPECT_TRUE(r.verified) << r.deflation_rounds << " deflated runs";
    EXPECT_EQ(r.factorizations, 1) << "the deflated checks refactored K − σM";
    // One rank, SPD (σ < 0): CHOLMOD; else MUMPS's LDLᵀ.
    EXPECT_EQ(r.factorization, world_size() == 1 && shift < 0 ? "cholmod" : "mumps") << "σ = " << shift;
    EXPECT_EQ(r.ranks, world_size());
    std::printf("eigenpairs, σ = %.3g, %d rank(s): %d restarts, %lld solves, %d deflated runs\n", shift, r.ranks,
                r.restarts, r.operator_applications, r.deflation_rounds);
  }
}

// With the divergence constraint (a cavity's curl-curl pencil on the
// interior edges of a box, the Whitney 1- and 2-form masses): the
// eigenvalues are the pencil's nonzero ones (the dense spectrum less its
// #interior-vertices zeros), the vectors M-orthogonal to every gradient.
TEST(PetscEigen, ConstrainedPairsAreTheNonzeroSpectrum) {
  const SimplicialComplex K = test::jittered(box(3), 1.0 / 3, 4).complex();
  const Geometry G(K);
  std::vector<Index> edges, vertices;
  for (Index e = 0; e < K.num_simplices(1); ++e)
    if (!K.on_boundary(1)[e]) edges.push_back(e);
  for (Index v = 0; v < K.num_vertices(); ++v)
    if (!K.on_boundary(0)[v]) vertices.push_back(v);
  const SparseMatrix d1 = K.coboundary(1);
  const SparseMatrix curl_curl = SparseMatrix(d1.transpose()) * whitney_mass_matrix(G, 2) * d1;
  const SparseMatrix S = restricted(curl_curl, edges, edges), M = restricted(whitney_mass_matrix(G, 1), edges, edges);
  const SparseMatrix D = restricted(K.coboundary(0), edges, vertices);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(S), Eigen::MatrixXd(M)};
  const Eigen::VectorXd& spectrum = dense.eigenvalues();
  const Index zeros = static_cast<Index>(vertices.size());  // a contractible box: b_2 = 0
  ASSERT_LT(std::abs(spectrum[zeros - 1]), 1e-8 * spectrum[zeros]) << "the gradients are the null space";
  const Index count = 8;
  petsc::EigenOptions options;
  options.shift = -0.01 * spectrum[zeros];
  options.constraint = &D;
  const petsc::EigenReport r = petsc::eigenpairs(S, M, count, options);
  for (Index j = 0; j < count; ++j)
    EXPECT_NEAR(r.eigenvalues[j], spectrum[zeros + j], 1e-10 * spectrum[zeros + count - 1]) << "pair " << j;
  EXPECT_LT(orthonormality(r.eigenvectors, M), 1e-10);
  EXPECT_LT((Eigen::MatrixXd(D.transpose()) * (M * r.eigenvectors)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(r.verified);
  EXPECT_GT(r.projector_seconds, 0);
  // Without the constraint the gradients come first (ω² = 0).
  options.constraint = nullptr;
  options.max_deflation_rounds = 0;
  const petsc::EigenReport free = petsc::eigenpairs(S, M, 2, options);
  EXPECT_LT(free.eigenvalues.cwiseAbs().maxCoeff(), 1e-8 * spectrum[zeros]);
}

TEST(PetscEigen, BadInputIsRefusedByName) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex();
  const Geometry G(K);
  const SparseMatrix W = G.weak_laplacian(0), M = whitney_mass_matrix(G, 0);
  petsc::EigenOptions options;
  test::expect_input_error([&] { petsc::eigenpairs(W, M, 9, options); }, {"eigenpairs", "count = 9", "n = 9"});
  test::expect_input_error([&] { petsc::eigenpairs(W, SparseMatrix(3, 3), 2, options); }, {"same size"});
  options.ncv = 3;
  test::expect_input_error([&] { petsc::eigenpairs(W, M, 4, options); }, {"ncv = 3"});
  options.ncv = 0;
  options.shift = std::nan("");
  test::expect_input_error([&] { petsc::eigenpairs(W, M, 2, options); }, {"shift", "finite"});
  options.shift = -1;
  const SparseMatrix D(4, 2);
  options.constraint = &D;
  test::expect_input_error([&] { petsc::eigenpairs(W, M, 2, options); }, {"constraint has 4 rows"});
}

}  // namespace
}  // namespace dec

// PETSc around GoogleTest; a failure on any rank fails every rank.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  dec::petsc::Session session(&argc, &argv);
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  return any;
}
