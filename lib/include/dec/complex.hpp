#pragma once
/// @file complex.hpp
/// SimplicialComplex: a pure abstract simplicial complex of dimension n,
/// optionally embedded (vertex positions in R^N), built from its top
/// simplices.
///
/// Conventions (docs/conventions.md):
/// - Every k-simplex is stored once, as its vertex tuple sorted ascending;
///   that sorted order is its reference orientation.
/// - Vertices are numbered 0..#V−1 in the order of the caller's rows of V,
///   leaving out rows that no simplex uses (`input_vertex()` maps back).
/// - Top (n-)simplices keep the caller's row order; their input
///   orientation against the sorted order is `input_orientation()`.
/// - k-simplices for 0 < k < n are numbered in lexicographic order of
///   their sorted vertex tuples, so numbering does not depend on the order
///   of the input rows.
/// - ∂[v0..vk] = Σ_i (−1)^i [v0..v̂i..vk] (DEC paper §3, Poincaré paper
///   Def. 2); d_k = ∂_{k+1}ᵀ; both are stored once, as ∂.
///
/// Everything beyond the sorted top simplices (face tables, ∂, boundary
/// masks, orientation) is computed on first request and cached; the cache
/// is thread-safe and shared (immutable) between copies of a complex.
/// `computed_quantities()` lists what has been built.

#include <dec/types.hpp>

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <cstdint>
#include <vector>

namespace dec {

/// Read-only view of a row-major integer table owned by a complex.
using IndexMatrixView = Eigen::Map<const IndexMatrix>;

/// How messages about bad input name the elements (a file reader passes
/// the file name, its element keyword and the file's index base).
struct BuildOptions {
  std::string source;                  ///< prefix of error messages, e.g. a file name
  std::string element_name = "simplex"; ///< e.g. "Tetrahedra"
  int element_base = 0;                ///< number of the first element in messages
  int vertex_base = 0;                 ///< number of the first vertex in messages
  /// The file's number of each input vertex row, for files that number
  /// with gaps (Gmsh node tags); empty: row + vertex_base.
  Eigen::VectorXi vertex_ids;
  /// Threads for the per-top-simplex loops of the face tables and ∂_k: 0,
  /// the default, takes the hardware's threads for loops of at least
  /// ~50,000 items per thread (smaller ones run on the calling thread); a
  /// positive count splits every loop in that many ranges. The tables are
  /// the same for any count.
  int threads = 0;

  /// How messages name input vertex row `row`.
  long long vertex_name(long long row) const {
    return row >= 0 && row < vertex_ids.size() ? vertex_ids[static_cast<Index>(row)] : row + vertex_base;
  }
};

/// Connected components.
struct Components {
  Index count = 0;        ///< number of components
  /// Component of each element, 0..count−1, numbered by first appearance;
  /// −1 for an element in no component (`boundary_components()`: an
  /// interior (n−1)-simplex).
  Eigen::VectorXi label;
};

/// Orientation findings (`SimplicialComplex::orientation()`).
struct OrientationReport {
  /// Every (n−1)-simplex lies in at most two n-simplices.
  bool pseudomanifold = true;
  /// A pseudomanifold whose top simplices can be signed so that each
  /// interior (n−1)-simplex gets opposite induced orientations.
  bool orientable = true;
  /// ±1 per top simplex, relative to its sorted vertex order. When
  /// `orientable`: the consistent orientation, which on each component
  /// ((n−1)-face-connected) agrees with the input orientation of that
  /// component's first top simplex. Otherwise: the input orientation.
  Eigen::VectorXi sign;
  /// Top simplices whose consistent orientation differs from the input.
  Index flipped = 0;
  /// (n−1)-simplices in more than two n-simplices; the first one, or −1.
  Index non_manifold_faces = 0;
  Index first_non_manifold_face = -1;
  /// Vertices whose star is not connected through (n−1)-simplices (n ≥ 2):
  /// the pinch point of a bow-tie, two cones touching at their apex. The
  /// complex and its calculus are still valid there; its dual cell and a
  /// tetrahedralisation's input are not. Counted in a pseudomanifold only.
  Index non_manifold_vertices = 0;
  Index first_non_manifold_vertex = -1;
  /// An (n−1)-simplex around which the propagated orientation contradicts
  /// itself (a Möbius-type twist), or −1.
  Index conflict_face = -1;
  /// One line for users: what was found, naming an element.
  std::string message;
};

class SimplicialComplex {
 public:
  /// Builds the complex of the rows of `simplices` (#T × (n+1), any Eigen
  /// integer matrix, row- or column-major; indices into the rows of
  /// `positions`, 0-based) with `positions` (#V × N). An `int` matrix is
  /// read in place, without a copy. Rows of `positions` that no simplex
  /// uses are left out (see `input_vertex()`); their coordinates must still
  /// be finite.
  /// @throws InputError on an empty mesh, an index out of range, a vertex
  ///         repeated inside a simplex, duplicate simplices, or a NaN/Inf
  ///         coordinate; the message names the element and the reason.
  template <class Derived>
  SimplicialComplex(const Eigen::DenseBase<Derived>& simplices, const Eigen::Ref<const PositionMatrix>& positions,
                    const BuildOptions& options = {}) {
    SimplexRows rows;
    rows.fill(simplices);
    init(rows, &positions, -1, options);
  }

  /// A purely combinatorial complex (no positions). Vertex indices must be
  /// in [0, num_input_vertices); by default num_input_vertices is the
  /// largest index + 1.
  template <class Derived>
  explicit SimplicialComplex(const Eigen::DenseBase<Derived>& simplices, Index num_input_vertices = -1,
                             const BuildOptions& options = {}) {
    SimplexRows rows;
    rows.fill(simplices);
    init(rows, nullptr, num_input_vertices, options);
  }

  /// From a list of simplices of possibly different sizes, which must all
  /// have the same size (a pure complex). @throws InputError naming the
  /// first simplex whose size differs (mixed dimensions).
  static SimplicialComplex from_simplex_list(const std::vector<std::vector<int>>& simplices,
                                             const PositionMatrix& positions = {},
                                             const BuildOptions& options = {});

  SimplicialComplex(const SimplicialComplex& other);
  SimplicialComplex& operator=(const SimplicialComplex& other);
  SimplicialComplex(SimplicialComplex&&) noexcept;
  SimplicialComplex& operator=(SimplicialComplex&&) noexcept;
  ~SimplicialComplex();

  // --- sizes ------------------------------------------------------------
  int dimension() const { return n_; }              ///< n
  int ambient_dimension() const { return static_cast<int>(positions_.cols()); }  ///< N (0 without positions)
  bool has_positions() const { return positions_.cols() > 0; }
  Index num_vertices() const { return static_cast<Index>(input_vertex_.size()); }
  Index num_top_simplices() const { return num_top_; }
  /// Number of k-simplices, 0 ≤ k ≤ n (builds the k-face table).
  Index num_simplices(int k) const;
  /// (#F_0, ..., #F_n): the f-vector (builds every face table).
  std::vector<Index> simplex_counts() const;
  /// Σ_k (−1)^k #F_k.
  long long euler_characteristic() const;

  // --- vertices -----------------------------------------------------------
  /// #V × N positions of the complex's vertices (rows in vertex order);
  /// 0 columns for a combinatorial complex.
  const PositionMatrix& positions() const { return positions_; }
  /// For each vertex of the complex, the caller's row it came from (#V).
  const Eigen::VectorXi& input_vertex() const { return input_vertex_; }
  /// For each caller row, the complex vertex, or −1 if no simplex uses it.
  const Eigen::VectorXi& vertex_of_input() const { return vertex_of_input_; }
  /// Caller rows that no simplex uses.
  Index num_unused_input_vertices() const {
    return static_cast<Index>(vertex_of_input_.size()) - num_vertices();
  }

  // --- simplices ----------------------------------------------------------
  /// #F_k × (k+1): the k-simplices as sorted vertex tuples.
  IndexMatrixView simplices(int k) const;
  /// #T × C(n+1, k+1): for each top simplex, the ids of its k-faces, one
  /// column per (k+1)-subset of its sorted vertex positions {0..n}, in
  /// lexicographic order of the subsets. k = 0 gives the top simplices'
  /// vertices; k = n a single column 0..#T−1.
  IndexMatrixView top_simplex_faces(int k) const;
  /// The id of the simplex with these vertices (in any order), or −1.
  Index find_simplex(std::vector<int> vertices) const;
  /// ±1 per top simplex: the parity of the caller's vertex order against
  /// the sorted (reference) order.
  const Eigen::VectorXi& input_orientation() const { return input_orientation_; }
  /// Pseudomanifold / orientability findings and a consistent orientation.
  const OrientationReport& orientation() const;

  // --- incidence operators --------------------------------------------------
  /// ∂_k: C_k → C_{k−1}, #F_{k−1} × #F_k, entries ±1, 1 ≤ k ≤ n.
  /// Column σ = [v0..vk] holds (−1)^i in the row of [v0..v̂i..vk].
  const SparseMatrix& boundary(int k) const;
  /// d_k = ∂_{k+1}ᵀ: C^k → C^{k+1}, #F_{k+1} × #F_k, 0 ≤ k ≤ n−1.
  /// A view of `boundary(k+1)`'s storage: no copy.
  SparseMatrixTransposeView coboundary(int k) const;
  /// Number of (k+1)-simplices containing each k-simplex (#F_k), k < n.
  const Eigen::VectorXi& coface_count(int k) const;

  // --- boundary subcomplex --------------------------------------------------
  /// Per k-simplex: on the boundary? An (n−1)-simplex is iff it has exactly
  /// one coface; a lower simplex iff it lies in a boundary (n−1)-simplex;
  /// top simplices never are.
  const Eigen::Array<bool, Eigen::Dynamic, 1>& on_boundary(int k) const;
  /// Ids of the boundary k-simplices, ascending.
  Eigen::VectorXi boundary_simplices(int k) const;
  /// The (n−1)-dimensional boundary complex, its top simplices in the order
  /// of `boundary_simplices(n−1)`; its `input_vertex()` gives this
  /// complex's vertex ids. Empty optional when there is no boundary.
  std::optional<SimplicialComplex> boundary_complex() const;
  /// The k-skeleton as a k-dimensional complex whose top simplices are
  /// `simplices(k)` in order (its `input_vertex()` gives this complex's
  /// vertex ids).
  SimplicialComplex skeleton(int k) const;

  // --- connectivity -----------------------------------------------------------
  /// Vertices connected through edges.
  Components vertex_components() const;
  /// Top simplices connected through shared (n−1)-simplices.
  Components top_components() const;
  /// The vertex components (vertex_components() numbering) with no
  /// boundary vertex, ascending: where a condition on the boundary fixes
  /// nothing (a constant in the kernel of a Dirichlet problem, a cavity
  /// without a wall). Empty for n = 0 only when there is no vertex.
  std::vector<Index> closed_components() const;
  /// Components of the boundary: boundary (n−1)-simplices (one coface)
  /// connected through shared (n−2)-simplices. `label` has one entry per
  /// (n−1)-simplex (#F_{n−1}): its component, or −1 for an interior one;
  /// components are numbered by their first (n−1)-simplex in simplex
  /// order. Integers only, no tolerance. On a surface these are the
  /// boundary loops; in a volume the boundary surfaces (a hollow ball has
  /// 2). Loops touching at a vertex (the pinch of a bow-tie) share that
  /// (n−2)-simplex, so on a surface they are one component; in a volume
  /// two boundary surfaces touching at a vertex only stay two. n = 1: each
  /// boundary vertex is one; n = 0 or a closed complex: count 0. Cached
  /// ("boundary_components"); builds the (n−2)- and (n−1)-face tables
  /// and `on_boundary(n−1)`, no geometry.
  const Components& boundary_components() const;

  /// Whether the k-face table (`simplices(k)`, `top_simplex_faces(k)`) is
  /// built, without building it; always for 0 and n (the top simplices').
  /// For callers that can take several degrees in one pass.
  bool has_face_table(int k) const;

  /// Names of the cached quantities built so far, e.g. "simplices(1)",
  /// "boundary(2)", "orientation" (for tests of what a job computed).
  std::vector<std::string> computed_quantities() const;

  /// "simplex 17 [3 5 8 9]" with caller vertex rows (for messages).
  std::string describe(int k, Index id) const;

 private:
  void count_non_manifold_vertices(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                                   OrientationReport& report) const;
  struct Cache;
  struct FaceTable;
  // The caller's simplex matrix as a strided view: in place for int
  // matrices with direct access, else evaluated into `storage`.
  struct SimplexRows {
    const int* data = nullptr;
    Index rows = 0, cols = 0, row_stride = 0, col_stride = 0;
    Eigen::MatrixXi storage;
    int operator()(Index r, Index c) const { return data[r * row_stride + c * col_stride]; }
    template <class Derived>
    void fill(const Eigen::DenseBase<Derived>& m) {
      rows = static_cast<Index>(m.rows());
      cols = static_cast<Index>(m.cols());
      if constexpr (std::is_same<typename Derived::Scalar, int>::value &&
                    (int(Eigen::internal::traits<Derived>::Flags) & Eigen::DirectAccessBit) != 0) {
        data = m.derived().data();
        row_stride = static_cast<Index>(m.derived().rowStride());
        col_stride = static_cast<Index>(m.derived().colStride());
      } else {
        storage = m.derived().template cast<int>();
        data = storage.data();
        row_stride = 1;
        col_stride = static_cast<Index>(storage.rows());
      }
    }
  };
  SimplicialComplex() = default;
  void init(const SimplexRows& simplices, const Eigen::Ref<const PositionMatrix>* positions,
            Index num_input_vertices, const BuildOptions& options);
  void build(const SimplexRows& simplices, Index num_input_vertices, const BuildOptions& options);
  const FaceTable& faces(int k) const;
  void check_degree(int k, int lo, int hi, const char* what) const;

  int n_ = 0;
  Index num_top_ = 0;
  std::vector<int> top_;  // #T × (n+1), sorted rows, complex vertex ids
  Eigen::VectorXi input_orientation_;
  PositionMatrix positions_;
  Eigen::VectorXi input_vertex_;
  Eigen::VectorXi vertex_of_input_;
  BuildOptions options_;  // how messages name elements
  struct CacheDeleter {
    void operator()(Cache* cache) const;  // out of line: Cache is incomplete here
  };
  std::unique_ptr<Cache, CacheDeleter> cache_;
};

/// The most top simplices an n-dimensional complex holds. Its face tables
/// number the C(n+1, k+1) k-faces of every top simplex (0 < k < n: the
/// "face occurrences", T·C(n+1, k+1) of them) in 32 bits, and the top
/// simplices themselves with the index type: 2,147,483,647 for n ≤ 1,
/// 1,431,655,765 triangles (3 edges each), 715,827,882 tetrahedra (6 edges
/// each); 0 beyond dimension 20.
long long max_top_simplices(int dimension);

/// Refuses, exactly and before anything is allocated, more top simplices
/// than max_top_simplices(dimension); the constructors of
/// SimplicialComplex call it first.
/// @param[in] source  prefix of the message, e.g. a file name (none if empty)
/// @throws InputError "SOURCE: 715,827,883 tetrahedra have 4,294,967,298
///         edge occurrences (6 each), beyond the 4,294,967,295 the face
///         tables number in 32 bits: at most 715,827,882 tetrahedra"
void check_complex_size(long long top_simplices, int dimension, const std::string& source = {});

}  // namespace dec
