// DEC operators assembled per partition, PETSc solvers (petsc.hpp).

#include "support.hpp"

#include <slepcsys.h>

#include <dec/error.hpp>
#include <dec/flat.hpp>
#include <dec/whitney.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <sstream>

namespace dec::petsc {
namespace detail {

void check(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw Error(std::string("PETSc: ") + what + " failed: " + (text ? text : "error " + std::to_string(code)));
}

PetscInt to_petsc(Index i) {
  if (i > static_cast<Index>(std::numeric_limits<PetscInt>::max()))
    throw InputError("PETSc: " + std::to_string(i) + " is beyond this PETSc's index type (" +
                     std::to_string(sizeof(PetscInt) * 8) + "-bit indices)");
  return static_cast<PetscInt>(i);
}

namespace {

// This rank's contiguous block [begin, end) of n rows (PETSc's split).
struct Block {
  PetscInt begin = 0, end = 0;
  PetscInt size() const { return end - begin; }
};

Block block_of(MPI_Comm comm, Index n) {
  PetscInt local = PETSC_DECIDE, global = to_petsc(n);
  check(PetscSplitOwnership(comm, &local, &global), "PetscSplitOwnership");
  PetscInt end = 0;
  MPI_Scan(&local, &end, 1, MPIU_INT, MPI_SUM, comm);
  return {end - local, end};
}

// A matrix every rank holds whole as MPIAIJ: each rank inserts its block
// of rows, preallocated exactly.
}  // namespace

Matrix distributed(const SparseMatrix& A, MPI_Comm comm) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R = A;
  const Block rows = block_of(comm, R.rows()), cols = block_of(comm, R.cols());
  std::vector<PetscInt> diagonal(static_cast<std::size_t>(rows.size()), 0), off(diagonal);
  for (PetscInt r = rows.begin; r < rows.end; ++r)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, r); it; ++it)
      ++(it.col() >= cols.begin && it.col() < cols.end ? diagonal : off)[static_cast<std::size_t>(r - rows.begin)];
  Mat X;
  check(MatCreate(comm, &X), "MatCreate");
  Matrix result(X);
  check(MatSetSizes(X, rows.size(), cols.size(), to_petsc(R.rows()), to_petsc(R.cols())), "MatSetSizes");
  check(MatSetType(X, MATAIJ), "MatSetType");
  std::vector<PetscInt> all(diagonal);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] += off[i];
  check(MatSeqAIJSetPreallocation(X, 0, all.data()), "MatSeqAIJSetPreallocation");
  check(MatMPIAIJSetPreallocation(X, 0, diagonal.data(), 0, off.data()), "MatMPIAIJSetPreallocation");
  std::vector<PetscInt> index;
  std::vector<PetscScalar> value;
  for (PetscInt r = rows.begin; r < rows.end; ++r) {
    index.clear(), value.clear();
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, r); it; ++it)
      index.push_back(static_cast<PetscInt>(it.col())), value.push_back(it.value());
    check(MatSetValues(X, 1, &r, static_cast<PetscInt>(index.size()), index.data(), value.data(), INSERT_VALUES),
          "MatSetValues");
  }
  check(MatAssemblyBegin(X, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(X, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  return result;
}

}  // namespace detail

namespace {

using detail::check;
using detail::to_petsc;

// The rank of each top simplex: PT-Scotch on the facet-adjacency graph of
// an initial block distribution, gathered to every rank.
Eigen::VectorXi partition(const SimplicialComplex& K, MPI_Comm comm, int size, Partitioner partitioner) {
  const Index T = K.num_top_simplices();
  Eigen::VectorXi owner(T);
  const auto block_of = [&](Index t) { return static_cast<int>((t * size) / std::max<Index>(T, 1)); };
  for (Index t = 0; t < T; ++t) owner[t] = block_of(t);
  if (size == 1 || partitioner == Partitioner::blocks || K.dimension() < 1) return owner;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // This rank's initial rows [t0, t1) and their neighbours through facets.
  Index t0 = 0;
  while (t0 < T && block_of(t0) < rank) ++t0;
  Index t1 = t0;
  while (t1 < T && block_of(t1) == rank) ++t1;
  const int n = K.dimension();
  const IndexMatrixView facets = K.top_simplex_faces(n - 1);
  std::vector<Index> first(static_cast<std::size_t>(K.num_simplices(n - 1)), -1),
      second(static_cast<std::size_t>(K.num_simplices(n - 1)), -1);
  for (Index t = 0; t < T; ++t)
    for (Index c = 0; c < facets.cols(); ++c) {
      const auto f = static_cast<std::size_t>(facets(t, c));
      (first[f] < 0 ? first[f] : second[f]) = t;
    }
  PetscInt *ia = nullptr, *ja = nullptr;
  const Index rows = t1 - t0;
  check(PetscMalloc1(rows + 1, &ia), "PetscMalloc1");
  std::vector<PetscInt> adjacency;
  ia[0] = 0;
  for (Index t = t0; t < t1; ++t) {
    for (Index c = 0; c < facets.cols(); ++c) {
      const auto f = static_cast<std::size_t>(facets(t, c));
      const Index other = first[f] == t ? second[f] : first[f];
      if (other >= 0 && other != t) adjacency.push_back(to_petsc(other));
    }
    std::sort(adjacency.begin() + ia[t - t0], adjacency.end());  // MPIAdj wants sorted rows
    ia[t - t0 + 1] = static_cast<PetscInt>(adjacency.size());
  }
  check(PetscMalloc1(std::max<std::size_t>(adjacency.size(), 1), &ja), "PetscMalloc1");
  std::copy(adjacency.begin(), adjacency.end(), ja);
  Mat graph;
  check(MatCreateMPIAdj(comm, to_petsc(rows), to_petsc(T), ia, ja, nullptr, &graph), "MatCreateMPIAdj");
  MatPartitioning part;
  check(MatPartitioningCreate(comm, &part), "MatPartitioningCreate");
  check(MatPartitioningSetAdjacency(part, graph), "MatPartitioningSetAdjacency");
  check(MatPartitioningSetType(part, MATPARTITIONINGPTSCOTCH), "MatPartitioningSetType(ptscotch)");
  IS local, all;
  check(MatPartitioningApply(part, &local), "MatPartitioningApply");
  check(ISAllGather(local, &all), "ISAllGather");
  const PetscInt* parts = nullptr;
  check(ISGetIndices(all, &parts), "ISGetIndices");
  for (Index t = 0; t < T; ++t) owner[t] = static_cast<int>(parts[t]);
  check(ISRestoreIndices(all, &parts), "ISRestoreIndices");
  ISDestroy(&all);
  ISDestroy(&local);
  MatPartitioningDestroy(&part);
  MatDestroy(&graph);  // frees ia, ja
  return owner;
}

// A square or rectangular MPIAIJ matrix on the layout's rows of degree
// `row_degree` and columns of degree `column_degree`, preallocated from
// the per-row counts of the locally added entries (upper bounds).
Mat create_matrix(const Layout& L, int row_degree, int column_degree, PetscInt diagonal_nonzeros,
                  PetscInt off_diagonal_nonzeros) {
  Mat A;
  const SimplicialComplex& K = L.complex();
  check(MatCreate(L.comm(), &A), "MatCreate");
  check(MatSetSizes(A, L.end(row_degree) - L.begin(row_degree), L.end(column_degree) - L.begin(column_degree),
                    to_petsc(K.num_simplices(row_degree)), to_petsc(K.num_simplices(column_degree))),
        "MatSetSizes");
  check(MatSetType(A, MATAIJ), "MatSetType");
  check(MatSeqAIJSetPreallocation(A, diagonal_nonzeros + off_diagonal_nonzeros, nullptr), "MatSeqAIJSetPreallocation");
  check(MatMPIAIJSetPreallocation(A, diagonal_nonzeros, nullptr, off_diagonal_nonzeros, nullptr),
        "MatMPIAIJSetPreallocation");
  // Bounds, not exact counts: a new entry beyond them is allowed (slower).
  check(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
  return A;
}

void assemble(Mat A) {
  check(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
}

// The rank as a launcher (mpirun, mpiexec, srun with PMI) sets it in the
// environment of the processes it starts.
constexpr const char* launcher_rank_variables[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"};

bool launched() {
  for (const char* name : launcher_rank_variables)
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace

void initialize_once() {
  PetscBool done = PETSC_FALSE;
  SlepcInitialized(&done);
  if (done) return;
  // A process that no launcher started (no mpirun) runs as an isolated
  // MPI singleton: OpenMPI then starts no helper daemon and no PMIx
  // shared-memory store, which under a file-size limit (a full disk)
  // aborted MPI_Init and printed a dozen lines. The user's setting wins.
  if (!launched()) setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  // SLEPc's initialisation initialises PETSc too (unless it already was)
  // and registers the eigensolvers.
  check(SlepcInitializeNoArguments(), "SlepcInitializeNoArguments");
  // Errors come back as codes and leave as one Error each, without
  // PETSc's traceback on stderr (a CLI prints one line).
  check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  std::atexit([] { SlepcFinalize(); });
}

int launch_rank() {
  PetscBool done = PETSC_FALSE;
  PetscInitialized(&done);
  if (done) {
    int r = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &r);
    return r;
  }
  for (const char* name : launcher_rank_variables)
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}

Session::Session(int* argc, char*** argv) { check(SlepcInitialize(argc, argv, nullptr, nullptr), "SlepcInitialize"); }
Session::~Session() { SlepcFinalize(); }
int Session::rank() const {
  int r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}
int Session::size() const {
  int s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

Matrix::~Matrix() {
  if (m_) MatDestroy(&m_);
}
Matrix& Matrix::operator=(Matrix&& o) noexcept {
  if (this != &o) {
    if (m_) MatDestroy(&m_);
    m_ = o.m_, o.m_ = nullptr;
  }
  return *this;
}
Vector::~Vector() {
  if (v_) VecDestroy(&v_);
}
Vector& Vector::operator=(Vector&& o) noexcept {
  if (this != &o) {
    if (v_) VecDestroy(&v_);
    v_ = o.v_, o.v_ = nullptr;
  }
  return *this;
}

Layout::Layout(const SimplicialComplex& K, MPI_Comm comm, Partitioner partitioner) : complex_(&K), comm_(comm) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  const int n = K.dimension();
  top_owner_ = partition(K, comm, size_, partitioner);
  for (Index t = 0; t < K.num_top_simplices(); ++t)
    if (top_owner_[t] == rank_) own_top_.push_back(t);
  owner_.resize(static_cast<std::size_t>(n + 1));
  global_.resize(static_cast<std::size_t>(n + 1));
  begin_.resize(static_cast<std::size_t>(n + 1));
  end_.resize(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) {
    Eigen::VectorXi& owner = owner_[static_cast<std::size_t>(k)];
    owner = Eigen::VectorXi::Constant(K.num_simplices(k), -1);
    // The lowest-numbered top simplex containing each k-simplex.
    const IndexMatrixView faces = K.top_simplex_faces(k);
    for (Index t = 0; t < faces.rows(); ++t)
      for (Index c = 0; c < faces.cols(); ++c) {
        int& o = owner[faces(t, c)];
        if (o < 0) o = top_owner_[t];
      }
    // PETSc numbering: by rank, then in complex order.
    std::vector<PetscInt> count(static_cast<std::size_t>(size_) + 1, 0);
    for (Index i = 0; i < owner.size(); ++i) ++count[static_cast<std::size_t>(owner[i]) + 1];
    for (int r = 0; r < size_; ++r) count[static_cast<std::size_t>(r) + 1] += count[static_cast<std::size_t>(r)];
    begin_[static_cast<std::size_t>(k)] = count[static_cast<std::size_t>(rank_)];
    end_[static_cast<std::size_t>(k)] = count[static_cast<std::size_t>(rank_) + 1];
    Eigen::VectorXi& global = global_[static_cast<std::size_t>(k)];
    global.resize(owner.size());
    for (Index i = 0; i < owner.size(); ++i) global[i] = static_cast<int>(count[static_cast<std::size_t>(owner[i])]++);
  }
}

Assembly::Assembly(const Geometry& geometry, const Layout& layout) : geometry_(&geometry), layout_(&layout) {
  if (&geometry.complex() != &layout.complex())
    throw InputError("petsc::Assembly: the geometry and the layout are of different complexes");
}

namespace {

// d_k on the layout: each rank inserts the rows it owns.
Matrix coboundary_matrix(const Layout& L, int k) {
  const SimplicialComplex& K = L.complex();
  if (k < 0 || k >= K.dimension()) throw InputError("petsc::exterior_derivative: degree " + std::to_string(k));
  Matrix A(create_matrix(L, k + 1, k, k + 2, k + 2));
  const Eigen::VectorXi &rows = L.global(k + 1), &cols = L.global(k), &owner = L.owner(k + 1);
  const Eigen::SparseMatrix<double, Eigen::RowMajor> dr = K.coboundary(k);
  for (Index r = 0; r < dr.rows(); ++r) {
    if (owner[r] != L.rank()) continue;
    const PetscInt row = rows[r];
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(dr, r); it; ++it) {
      const PetscInt col = cols[it.col()];
      const PetscScalar value = it.value();
      check(MatSetValues(A.get(), 1, &row, 1, &col, &value, INSERT_VALUES), "MatSetValues");
    }
  }
  assemble(A.get());
  return A;
}

}  // namespace

Matrix Assembly::exterior_derivative(int k) const { return coboundary_matrix(*layout_, k); }

Vector Assembly::hodge_star(int k) const {
  const SimplicialComplex& K = layout_->complex();
  if (k < 0 || k > K.dimension()) throw InputError("petsc::hodge_star: degree " + std::to_string(k));
  const std::vector<Index>& own = layout_->own_top();
  const Eigen::MatrixXd pieces = dual_pieces(*geometry_, k, own);  // a row per owned top simplex
  const Eigen::VectorXd& volume = geometry_->volume(k);
  const IndexMatrixView faces = K.top_simplex_faces(k);
  const Eigen::VectorXi& global = layout_->global(k);
  Vec v;
  check(VecCreateMPI(layout_->comm(), layout_->end(k) - layout_->begin(k), to_petsc(K.num_simplices(k)), &v),
        "VecCreateMPI");
  Vector star(v);
  check(VecSet(v, 0.0), "VecSet");
  for (std::size_t i = 0; i < own.size(); ++i)
    for (Index c = 0; c < faces.cols(); ++c) {
      const Index f = faces(own[i], c);
      const PetscInt row = global[f];
      const PetscScalar value = pieces(static_cast<Index>(i), c) / volume[f];
      check(VecSetValues(v, 1, &row, &value, ADD_VALUES), "VecSetValues");
    }
  check(VecAssemblyBegin(v), "VecAssemblyBegin");
  check(VecAssemblyEnd(v), "VecAssemblyEnd");
  return star;
}

Matrix Assembly::hodge_star_matrix(int k) const {
  const Vector star = hodge_star(k);
  Matrix A(create_matrix(*layout_, k, k, 1, 0));
  check(MatDiagonalSet(A.get(), star.get(), INSERT_VALUES), "MatDiagonalSet");
  assemble(A.get());
  return A;
}

Matrix Assembly::whitney_mass(int k) const {
  const SimplicialComplex& K = layout_->complex();
  if (k < 0 || k > K.dimension()) throw InputError("petsc::whitney_mass: degree " + std::to_string(k));
  const IndexMatrixView faces = K.top_simplex_faces(k);
  const Index F = faces.cols();
  // A k-simplex couples with the k-faces of the top simplices around it:
  // bound the row lengths by the largest such count over the complex.
  std::vector<Index> around(static_cast<std::size_t>(K.num_simplices(k)), 0);
  for (Index t = 0; t < faces.rows(); ++t)
    for (Index c = 0; c < F; ++c) ++around[static_cast<std::size_t>(faces(t, c))];
  const Index most = around.empty() ? 1 : *std::max_element(around.begin(), around.end());
  const PetscInt widest = static_cast<PetscInt>(std::min<Index>(most * F, K.num_simplices(k)));
  Matrix A(create_matrix(*layout_, k, k, widest, widest));
  const Eigen::VectorXi& global = layout_->global(k);
  std::vector<PetscInt> index(static_cast<std::size_t>(F));
  for (const Index t : layout_->own_top()) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> local =
        whitney_mass_element(*geometry_, k, t);
    for (Index a = 0; a < F; ++a) index[static_cast<std::size_t>(a)] = global[faces(t, a)];
    check(MatSetValues(A.get(), static_cast<PetscInt>(F), index.data(), static_cast<PetscInt>(F), index.data(),
                       local.data(), ADD_VALUES),
          "MatSetValues");
  }
  assemble(A.get());
  return A;
}

Matrix Assembly::stiffness(int k) const {
  const SimplicialComplex& K = layout_->complex();
  const int n = K.dimension();
  if (k < 0 || k >= n) throw InputError("petsc::stiffness: degree " + std::to_string(k));
  // Per top simplex t and (k+1)-face ρ of t: w = |⋆ρ ∩ t| / |ρ| times
  // (d_k row ρ)ᵀ (d_k row ρ).
  const std::vector<Index>& own = layout_->own_top();
  const Eigen::MatrixXd pieces = dual_pieces(*geometry_, k + 1, own);  // a row per owned top simplex
  const Eigen::VectorXd& volume = geometry_->volume(k + 1);
  const IndexMatrixView faces = K.top_simplex_faces(k + 1);
  const Eigen::SparseMatrix<double, Eigen::RowMajor> d = K.coboundary(k);
  const Eigen::VectorXi& global = layout_->global(k);
  // A k-simplex couples with the k-simplices of its (k+1)-cofaces: bound
  // the row lengths by the largest such count over the complex.
  const SparseMatrix pattern = SparseMatrix(d.transpose()) * d;
  PetscInt widest = 1;
  for (Index c = 0; c < pattern.outerSize(); ++c)
    widest =
        std::max<PetscInt>(widest, static_cast<PetscInt>(pattern.outerIndexPtr()[c + 1] - pattern.outerIndexPtr()[c]));
  Matrix A(create_matrix(*layout_, k, k, widest, widest));
  // One block per top simplex over its k-faces: its local d_k (the
  // (k+1)-faces' rows restricted to them) weighted by the pieces.
  const IndexMatrixView kfaces = K.top_simplex_faces(k);
  const Index F = kfaces.cols();
  std::vector<PetscInt> index(static_cast<std::size_t>(F));
  std::vector<PetscScalar> block(static_cast<std::size_t>(F * F));
  std::vector<double> row(static_cast<std::size_t>(F));
  for (std::size_t i = 0; i < own.size(); ++i) {
    const Index t = own[i];
    for (Index a = 0; a < F; ++a) index[static_cast<std::size_t>(a)] = global[kfaces(t, a)];
    std::fill(block.begin(), block.end(), 0.0);
    for (Index c = 0; c < faces.cols(); ++c) {
      const Index rho = faces(t, c);
      const double w = pieces(static_cast<Index>(i), c) / volume[rho];
      std::fill(row.begin(), row.end(), 0.0);
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(d, rho); it; ++it)
        for (Index a = 0; a < F; ++a)
          if (kfaces(t, a) == it.col()) row[static_cast<std::size_t>(a)] = it.value();
      for (Index a = 0; a < F; ++a) {
        if (row[static_cast<std::size_t>(a)] == 0) continue;
        for (Index b = 0; b < F; ++b)
          block[static_cast<std::size_t>(a * F + b)] +=
              w * row[static_cast<std::size_t>(a)] * row[static_cast<std::size_t>(b)];
      }
    }
    check(MatSetValues(A.get(), static_cast<PetscInt>(F), index.data(), static_cast<PetscInt>(F), index.data(),
                       block.data(), ADD_VALUES),
          "MatSetValues");
  }
  assemble(A.get());
  return A;
}

Vector Layout::vector(int k, const Eigen::VectorXd& x) const {
  const SimplicialComplex& K = *complex_;
  if (x.size() != K.num_simplices(k))
    throw InputError("petsc::vector: " + std::to_string(x.size()) + " values for " +
                     std::to_string(K.num_simplices(k)) + " " + std::to_string(k) + "-simplices");
  Vec v;
  check(VecCreateMPI(comm_, end(k) - begin(k), to_petsc(K.num_simplices(k)), &v), "VecCreateMPI");
  Vector result(v);
  const Eigen::VectorXi &own = owner(k), &index = global(k);
  PetscScalar* local = nullptr;
  check(VecGetArray(v, &local), "VecGetArray");
  for (Index i = 0; i < x.size(); ++i)
    if (own[i] == rank_) local[index[i] - begin(k)] = x[i];
  check(VecRestoreArray(v, &local), "VecRestoreArray");
  return result;
}

Matrix Layout::distribute(int k, const SparseMatrix& A) const {
  const Index F = complex_->num_simplices(k);
  if (A.rows() != F || A.cols() != F)
    throw InputError("petsc::distribute: the matrix is " + std::to_string(A.rows()) + " x " + std::to_string(A.cols()) +
                     ", not " + std::to_string(F) + " x " + std::to_string(F) + " (the " + std::to_string(k) +
                     "-simplices)");
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R = A;
  const Eigen::VectorXi &own = owner(k), &index = global(k);
  PetscInt widest = 1;
  for (Index r = 0; r < R.rows(); ++r)
    widest = std::max<PetscInt>(widest, static_cast<PetscInt>(R.outerIndexPtr()[r + 1] - R.outerIndexPtr()[r]));
  Matrix M(create_matrix(*this, k, k, widest, widest));
  std::vector<PetscInt> cols;
  std::vector<PetscScalar> values;
  for (Index r = 0; r < R.rows(); ++r) {
    if (own[r] != rank_) continue;
    cols.clear(), values.clear();
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, r); it; ++it)
      cols.push_back(index[it.col()]), values.push_back(it.value());
    const PetscInt row = index[r];
    check(MatSetValues(M.get(), 1, &row, static_cast<PetscInt>(cols.size()), cols.data(), values.data(), INSERT_VALUES),
          "MatSetValues");
  }
  assemble(M.get());
  return M;
}

Eigen::VectorXd Layout::gather(int k, Vec v) const {
  VecScatter scatter;
  Vec all;
  check(VecScatterCreateToAll(v, &scatter, &all), "VecScatterCreateToAll");
  check(VecScatterBegin(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
  check(VecScatterEnd(scatter, v, all, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
  const PetscScalar* values = nullptr;
  check(VecGetArrayRead(all, &values), "VecGetArrayRead");
  const Eigen::VectorXi& index = global(k);
  Eigen::VectorXd x(index.size());
  for (Index i = 0; i < x.size(); ++i) x[i] = values[index[i]];
  check(VecRestoreArrayRead(all, &values), "VecRestoreArrayRead");
  VecScatterDestroy(&scatter);
  VecDestroy(&all);
  return x;
}

SolveReport solve_dirichlet(const Layout& L, int k, const Matrix& A, const Eigen::VectorXd& b,
                            const std::vector<Index>& constrained, const Eigen::VectorXd& values,
                            const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const SimplicialComplex& K = L.complex();
  if (static_cast<Index>(constrained.size()) != values.size())
    throw InputError("petsc::solve_dirichlet: " + std::to_string(constrained.size()) + " constrained indices, " +
                     std::to_string(values.size()) + " values");
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(K.num_simplices(k));
  std::vector<PetscInt> rows;
  for (std::size_t i = 0; i < constrained.size(); ++i) {
    const Index c = constrained[i];
    if (c < 0 || c >= x0.size())
      throw InputError("petsc::solve_dirichlet: constrained index " + std::to_string(c) + " is out of range");
    x0[c] = values[static_cast<Index>(i)];
    if (L.owner(k)[c] == L.rank()) rows.push_back(L.global(k)[c]);
  }
  Mat reduced;
  check(MatDuplicate(A.get(), MAT_COPY_VALUES, &reduced), "MatDuplicate");
  Matrix owned(reduced);
  Vector rhs = L.vector(k, b), x = L.vector(k, x0);
  // Rows and columns of B: x_B = g, b_I −= A_IB g, b_B = g.
  check(MatZeroRowsColumns(reduced, static_cast<PetscInt>(rows.size()), rows.data(), 1.0, x.get(), rhs.get()),
        "MatZeroRowsColumns");
  KSP ksp;
  check(KSPCreate(L.comm(), &ksp), "KSPCreate");
  check(KSPSetOperators(ksp, reduced, reduced), "KSPSetOperators");
  check(KSPSetType(ksp, KSPCG), "KSPSetType");
  check(KSPSetTolerances(ksp, options.relative_tolerance, 0.0, PETSC_DEFAULT, options.max_iterations),
        "KSPSetTolerances");
  check(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  Matrix gradient;  // AMS's discrete gradient, alive until the solve ends
  if (options.preconditioner == "boomeramg") {
    check(PCSetType(pc, PCHYPRE), "PCSetType(hypre)");
    check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType(boomeramg)");
  } else if (options.preconditioner == "ams") {
    // hypre's auxiliary-space Maxwell solver: the discrete gradient d_0
    // and the coordinates of this rank's vertices.
    if (k != 1 || !K.has_positions() || K.dimension() < 2) {
      KSPDestroy(&ksp);
      throw InputError(
          "petsc::solve_dirichlet: the ams preconditioner is for 1-forms (edges) of a complex with "
          "positions, n >= 2");
    }
    gradient = coboundary_matrix(L, 0);
    check(PCSetType(pc, PCHYPRE), "PCSetType(hypre)");
    check(PCHYPRESetType(pc, "ams"), "PCHYPRESetType(ams)");
    check(PCHYPRESetDiscreteGradient(pc, gradient.get()), "PCHYPRESetDiscreteGradient");
    const int dim = static_cast<int>(K.ambient_dimension());
    std::vector<PetscReal> coordinates(static_cast<std::size_t>((L.end(0) - L.begin(0)) * dim));
    for (Index v = 0; v < K.num_vertices(); ++v)
      if (L.owner(0)[v] == L.rank())
        for (int c = 0; c < dim; ++c)
          coordinates[static_cast<std::size_t>((L.global(0)[v] - L.begin(0)) * dim + c)] = K.positions()(v, c);
    check(PCSetCoordinates(pc, dim, L.end(0) - L.begin(0), coordinates.data()), "PCSetCoordinates");
  } else if (options.preconditioner == "jacobi") {
    check(PCSetType(pc, PCJACOBI), "PCSetType(jacobi)");
  } else if (options.preconditioner == "none") {
    check(PCSetType(pc, PCNONE), "PCSetType(none)");
  } else {
    KSPDestroy(&ksp);
    throw InputError("petsc::solve_dirichlet: preconditioner \"" + options.preconditioner +
                     "\" is not one of boomeramg, ams, jacobi, none");
  }
  check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
  check(KSPSetResidualHistory(ksp, nullptr, PETSC_DECIDE, PETSC_TRUE), "KSPSetResidualHistory");
  const PetscErrorCode code = KSPSolve(ksp, rhs.get(), x.get());
  if (code) {
    KSPDestroy(&ksp);
    check(code, "KSPSolve");
  }
  SolveReport report;
  KSPConvergedReason reason;
  check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
  check(KSPGetIterationNumber(ksp, &report.iterations), "KSPGetIterationNumber");
  report.reason = KSPConvergedReasons[reason];
  const PetscReal* history = nullptr;
  PetscInt entries = 0;
  check(KSPGetResidualHistory(ksp, &history, &entries), "KSPGetResidualHistory");
  for (PetscInt i = 0; i < entries; ++i)
    report.residual_history.push_back(history[0] > 0 ? history[i] / history[0] : history[i]);
  report.converged = reason > 0;
  // The true residual of the reduced system.
  Vec r;
  check(VecDuplicate(rhs.get(), &r), "VecDuplicate");
  Vector residual(r);
  check(MatMult(reduced, x.get(), r), "MatMult");
  check(VecAYPX(r, -1.0, rhs.get()), "VecAYPX");
  PetscReal rnorm = 0, bnorm = 0;
  check(VecNorm(r, NORM_2, &rnorm), "VecNorm");
  check(VecNorm(rhs.get(), NORM_2, &bnorm), "VecNorm");
  report.relative_residual = bnorm > 0 ? rnorm / bnorm : rnorm;
  KSPDestroy(&ksp);
  report.x = L.gather(k, x.get());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

Inertia symmetric_inertia(const SparseMatrix& A, MPI_Comm comm) {
  if (A.rows() != A.cols())
    throw InputError("petsc::symmetric_inertia: the matrix is " + std::to_string(A.rows()) + " x " +
                     std::to_string(A.cols()) + ", not square");
  initialize_once();
  if (comm == MPI_COMM_NULL) comm = PETSC_COMM_SELF;
  const auto start = std::chrono::steady_clock::now();
  const Index n = A.rows();
  const Matrix owned = detail::distributed(A, comm);
  Mat M = owned.get(), F = nullptr;
  check(MatSetOption(M, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption(MAT_SYMMETRIC)");
  check(MatGetFactor(M, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, &F), "MatGetFactor(mumps, cholesky)");
  Matrix factor(F);
  check(MatMumpsSetIcntl(F, 13, 1), "MatMumpsSetIcntl(13)");  // no ScaLAPACK root: the inertia is exact
  check(MatMumpsSetIcntl(F, 24, 1), "MatMumpsSetIcntl(24)");  // null pivots detected: the zero count
  MatFactorInfo info;
  check(MatFactorInfoInitialize(&info), "MatFactorInfoInitialize");
  // MUMPS orders the matrix itself (ICNTL(7)): no permutation given.
  check(MatCholeskyFactorSymbolic(F, M, nullptr, &info), "MatCholeskyFactorSymbolic (MUMPS analysis)");
  const PetscErrorCode numeric = MatCholeskyFactorNumeric(F, M, &info);
  if (numeric) {
    PetscInt infog1 = 0;
    MatMumpsGetInfog(F, 1, &infog1);
    throw Error("petsc::symmetric_inertia: MUMPS's LDLᵀ of the " + std::to_string(n) + " x " + std::to_string(n) +
                " matrix failed (INFOG(1) = " + std::to_string(infog1) + ")");
  }
  PetscInt negative = 0, zero = 0, positive = 0;
  check(MatGetInertia(F, &negative, &zero, &positive), "MatGetInertia");
  Inertia result;
  result.negative = negative, result.zero = zero, result.positive = positive;
  PetscInt entries = 0;
  if (MatMumpsGetInfog(F, 29, &entries) == 0) result.factor_entries = entries;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace dec::petsc
