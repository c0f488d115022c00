#include <dec/complex.hpp>
#include <dec/error.hpp>
#include <dec/mesh.hpp>

#include "count_text.hpp"

#include "face_lookup.hpp"
#include "face_sort.hpp"
#include "huge_pages.hpp"
#include "local_faces.hpp"
#include "lazy.hpp"
#include "parallel.hpp"
#include "union_find.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>

namespace dec {

using detail::lazy;

using BoolArray = Eigen::Array<bool, Eigen::Dynamic, 1>;

// Face table of degree k. For k = 0 the top-face table is top_ itself and
// `top_faces` stays empty; for k = n the simplices are top_ and
// `simplices` stays empty (no copy of the input in either case).
struct SimplicialComplex::FaceTable {
  detail::HugePageVector<int> simplices;
  detail::HugePageVector<int> top_faces;
  int count = 0;
};

// Lazily built quantities, each in its own slot. The data are immutable
// once built and shared between copies; the mutex guards the slots.
struct SimplicialComplex::Cache {
  std::recursive_mutex mutex;
  std::shared_ptr<const detail::LocalFaces> local;
  std::vector<std::shared_ptr<const FaceTable>> faces;
  std::vector<std::shared_ptr<const SparseMatrix>> boundary;
  std::vector<std::shared_ptr<const Eigen::VectorXi>> coface_count;
  std::vector<std::shared_ptr<const BoolArray>> on_boundary;
  std::shared_ptr<const OrientationReport> orientation;
  std::shared_ptr<const std::vector<int>> top_order;
  std::shared_ptr<const Components> boundary_components;

  explicit Cache(int n) : faces(n + 1), boundary(n + 1), coface_count(n + 1), on_boundary(n + 1) {}
  void copy_from(Cache& other) {
    std::lock_guard<std::recursive_mutex> lock(other.mutex);
    local = other.local;
    faces = other.faces;
    boundary = other.boundary;
    coface_count = other.coface_count;
    on_boundary = other.on_boundary;
    orientation = other.orientation;
    top_order = other.top_order;
    boundary_components = other.boundary_components;
  }
};

void SimplicialComplex::CacheDeleter::operator()(Cache* cache) const { delete cache; }

namespace {

std::string prefix(const BuildOptions& o) { return o.source.empty() ? std::string() : o.source + ": "; }

const char* simplex_noun(int k) {
  static const char* names[] = {"vertex", "edge", "triangle", "tetrahedron"};
  return k < 4 ? names[k] : nullptr;
}

// Components numbered by their first element (the sets' roots are their
// smallest members).
Components components_of(detail::UnionFind& sets) {
  Components c;
  c.label.resize(static_cast<Index>(sets.size()));
  std::vector<int> id(static_cast<std::size_t>(sets.size()), -1);
  for (int i = 0; i < sets.size(); ++i) {
    const int r = sets.find(i);
    if (id[static_cast<std::size_t>(r)] < 0) id[static_cast<std::size_t>(r)] = c.count++;
    c.label[static_cast<Index>(i)] = id[static_cast<std::size_t>(r)];
  }
  return c;
}

}  // namespace

// --- construction ------------------------------------------------------------

void SimplicialComplex::init(const SimplexRows& simplices, const Eigen::Ref<const PositionMatrix>* positions,
                             Index num_input_vertices, const BuildOptions& options) {
  if (!positions || positions->cols() == 0) {
    if (positions && positions->rows() > 0) num_input_vertices = static_cast<Index>(positions->rows());
    build(simplices, num_input_vertices, options);
    return;
  }
  const auto& P = *positions;
  for (Index r = 0; r < P.rows(); ++r)
    for (Index c = 0; c < P.cols(); ++c)
      if (!std::isfinite(P(r, c))) {
        std::ostringstream msg;
        msg << prefix(options) << "vertex " << options.vertex_name(r) << ": coordinate " << c << " is "
            << (std::isnan(P(r, c)) ? "NaN" : "infinite");
        throw InputError(msg.str());
      }
  build(simplices, static_cast<Index>(P.rows()), options);
  positions_.resize(num_vertices(), P.cols());
  detail::advise_huge_pages(positions_.data(), static_cast<std::size_t>(positions_.size()) * sizeof(double));
  for (Index v = 0; v < num_vertices(); ++v) positions_.row(v) = P.row(input_vertex_[v]);
}

SimplicialComplex SimplicialComplex::from_simplex_list(const std::vector<std::vector<int>>& list,
                                                       const PositionMatrix& positions,
                                                       const BuildOptions& options) {
  const Index size = list.empty() ? 0 : static_cast<Index>(list[0].size());
  Eigen::MatrixXi rows(static_cast<Index>(list.size()), size);
  for (std::size_t t = 0; t < list.size(); ++t) {
    if (static_cast<Index>(list[t].size()) != size) {
      std::ostringstream msg;
      msg << prefix(options) << options.element_name << " " << t + options.element_base << ": has "
          << list[t].size() << " vertices where " << options.element_name << " " << options.element_base
          << " has " << size << " (mixed dimensions: a complex is built from simplices of one dimension)";
      throw InputError(msg.str());
    }
    for (Index i = 0; i < size; ++i) rows(static_cast<Index>(t), i) = list[t][static_cast<std::size_t>(i)];
  }
  if (positions.cols() == 0) return SimplicialComplex(rows, positions.rows() > 0 ? positions.rows() : -1, options);
  return SimplicialComplex(rows, positions, options);
}

void SimplicialComplex::build(const SimplexRows& simplices, Index num_input_vertices,
                              const BuildOptions& options) {
  options_ = options;
  const std::string where = prefix(options);
  auto element = [&](Index t) {
    std::ostringstream s;
    s << where << options.element_name << " " << t + options.element_base;
    return s.str();
  };
  const Index T = simplices.rows;
  const int m = static_cast<int>(simplices.cols);
  if (T == 0 || m == 0) throw InputError(where + "empty mesh: no simplices");
  if (m > 21) throw InputError(where + "simplices of dimension " + std::to_string(m - 1) + " (at most 20 supported)");
  check_complex_size(T, m - 1, options.source);  // before anything is allocated
  if (num_input_vertices < 0) {
    int largest = -1;
    for (Index t = 0; t < T; ++t)
      for (int i = 0; i < m; ++i) largest = std::max(largest, simplices(t, i));
    if (largest == std::numeric_limits<int>::max())
      throw InputError(where + "vertex index " + std::to_string(largest) + " is too large (indices are int)");
    num_input_vertices = static_cast<Index>(largest) + 1;
  }
  const Index nv = num_input_vertices;
  n_ = m - 1;
  num_top_ = T;
  detail::reserve_huge_pages(top_, static_cast<std::size_t>(T) * m);
  top_.resize(static_cast<std::size_t>(T) * m);
  input_orientation_.resize(T);
  detail::advise_huge_pages(input_orientation_.data(), static_cast<std::size_t>(T) * sizeof(int));

  // Sort each simplex, recording the parity of the sort (its input
  // orientation against the reference order). Ranges of rows run in
  // parallel, each stopping at its first bad row; the lowest range's
  // error is rethrown, so the message names the first bad row as serially.
  const std::size_t num_rows = static_cast<std::size_t>(T);
  const int threads = detail::loop_threads(options.threads, num_rows);
  detail::parallel_ranges(num_rows, threads, [&](int, std::size_t begin, std::size_t end) {
    for (Index t = static_cast<Index>(begin); t < static_cast<Index>(end); ++t) {
      int* row = &top_[static_cast<std::size_t>(t) * m];
      for (int i = 0; i < m; ++i) {
        const int v = simplices(t, i);
        if (v < 0 || v >= nv) {
          std::ostringstream msg;
          msg << element(t) << ": vertex index " << static_cast<long long>(v) + options.vertex_base
              << " out of range " << options.vertex_base << ".." << nv - 1 + options.vertex_base;
          throw InputError(msg.str());
        }
        row[i] = v;
      }
      int parity = 0;
      for (int i = 1; i < m; ++i) {
        const int v = row[i];
        int j = i;
        for (; j > 0 && row[j - 1] > v; --j) row[j] = row[j - 1];
        row[j] = v;
        parity += i - j;
      }
      for (int i = 1; i < m; ++i)
        if (row[i] == row[i - 1]) {
          std::ostringstream msg;
          msg << element(t) << ": vertex " << options.vertex_name(row[i])
              << " appears twice (a simplex needs distinct vertices)";
          throw InputError(msg.str());
        }
      input_orientation_[t] = parity % 2 ? -1 : 1;
    }
  });

  // Compact the vertex numbering to the used rows, keeping their order.
  vertex_of_input_ = Eigen::VectorXi::Constant(nv, -1);
  for (int v : top_) vertex_of_input_[v] = 0;
  int used = 0;
  for (Index r = 0; r < nv; ++r)
    if (vertex_of_input_[r] == 0) vertex_of_input_[r] = used++;
  input_vertex_.resize(used);
  for (Index r = 0; r < nv; ++r)
    if (vertex_of_input_[r] >= 0) input_vertex_[vertex_of_input_[r]] = static_cast<int>(r);
  // Every row used (a mesh, usually): the numbering is the identity.
  if (used < nv) {
    detail::parallel_ranges(top_.size(), threads, [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) top_[i] = vertex_of_input_[top_[i]];
    });
  }

  // Duplicate top simplices: equal neighbours in lexicographic order
  // (found by sorted keys where the rows pack into a word; the order of
  // all rows, for the message, only when there is one).
  const bool may_have_duplicates =
      !detail::keys_fit(m, used, 64) || detail::has_duplicate_rows(top_, m, used, options.threads);
  const std::vector<int> order = may_have_duplicates ? detail::lexicographic_order(top_, m, used) : std::vector<int>();
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int a = order[i - 1], b = order[i];
    if (std::equal(&top_[static_cast<std::size_t>(a) * m], &top_[static_cast<std::size_t>(a + 1) * m],
                   &top_[static_cast<std::size_t>(b) * m])) {
      std::ostringstream msg;
      msg << element(b) << ": duplicate of " << options.element_name << " " << a + options.element_base
          << " (same vertices)";
      throw InputError(msg.str());
    }
  }

  cache_.reset(new Cache(n_));
  cache_->local = std::make_shared<const detail::LocalFaces>(n_);
}

SimplicialComplex::SimplicialComplex(const SimplicialComplex& other)
    : n_(other.n_),
      num_top_(other.num_top_),
      top_(other.top_),
      input_orientation_(other.input_orientation_),
      positions_(other.positions_),
      input_vertex_(other.input_vertex_),
      vertex_of_input_(other.vertex_of_input_),
      options_(other.options_),
      cache_(new Cache(other.n_)) {
  if (other.cache_) cache_->copy_from(*other.cache_);  // else moved-from: nothing to share
}

SimplicialComplex& SimplicialComplex::operator=(const SimplicialComplex& other) {
  if (this != &other) *this = SimplicialComplex(other);
  return *this;
}

SimplicialComplex::SimplicialComplex(SimplicialComplex&&) noexcept = default;
SimplicialComplex& SimplicialComplex::operator=(SimplicialComplex&&) noexcept = default;
SimplicialComplex::~SimplicialComplex() = default;

// --- size limits -------------------------------------------------------------

namespace {

constexpr long long occurrence_limit = std::numeric_limits<std::uint32_t>::max();  // face_sort, face_lookup

// The k (0 < k < n) with the most local k-faces, C(n+1, k+1); 0 if none (n ≤ 1).
int most_local_faces(int n) {
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (best == 0 || detail::binomial(n + 1, k + 1) > detail::binomial(n + 1, best + 1)) best = k;
  return best;
}

}  // namespace

long long max_top_simplices(int dimension) {
  if (dimension < 0 || dimension > 20) return 0;
  const long long by_index = std::numeric_limits<Index>::max();
  const int k = most_local_faces(dimension);
  return k == 0 ? by_index : std::min(by_index, occurrence_limit / detail::binomial(dimension + 1, k + 1));
}

void check_complex_size(long long top_simplices, int dimension, const std::string& source) {
  const std::string where = source.empty() ? std::string() : source + ": ";
  const long long largest = max_top_simplices(dimension);
  if (top_simplices <= largest) return;
  const std::string tops = detail::with_commas(top_simplices) + " " + top_simplex_name(dimension);
  const int k = most_local_faces(dimension);
  const long long index_limit = std::numeric_limits<Index>::max();
  if (k == 0 || top_simplices > index_limit) {
    throw InputError(where + tops + ", beyond the " + detail::with_commas(index_limit) + " the index type holds");
  }
  const long long each = detail::binomial(dimension + 1, k + 1);
  const std::string face = k < 4 ? simplex_noun(k) : std::to_string(k) + "-face";
  // top_simplices ≤ 2^31 − 1 and each ≤ C(21, 10): the product fits in 64 bits.
  throw InputError(where + tops + " have " + detail::with_commas(top_simplices * each) + " " + face +
                   " occurrences (" + std::to_string(each) + " each), beyond the " +
                   detail::with_commas(occurrence_limit) + " the face tables number in 32 bits: at most " +
                   detail::with_commas(largest) + " " + top_simplex_name(dimension));
}

// --- faces -------------------------------------------------------------------

void SimplicialComplex::check_degree(int k, int lo, int hi, const char* what) const {
  if (k < lo || k > hi) {
    std::ostringstream msg;
    msg << what << "(" << k << "): degree must be in " << lo << ".." << hi << " on a " << n_
        << "-dimensional complex";
    throw InputError(msg.str());
  }
}

const SimplicialComplex::FaceTable& SimplicialComplex::faces(int k) const {
  return lazy(cache_->mutex, cache_->faces[k], [&](FaceTable& table) {
    if (k == 0) {
      table.count = num_vertices();
      table.simplices.resize(table.count);
      std::iota(table.simplices.begin(), table.simplices.end(), 0);
    } else if (k == n_) {
      table.count = num_top_;
      table.top_faces.resize(num_top_);
      std::iota(table.top_faces.begin(), table.top_faces.end(), 0);
    } else {
      // The sizes were checked at build (check_complex_size); what only the
      // enumeration counts (distinct faces beyond the index type) is refused
      // here, before the face table is allocated.
      try {
        if (!detail::enumerate_faces_by_lookup(top_, n_, num_vertices(), *cache_->local, k, table.simplices,
                                               table.top_faces, table.count, options_.threads)) {
          auto e = detail::enumerate_faces(top_, n_, num_vertices(), *cache_->local, k);
          table.simplices.assign(e.simplices.begin(), e.simplices.end());
          table.top_faces.assign(e.top_faces.begin(), e.top_faces.end());
          table.count = e.count;
        }
      } catch (const std::length_error& e) {
        throw InputError(prefix(options_) + "the " + std::to_string(k) + "-face table of " +
                         detail::with_commas(num_top_) + " " + top_simplex_name(n_) + ": " + e.what());
      }
    }
  });
}

Index SimplicialComplex::num_simplices(int k) const {
  check_degree(k, 0, n_, "num_simplices");
  if (k == 0) return num_vertices();
  if (k == n_) return num_top_;
  return faces(k).count;
}

std::vector<Index> SimplicialComplex::simplex_counts() const {
  std::vector<Index> counts;
  for (int k = 0; k <= n_; ++k) counts.push_back(num_simplices(k));
  return counts;
}

long long SimplicialComplex::euler_characteristic() const {
  long long chi = 0;
  for (int k = 0; k <= n_; ++k) chi += (k % 2 ? -1LL : 1LL) * num_simplices(k);
  return chi;
}

IndexMatrixView SimplicialComplex::simplices(int k) const {
  check_degree(k, 0, n_, "simplices");
  if (k == n_ && k > 0) return IndexMatrixView(top_.data(), num_top_, n_ + 1);  // n = 0: vertices, below
  const FaceTable& f = faces(k);
  return IndexMatrixView(f.simplices.data(), f.count, k + 1);
}

IndexMatrixView SimplicialComplex::top_simplex_faces(int k) const {
  check_degree(k, 0, n_, "top_simplex_faces");
  if (k == 0) return IndexMatrixView(top_.data(), num_top_, n_ + 1);
  return IndexMatrixView(faces(k).top_faces.data(), num_top_, cache_->local->count(k));
}

Index SimplicialComplex::find_simplex(std::vector<int> vertices) const {
  std::sort(vertices.begin(), vertices.end());
  const int k = static_cast<int>(vertices.size()) - 1;
  if (k < 0 || k > n_ || std::adjacent_find(vertices.begin(), vertices.end()) != vertices.end()) return -1;
  if (vertices.front() < 0 || vertices.back() >= num_vertices()) return -1;
  if (k == 0) return vertices[0];
  const IndexMatrixView rows = simplices(k);
  auto row_less = [&](Index r, const std::vector<int>& key) {
    return std::lexicographical_compare(rows.row(r).data(), rows.row(r).data() + k + 1, key.begin(), key.end());
  };
  if (k < n_) {  // lexicographic numbering: binary search the rows
    Index lo = 0, hi = rows.rows();
    while (lo < hi) {
      const Index mid = lo + (hi - lo) / 2;
      if (row_less(mid, vertices)) lo = mid + 1; else hi = mid;
    }
    if (lo < rows.rows() && std::equal(vertices.begin(), vertices.end(), rows.row(lo).data())) return lo;
    return -1;
  }
  const std::vector<int>& order = lazy(cache_->mutex, cache_->top_order, [&](std::vector<int>& o) {
    o = detail::lexicographic_order(top_, n_ + 1, num_vertices());
  });
  auto it = std::lower_bound(order.begin(), order.end(), vertices,
                             [&](int t, const std::vector<int>& key) { return row_less(t, key); });
  if (it != order.end() && std::equal(vertices.begin(), vertices.end(), rows.row(*it).data())) return *it;
  return -1;
}

// --- incidence -----------------------------------------------------------------

const SparseMatrix& SimplicialComplex::boundary(int k) const {
  check_degree(k, 1, n_, "boundary");
  return lazy(cache_->mutex, cache_->boundary[k], [&](SparseMatrix& B) {
    const detail::LocalFaces& local = *cache_->local;
    const int L = local.count(k), L_lo = local.count(k - 1);
    const Index cols = num_simplices(k), rows = num_simplices(k - 1);
    // Top simplices are their own only k = n face: no table needed.
    const int* faces_hi = k == n_ ? nullptr : top_simplex_faces(k).data();
    const int* faces_lo = top_simplex_faces(k - 1).data();
    const long long nnz = static_cast<long long>(cols) * (k + 1);
    if (nnz > std::numeric_limits<int>::max()) {
      throw InputError(prefix(options_) + "boundary(" + std::to_string(k) + "): " + detail::with_commas(cols) + " " +
                       std::to_string(k) + "-simplices × " + std::to_string(k + 1) + " faces = " +
                       detail::with_commas(nnz) + " non-zeros, beyond the 2,147,483,647 a sparse matrix's int " +
                       "indices hold");
    }

    // Every column has exactly k+1 entries, so column σ occupies
    // [σ(k+1), (σ+1)(k+1)) and columns can be filled in any order: take
    // each σ from one of its occurrences in a top simplex (any gives the
    // same entries), whose local tables give its facets without any search. Dropping vertex i gives
    // a lexicographically smaller facet the larger i is, so writing i = k
    // first yields sorted rows.
    B.resize(rows, cols);
    B.resizeNonZeros(static_cast<Index>(nnz));
    detail::advise_huge_pages(B.innerIndexPtr(), static_cast<std::size_t>(nnz) * sizeof(int));
    detail::advise_huge_pages(B.valuePtr(), static_cast<std::size_t>(nnz) * sizeof(double));
    int* outer = B.outerIndexPtr();
    int* inner = B.innerIndexPtr();
    double* value = B.valuePtr();
    // Ranges of columns in parallel, each writing its own columns only: for
    // k = n from its own top simplices (σ = t); for k = 1 from the edge
    // rows, ∂[v0 v1] = [v1] − [v0], no occurrence needed; else from all top
    // simplices, below.
    const std::size_t C = static_cast<std::size_t>(cols);
    const int* edges = k == 1 ? simplices(1).data() : nullptr;
    detail::parallel_ranges(C, detail::loop_threads(options_.threads, C), [&](int, std::size_t c0, std::size_t c1) {
      for (std::size_t c = c0; c < c1; ++c) outer[c] = static_cast<int>(c * (k + 1));
      if (c1 == C) outer[C] = static_cast<int>(nnz);
      if (edges) {
        for (std::size_t e = 2 * c0; e < 2 * c1; e += 2) {
          inner[e] = edges[e];
          value[e] = -1.0;
          inner[e + 1] = edges[e + 1];
          value[e + 1] = 1.0;
        }
        return;
      }
      // k < n: the range walks the top simplices from its share of them
      // (where a mesh numbered in space has most of its columns), wrapping
      // around, until all its columns are written, each once.
      const std::size_t T = static_cast<std::size_t>(num_top_);
      const std::size_t first = faces_hi ? T * c0 / C : c0, steps = faces_hi ? T : c1 - c0;
      std::vector<bool> done(faces_hi ? c1 - c0 : 0, false);
      std::size_t missing = c1 - c0;
      for (std::size_t step = 0; step < steps && missing > 0; ++step) {
        const std::size_t t = first + step < T ? first + step : first + step - T;
        for (int j = 0; j < L; ++j) {
          const std::size_t sigma = faces_hi ? static_cast<std::size_t>(faces_hi[t * L + j]) : t;
          if (faces_hi) {
            if (sigma < c0 || sigma >= c1 || done[sigma - c0]) continue;
            done[sigma - c0] = true;
          }
          --missing;
          const std::size_t base = sigma * (k + 1);
          for (int i = 0; i <= k; ++i) {
            inner[base + k - i] = faces_lo[t * L_lo + local.drop(k, j, i)];
            value[base + k - i] = i % 2 ? -1.0 : 1.0;
          }
        }
      }
    });
  });
}

SparseMatrixTransposeView SimplicialComplex::coboundary(int k) const {
  check_degree(k, 0, n_ - 1, "coboundary");
  const SparseMatrix& B = boundary(k + 1);
  return SparseMatrixTransposeView(B.cols(), B.rows(), B.nonZeros(), B.outerIndexPtr(), B.innerIndexPtr(),
                                   B.valuePtr());
}

const Eigen::VectorXi& SimplicialComplex::coface_count(int k) const {
  check_degree(k, 0, n_ - 1, "coface_count");
  return lazy(cache_->mutex, cache_->coface_count[k], [&](Eigen::VectorXi& count) {
    count.resize(num_simplices(k));
    detail::advise_huge_pages(count.data(), static_cast<std::size_t>(count.size()) * sizeof(int));
    count.setZero();
    if (k == n_ - 1) {  // from the top-face table: no ∂ needed
      const IndexMatrixView faces = top_simplex_faces(k);
      for (Index i = 0; i < faces.size(); ++i) ++count[faces.data()[i]];
    } else {
      const SparseMatrix& B = boundary(k + 1);
      for (Index i = 0; i < B.nonZeros(); ++i) ++count[B.innerIndexPtr()[i]];
    }
  });
}

// --- boundary subcomplex ----------------------------------------------------------

const Eigen::Array<bool, Eigen::Dynamic, 1>& SimplicialComplex::on_boundary(int k) const {
  check_degree(k, 0, n_, "on_boundary");
  return lazy(cache_->mutex, cache_->on_boundary[k], [&](BoolArray& mask) {
    mask = BoolArray::Constant(num_simplices(k), false);
    if (k == n_ || n_ == 0) return;
    if (k == n_ - 1) {
      mask = coface_count(k).array() == 1;
      return;
    }
    // A k-simplex is on the boundary iff it lies in a boundary (n−1)-face.
    // Local (n−1)-face j of a top simplex omits one vertex position; its
    // local k-faces are those not containing that position.
    const detail::LocalFaces& local = *cache_->local;
    const BoolArray& facet_on = on_boundary(n_ - 1);
    const IndexMatrixView facets = top_simplex_faces(n_ - 1);
    const IndexMatrixView kfaces = top_simplex_faces(k);
    const std::uint32_t all = (n_ + 1 == 32) ? ~0u : ((1u << (n_ + 1)) - 1);
    std::vector<std::vector<int>> inside(n_ + 1);
    for (int j = 0; j <= n_; ++j) {
      const std::uint32_t omitted = all & ~local.mask(n_ - 1, j);
      for (int s = 0; s < local.count(k); ++s)
        if (!(local.mask(k, s) & omitted)) inside[j].push_back(s);
    }
    for (Index t = 0; t < num_top_; ++t)
      for (int j = 0; j <= n_; ++j)
        if (facet_on[facets(t, j)])
          for (int s : inside[j]) mask[kfaces(t, s)] = true;
  });
}

Eigen::VectorXi SimplicialComplex::boundary_simplices(int k) const {
  const BoolArray& mask = on_boundary(k);
  Eigen::VectorXi ids(mask.count());
  Index next = 0;
  for (Index i = 0; i < mask.size(); ++i)
    if (mask[i]) ids[next++] = static_cast<int>(i);
  return ids;
}

std::optional<SimplicialComplex> SimplicialComplex::boundary_complex() const {
  if (n_ == 0) return std::nullopt;
  const Eigen::VectorXi ids = boundary_simplices(n_ - 1);
  if (ids.size() == 0) return std::nullopt;
  const IndexMatrixView facets = simplices(n_ - 1);
  Eigen::MatrixXi rows(ids.size(), n_);
  for (Index r = 0; r < ids.size(); ++r) rows.row(r) = facets.row(ids[r]);

  // Where the complex is orientable, write each boundary face in the
  // orientation its top simplex induces (Stokes: ∂ of the oriented
  // complex), so the boundary complex's input_orientation() carries it.
  const OrientationReport& o = orientation();
  if (o.orientable && n_ >= 2) {
    const IndexMatrixView top_facets = top_simplex_faces(n_ - 1);
    std::vector<int> position(static_cast<std::size_t>(num_simplices(n_ - 1)), -1);
    for (Index r = 0; r < ids.size(); ++r) position[ids[r]] = static_cast<int>(r);
    for (Index t = 0; t < num_top_; ++t)
      for (int j = 0; j <= n_; ++j) {
        const int r = position[top_facets(t, j)];
        if (r < 0) continue;
        // Local facet j omits vertex position n − j: incidence (−1)^(n−j).
        const int incidence = (n_ - j) % 2 ? -1 : 1;
        if (incidence * o.sign[t] < 0) std::swap(rows(r, 0), rows(r, 1));
      }
  }
  BuildOptions sub;
  sub.source = options_.source;
  if (has_positions()) return SimplicialComplex(rows, positions_, sub);
  return SimplicialComplex(rows, num_vertices(), sub);
}

SimplicialComplex SimplicialComplex::skeleton(int k) const {
  check_degree(k, 0, n_, "skeleton");
  const IndexMatrixView rows = simplices(k);
  BuildOptions sub;
  sub.source = options_.source;
  if (has_positions()) return SimplicialComplex(rows, positions_, sub);
  return SimplicialComplex(rows, num_vertices(), sub);
}

// --- connectivity -----------------------------------------------------------------

std::vector<Index> SimplicialComplex::closed_components() const {
  const Components parts = vertex_components();
  std::vector<char> bounded(static_cast<std::size_t>(parts.count), 0);
  if (n_ >= 1) {
    const auto& boundary = on_boundary(0);
    for (Index v = 0; v < num_vertices(); ++v)
      if (boundary[v]) bounded[static_cast<std::size_t>(parts.label[v])] = 1;
  }
  std::vector<Index> closed;
  for (Index c = 0; c < parts.count; ++c)
    if (!bounded[static_cast<std::size_t>(c)]) closed.push_back(c);
  return closed;
}

Components SimplicialComplex::vertex_components() const {
  detail::UnionFind sets(num_vertices());
  for (Index t = 0; t < num_top_; ++t)
    for (int i = 1; i <= n_; ++i) sets.unite(top_[t * (n_ + 1)], top_[t * (n_ + 1) + i]);
  return components_of(sets);
}

Components SimplicialComplex::top_components() const {
  detail::UnionFind sets(num_top_);
  if (n_ > 0) {
    const IndexMatrixView facets = top_simplex_faces(n_ - 1);
    std::vector<int> first(static_cast<std::size_t>(num_simplices(n_ - 1)), -1);
    for (Index t = 0; t < num_top_; ++t)
      for (int j = 0; j <= n_; ++j) {
        int& f = first[facets(t, j)];
        if (f < 0) f = static_cast<int>(t); else sets.unite(f, static_cast<int>(t));
      }
  }
  return components_of(sets);
}

const Components& SimplicialComplex::boundary_components() const {
  return lazy(cache_->mutex, cache_->boundary_components, [&](Components& c) {
    if (n_ == 0) return;  // no (n−1)-simplices, label empty
    const BoolArray& facet_on = on_boundary(n_ - 1);
    const Index F = facet_on.size();
    detail::UnionFind sets(static_cast<int>(F));
    if (n_ >= 2) {
      // Each boundary facet occurs once in the top-face table (its one
      // coface); its (n−2)-faces are the local ones inside it. The first
      // boundary facet seen at a ridge joins every later one there.
      const detail::LocalFaces& local = *cache_->local;
      const IndexMatrixView facets = top_simplex_faces(n_ - 1);
      const IndexMatrixView ridges = top_simplex_faces(n_ - 2);
      const std::uint32_t all = (n_ + 1 == 32) ? ~0u : ((1u << (n_ + 1)) - 1);
      std::vector<std::vector<int>> inside(n_ + 1);
      for (int j = 0; j <= n_; ++j) {
        const std::uint32_t omitted = all & ~local.mask(n_ - 1, j);
        for (int s = 0; s < local.count(n_ - 2); ++s)
          if (!(local.mask(n_ - 2, s) & omitted)) inside[j].push_back(s);
      }
      std::vector<int> first(static_cast<std::size_t>(num_simplices(n_ - 2)), -1);
      for (Index t = 0; t < num_top_; ++t)
        for (int j = 0; j <= n_; ++j) {
          const int f = facets(t, j);
          if (!facet_on[f]) continue;
          for (int s : inside[j]) {
            int& r = first[static_cast<std::size_t>(ridges(t, s))];
            if (r < 0) r = f; else sets.unite(r, f);
          }
        }
    }
    // Roots are the smallest members: numbering by first boundary facet.
    c.label = Eigen::VectorXi::Constant(F, -1);
    std::vector<int> id(static_cast<std::size_t>(F), -1);
    for (Index f = 0; f < F; ++f) {
      if (!facet_on[f]) continue;
      int& root = id[static_cast<std::size_t>(sets.find(static_cast<int>(f)))];
      if (root < 0) root = static_cast<int>(c.count++);
      c.label[f] = root;
    }
  });
}

// --- orientation --------------------------------------------------------------------

// A vertex is manifold-like when the top simplices around it form one
// component under adjacency through the (n−1)-simplices that contain it.
// Union–find over the (top simplex, local vertex) slots: neighbours t, u
// across facet f join their slots of each vertex of f. A vertex then has
// as many components as it has root slots. O(T·n²), no search.
void SimplicialComplex::count_non_manifold_vertices(const std::vector<std::uint32_t>& first,
                                                    const std::vector<std::uint32_t>& second,
                                                    OrientationReport& r) const {
  if (n_ < 2) return;
  const int L = n_ + 1;
  const IndexMatrixView tops = simplices(n_);
  std::vector<std::uint32_t> parent(static_cast<std::size_t>(num_top_) * L);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t f = 0; f < first.size(); ++f) {
    if (second[f] == none) continue;
    // Local facet j omits sorted vertex position n − j; the other
    // positions of t and u list the facet's vertices in the same order.
    const std::uint32_t t = first[f] / L, u = second[f] / L;
    const int skip_t = n_ - static_cast<int>(first[f] % L), skip_u = n_ - static_cast<int>(second[f] % L);
    for (int i = 0, a = 0, b = 0; i < n_; ++i, ++a, ++b) {
      if (a == skip_t) ++a;
      if (b == skip_u) ++b;
      const std::uint32_t x = find(t * L + a), y = find(u * L + b);
      if (x != y) parent[std::max(x, y)] = std::min(x, y);
    }
  }
  std::vector<int> roots(static_cast<std::size_t>(num_simplices(0)), 0);
  for (std::uint32_t s = 0; s < parent.size(); ++s) {
    if (find(s) == s) ++roots[static_cast<std::size_t>(tops(s / L, s % L))];
  }
  for (std::size_t v = 0; v < roots.size(); ++v) {
    if (roots[v] > 1 && r.non_manifold_vertices++ == 0) r.first_non_manifold_vertex = static_cast<Index>(v);
  }
}

const OrientationReport& SimplicialComplex::orientation() const {
  return lazy(cache_->mutex, cache_->orientation, [&](OrientationReport& r) {
    r.sign = input_orientation_;
    if (n_ == 0) {
      r.message = "0-dimensional: every point is oriented";
      return;
    }
    const IndexMatrixView facets = top_simplex_faces(n_ - 1);
    const Eigen::VectorXi& count = coface_count(n_ - 1);
    for (Index f = 0; f < count.size(); ++f)
      if (count[f] > 2) {
        if (r.non_manifold_faces++ == 0) r.first_non_manifold_face = static_cast<Index>(f);
      }
    if (r.non_manifold_faces > 0) {
      r.pseudomanifold = r.orientable = false;
      std::ostringstream msg;
      msg << "not a pseudomanifold: " << describe(n_ - 1, r.first_non_manifold_face) << " lies in "
          << count[r.first_non_manifold_face] << " " << n_ << "-simplices (" << r.non_manifold_faces << " such "
          << (n_ - 1) << "-simplices in all; at most 2 allowed)";
      r.message = msg.str();
      return;
    }
    // The (up to) two occurrences of each facet, then a breadth-first
    // propagation across interior facets: neighbours t, u sharing facet f
    // must induce opposite orientations on it, s_t·[t:f] + s_u·[u:f] = 0,
    // where local facet j omits vertex position n − j, so [t:f] = (−1)^(n−j).
    const int L = n_ + 1;
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> first(static_cast<std::size_t>(count.size()), none), second(first);
    for (std::uint32_t o = 0; o < static_cast<std::uint32_t>(num_top_) * L; ++o) {
      const int f = facets.data()[o];
      (first[f] == none ? first[f] : second[f]) = o;
    }
    count_non_manifold_vertices(first, second, r);
    auto incidence = [&](int j) { return (n_ - j) % 2 ? -1 : 1; };
    Eigen::VectorXi sign = Eigen::VectorXi::Zero(num_top_);
    std::vector<int> queue;
    for (Index seed = 0; seed < num_top_; ++seed) {
      if (sign[seed] != 0) continue;
      sign[seed] = input_orientation_[seed];
      queue.assign(1, static_cast<int>(seed));
      while (!queue.empty()) {
        const int t = queue.back();
        queue.pop_back();
        for (int j = 0; j < L; ++j) {
          const std::uint32_t o = static_cast<std::uint32_t>(t) * L + j;
          const int f = facets.data()[o];
          const std::uint32_t other = first[f] == o ? second[f] : first[f];
          if (other == none) continue;
          const int u = static_cast<int>(other / L), ju = static_cast<int>(other % L);
          const int want = -sign[t] * incidence(j) * incidence(ju);
          if (sign[u] == 0) {
            sign[u] = want;
            queue.push_back(u);
          } else if (sign[u] != want && r.conflict_face < 0) {
            r.conflict_face = f;
          }
        }
      }
    }
    if (r.conflict_face >= 0) {
      r.orientable = false;
      r.message = "not orientable: the orientation carried from neighbour to neighbour contradicts itself across " +
                  describe(n_ - 1, r.conflict_face);
      return;
    }
    r.sign = sign;
    r.flipped = static_cast<Index>((sign.array() != input_orientation_.array()).count());
    std::ostringstream msg;
    msg << "orientable pseudomanifold; " << r.flipped << " of " << num_top_
        << " top simplices are oriented against their input order";
    if (r.non_manifold_vertices > 0) {
      msg << "; " << r.non_manifold_vertices << " non-manifold vertices (star not connected through "
          << n_ - 1 << "-simplices), the first " << describe(0, r.first_non_manifold_vertex);
    }
    r.message = msg.str();
  });
}

// --- reporting ------------------------------------------------------------------------

bool SimplicialComplex::has_face_table(int k) const {
  check_degree(k, 0, n_, "has_face_table");
  return k == 0 || k == n_ || detail::built(cache_->mutex, cache_->faces[k]);
}

std::vector<std::string> SimplicialComplex::computed_quantities() const {
  std::lock_guard<std::recursive_mutex> lock(cache_->mutex);
  std::vector<std::string> names;
  auto add = [&](const char* what, int k) { names.push_back(std::string(what) + "(" + std::to_string(k) + ")"); };
  for (int k = 0; k <= n_; ++k)
    if (cache_->faces[k]) add("simplices", k);
  for (int k = 0; k <= n_; ++k)
    if (cache_->boundary[k]) add("boundary", k);
  for (int k = 0; k <= n_; ++k)
    if (cache_->coface_count[k]) add("coface_count", k);
  for (int k = 0; k <= n_; ++k)
    if (cache_->on_boundary[k]) add("on_boundary", k);
  if (cache_->orientation) names.push_back("orientation");
  if (cache_->top_order) names.push_back("top_order");
  if (cache_->boundary_components) names.push_back("boundary_components");
  return names;
}

std::string SimplicialComplex::describe(int k, Index id) const {
  std::ostringstream s;
  if (k == n_ && options_.element_name != "simplex") {
    s << options_.element_name << " " << id + options_.element_base;
  } else {
    const char* noun = simplex_noun(k);
    if (noun) s << noun; else s << k << "-simplex";
    s << " " << id;
  }
  const IndexMatrixView rows = simplices(k);
  s << " [";
  for (int i = 0; i <= k; ++i) s << (i ? " " : "") << options_.vertex_name(input_vertex_[rows(id, i)]);
  s << "]";
  return s.str();
}

}  // namespace dec
