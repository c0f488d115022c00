#include <dec/error.hpp>
#include <dec/geometry.hpp>

#include "local_faces.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <vector>

namespace dec {

struct Geometry::Cache {
  std::mutex mutex;
  std::vector<std::shared_ptr<Eigen::VectorXd>> volume, dual, star, scale;
  std::vector<std::shared_ptr<BarycentricMatrix>> bary;
  detail::LocalFaces local;
  explicit Cache(int n) : volume(n + 1), dual(n + 1), star(n + 1), scale(n + 1), bary(n + 1), local(n) {}
};

namespace {

using detail::factorial;

// Householder QR of the N × k column-major block `E` in place; the upper
// triangle of its first k rows is R (diagonal signs arbitrary).
void householder_r(double* E, int N, int k) {
  for (int j = 0; j < k && j < N; ++j) {
    double norm = 0;
    for (int r = j; r < N; ++r) norm += E[j * N + r] * E[j * N + r];
    norm = std::sqrt(norm);
    if (norm == 0) continue;
    const double alpha = E[j * N + j] > 0 ? -norm : norm;
    // v = x − α e_1, H = I − 2 v vᵀ / vᵀv applied to columns j..k−1.
    E[j * N + j] -= alpha;
    double vv = 0;
    for (int r = j; r < N; ++r) vv += E[j * N + r] * E[j * N + r];
    for (int c = j + 1; c < k; ++c) {
      double dot = 0;
      for (int r = j; r < N; ++r) dot += E[j * N + r] * E[c * N + r];
      const double f = 2 * dot / vv;
      for (int r = j; r < N; ++r) E[c * N + r] -= f * E[j * N + r];
    }
    E[j * N + j] = alpha;
    for (int r = j + 1; r < N; ++r) E[j * N + r] = 0;
  }
}

// The frame R (k × k upper triangular, column-major) of a k-face of a top
// simplex, given by its vertex positions `pos` in the top simplex: from a
// Householder QR of its edge vectors, or the Cholesky factor of the Gram
// matrix G_ij = (l_0i² + l_0j² − l_ij²)/2 of its squared edge lengths.
// Returns false when the Gram matrix is not positive definite.
class FrameBuilder {
 public:
  FrameBuilder(const SimplicialComplex& K, const Eigen::VectorXd& lengths, const detail::LocalFaces& local)
      : K_(K), lengths_(lengths), verts_(K.top_simplex_faces(0)),
        edges_(K.dimension() >= 1 ? K.top_simplex_faces(1) : K.top_simplex_faces(0)), n_(K.dimension()),
        N_(static_cast<int>(K.positions().cols())), edge_of_((n_ + 1) * (n_ + 1), -1) {
    for (int a = 0; a <= n_; ++a)
      for (int b = a + 1; b <= n_; ++b) edge_of_[a * (n_ + 1) + b] = local.index(1, (1u << a) | (1u << b));
  }
  bool build(Index t, int k, const int* pos, double* R) {
    if (lengths_.size() == 0) {
      const PositionMatrix& X = K_.positions();
      E_.resize(static_cast<std::size_t>(std::max(N_, k)) * k);
      const int v0 = verts_(t, pos[0]);
      for (int j = 0; j < k; ++j)
        for (int r = 0; r < N_; ++r) E_[j * N_ + r] = X(verts_(t, pos[j + 1]), r) - X(v0, r);
      householder_r(E_.data(), N_, k);
      for (int j = 0; j < k; ++j)
        for (int r = 0; r < k; ++r) R[j * k + r] = r <= j ? E_[j * N_ + r] : 0.0;
      return true;
    }
    auto l2 = [&](int a, int b) {
      const double l = lengths_[edges_(t, edge_of_[pos[a] * (n_ + 1) + pos[b]])];
      return l * l;
    };
    for (int j = 0; j < k; ++j) {
      for (int r = 0; r <= j; ++r) {
        double g = r == j ? l2(0, j + 1) : (l2(0, r + 1) + l2(0, j + 1) - l2(r + 1, j + 1)) / 2;
        for (int m = 0; m < r; ++m) g -= R[r * k + m] * R[j * k + m];
        if (r < j) {
          R[j * k + r] = g / R[r * k + r];
        } else {
          if (!(g > 0)) return false;
          R[j * k + j] = std::sqrt(g);
        }
      }
      for (int r = j + 1; r < k; ++r) R[j * k + r] = 0;
    }
    return true;
  }

 private:
  const SimplicialComplex& K_;
  const Eigen::VectorXd& lengths_;
  IndexMatrixView verts_, edges_;
  int n_, N_;
  std::vector<int> edge_of_;
  std::vector<double> E_;
};

}  // namespace

Geometry::Geometry(const SimplicialComplex& K, const GeometryOptions& options)
    : complex_(&K), options_(options), cache_(new Cache(K.dimension())) {
  if (!K.has_positions())
    throw InputError("geometry: the complex has no vertex positions (give edge lengths for an intrinsic metric)");
  if (K.ambient_dimension() < K.dimension()) {
    std::ostringstream msg;
    msg << "geometry: a " << K.dimension() << "-dimensional complex cannot be embedded in R^" << K.ambient_dimension();
    throw InputError(msg.str());
  }
}

Geometry::Geometry(const SimplicialComplex& K, Eigen::VectorXd edge_lengths, const GeometryOptions& options)
    : complex_(&K), lengths_(std::move(edge_lengths)), options_(options), cache_(new Cache(K.dimension())) {
  if (K.dimension() < 1) throw InputError("geometry: edge lengths need a complex of dimension ≥ 1");
  if (lengths_.size() != K.num_simplices(1)) {
    std::ostringstream msg;
    msg << "geometry: " << lengths_.size() << " edge lengths for " << K.num_simplices(1) << " edges";
    throw InputError(msg.str());
  }
  for (Index e = 0; e < lengths_.size(); ++e)
    if (!(lengths_[e] > 0) || !std::isfinite(lengths_[e])) {
      std::ostringstream msg;
      msg << "geometry: " << K.describe(1, e) << " has length " << lengths_[e] << " (lengths must be positive and finite)";
      throw InputError(msg.str());
    }
}

Geometry::~Geometry() = default;
Geometry::Geometry(Geometry&&) noexcept = default;

const Eigen::VectorXd& Geometry::volume(int k) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  std::lock_guard<std::mutex> lock(cache_->mutex);
  if (cache_->volume[k]) return *cache_->volume[k];
  // Volume and circumcenter of each k-simplex from its frame, taken at its
  // first occurrence in a top simplex.
  const Index F = K.num_simplices(k);
  auto volume = std::make_shared<Eigen::VectorXd>(F);
  auto bary = std::make_shared<BarycentricMatrix>(F, k + 1);
  if (k == 0) {
    volume->setOnes();
    bary->setOnes();
  } else {
    const IndexMatrixView faces = K.top_simplex_faces(k);
    FrameBuilder frames(K, lengths_, cache_->local);
    std::vector<char> done(static_cast<std::size_t>(F), 0);
    std::vector<double> R(static_cast<std::size_t>(k) * k), x(k);
    const double kf = factorial(k);
    for (Index t = 0; t < K.num_top_simplices(); ++t)
      for (Index c = 0; c < faces.cols(); ++c) {
        const int f = faces(t, c);
        if (done[f]) continue;
        done[f] = 1;
        const bool ok = frames.build(t, k, cache_->local.positions(k, static_cast<int>(c)), R.data());
        double det = 1;
        for (int i = 0; i < k; ++i) det *= R[i * k + i];
        if (!ok || det == 0 || !std::isfinite(det)) {
          std::ostringstream msg;
          msg << "geometry: " << K.describe(k, f) << " has zero volume"
              << (from_positions() ? "" : " (or its edge lengths violate the triangle inequality)");
          throw InputError(msg.str());
        }
        (*volume)[f] = std::abs(det) / kf;
        // Circumcenter x in the frame (vertex 0 at the origin, vertex i at
        // column i of R): Rᵀx = ½ (|r_i|²), then λ_{1..k} = R⁻¹ x.
        for (int i = 0; i < k; ++i) {
          double b = 0;
          for (int r = 0; r <= i; ++r) b += R[i * k + r] * R[i * k + r];
          b *= 0.5;
          for (int r = 0; r < i; ++r) b -= R[i * k + r] * x[r];
          x[i] = b / R[i * k + i];
        }
        for (int i = k - 1; i >= 0; --i) {
          double v = x[i];
          for (int c2 = i + 1; c2 < k; ++c2) v -= R[c2 * k + i] * x[c2];
          x[i] = v / R[i * k + i];
        }
        double sum = 0;
        for (int i = 0; i < k; ++i) sum += (*bary)(f, i + 1) = x[i];
        (*bary)(f, 0) = 1 - sum;
      }
  }
  cache_->bary[k] = bary;
  cache_->volume[k] = volume;
  return *volume;
}

const BarycentricMatrix& Geometry::circumcenter_barycentric(int k) const {
  volume(k);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  return *cache_->bary[k];
}

Eigen::MatrixXd Geometry::circumcenters(int k) const {
  const SimplicialComplex& K = *complex_;
  if (!from_positions()) throw InputError("circumcenters: an intrinsic geometry has no positions");
  const BarycentricMatrix& b = circumcenter_barycentric(k);
  const IndexMatrixView s = K.simplices(k);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(s.rows(), K.ambient_dimension());
  for (Index f = 0; f < s.rows(); ++f)
    for (int i = 0; i <= k; ++i) c.row(f) += b(f, i) * K.positions().row(s(f, i));
  return c;
}

const Eigen::VectorXd& Geometry::dual_volume(int k) const {
  const int n = complex_->dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    if (cache_->dual[k]) return *cache_->dual[k];
  }
  std::vector<Eigen::VectorXd> dual = accumulate_dual_volumes(nullptr);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  for (int j = 0; j <= n; ++j)
    if (!cache_->dual[j]) cache_->dual[j] = std::make_shared<Eigen::VectorXd>(std::move(dual[j]));
  return *cache_->dual[k];
}

Eigen::VectorXd Geometry::weighted_hodge_star(int k, const Eigen::VectorXd& top_weights) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (k < 0 || k > n) throw InputError("weighted_hodge_star: degree out of range");
  if (top_weights.size() != K.num_top_simplices())
    throw InputError("weighted_hodge_star: " + std::to_string(top_weights.size()) + " weights for " +
                     std::to_string(K.num_top_simplices()) + " top simplices");
  for (Index t = 0; t < top_weights.size(); ++t)
    if (!(top_weights[t] > 0) || !std::isfinite(top_weights[t])) {
      std::ostringstream msg;
      msg << "weighted_hodge_star: the weight of " << K.describe(n, t) << " is " << top_weights[t]
          << " (weights must be positive and finite)";
      throw InputError(msg.str());
    }
  return accumulate_dual_volumes(&top_weights)[k].cwiseQuotient(volume(k));
}

std::vector<Eigen::VectorXd> Geometry::accumulate_dual_volumes(const Eigen::VectorXd* top_weights) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  // All degrees at once: one pass over the top simplices, each summing its
  // flags by dynamic programming from the top down:
  //   P(σ^n) = 1,  P(σ^j) = Σ_{σ^{j+1} ⊃ σ^j} h(σ^j ⊂ σ^{j+1}) P(σ^{j+1}),
  //   h = λ_opp(c(σ^{j+1})) (j+1) |σ^{j+1}| / |σ^j|  (signed height),
  // and |⋆σ^j| += P(σ^j) / (n−j)!.
  std::vector<const Eigen::VectorXd*> vol(n + 1);
  std::vector<const BarycentricMatrix*> bary(n + 1);
  std::vector<IndexMatrixView> faces;
  for (int j = 0; j <= n; ++j) {
    vol[j] = &volume(j);
    bary[j] = &circumcenter_barycentric(j);
    faces.push_back(K.top_simplex_faces(j));
  }
  const detail::LocalFaces& local = cache_->local;
  // cofaces[j][c]: (local (j+1)-face, position of the vertex it adds).
  std::vector<std::vector<std::vector<std::pair<int, int>>>> cofaces(n + 1);
  for (int j = 0; j < n; ++j) {
    cofaces[j].resize(static_cast<std::size_t>(local.count(j)));
    for (int c = 0; c < local.count(j + 1); ++c)
      for (int i = 0; i <= j + 1; ++i) cofaces[j][local.drop(j + 1, c, i)].emplace_back(c, i);
  }
  std::vector<Eigen::VectorXd> dual(n + 1);
  for (int j = 0; j <= n; ++j) dual[j] = Eigen::VectorXd::Zero(K.num_simplices(j));
  std::vector<std::vector<double>> P(n + 1);
  for (int j = 0; j <= n; ++j) P[j].resize(static_cast<std::size_t>(local.count(j)));
  std::vector<double> inverse_factorial(n + 1);
  for (int j = 0; j <= n; ++j) inverse_factorial[j] = 1 / factorial(n - j);
  for (Index t = 0; t < K.num_top_simplices(); ++t) {
    P[n][0] = 1;
    for (int j = n - 1; j >= 0; --j)
      for (int c = 0; c < local.count(j); ++c) {
        const int f = faces[j](t, c);
        double sum = 0;
        for (const auto& [up, i] : cofaces[j][c]) {
          const int g = faces[j + 1](t, up);
          sum += (*bary[j + 1])(g, i) * (j + 1) * (*vol[j + 1])[g] / (*vol[j])[f] * P[j + 1][up];
        }
        P[j][c] = sum;
      }
    // A material weights the part of each dual cell inside t (the flags
    // through t are exactly that part).
    const double w = top_weights ? (*top_weights)[t] : 1.0;
    for (int j = 0; j <= n; ++j)
      for (int c = 0; c < local.count(j); ++c) dual[j][faces[j](t, c)] += w * P[j][c] * inverse_factorial[j];
  }
  return dual;
}

Eigen::VectorXd Geometry::support_volume(int k) const {
  const int n = complex_->dimension();
  return volume(k).cwiseProduct(dual_volume(k)) * (factorial(k) * factorial(n - k) / factorial(n));
}

const Eigen::VectorXd& Geometry::hodge_star(int k) const {
  const Eigen::VectorXd& d = dual_volume(k);
  const Eigen::VectorXd& v = volume(k);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  if (!cache_->star[k]) cache_->star[k] = std::make_shared<Eigen::VectorXd>(d.cwiseQuotient(v));
  return *cache_->star[k];
}

Eigen::VectorXi Geometry::zero_star_entries(int k) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  const Eigen::VectorXd& d = dual_volume(k);
  const Eigen::VectorXd* edge_length = n >= 1 ? &volume(1) : nullptr;  // already built by dual_volume
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    if (!cache_->scale[k]) {
      // h: the longest edge of the top simplices around each k-simplex.
      auto scale = std::make_shared<Eigen::VectorXd>(Eigen::VectorXd::Zero(K.num_simplices(k)));
      const IndexMatrixView faces = K.top_simplex_faces(k);
      const IndexMatrixView edges = K.top_simplex_faces(n >= 1 ? 1 : 0);
      for (Index t = 0; t < K.num_top_simplices() && edge_length; ++t) {
        double h = 0;
        for (Index e = 0; e < edges.cols(); ++e) h = std::max(h, (*edge_length)[edges(t, e)]);
        for (Index c = 0; c < faces.cols(); ++c) (*scale)[faces(t, c)] = std::max((*scale)[faces(t, c)], h);
      }
      cache_->scale[k] = scale;
    }
  }
  const Eigen::VectorXd& scale = *cache_->scale[k];
  std::vector<int> zero;
  for (Index f = 0; f < d.size(); ++f)
    if (std::abs(d[f]) <= options_.zero_tolerance * std::pow(scale[f], n - k)) zero.push_back(static_cast<int>(f));
  return Eigen::Map<const Eigen::VectorXi>(zero.data(), static_cast<Index>(zero.size()));
}

StarReport Geometry::star_report(int k) const {
  StarReport r;
  r.degree = k;
  const Eigen::VectorXd& s = hodge_star(k);
  const Eigen::VectorXi zero = zero_star_entries(k);
  std::vector<char> is_zero(static_cast<std::size_t>(s.size()), 0);
  for (Index i = 0; i < zero.size(); ++i) is_zero[zero[i]] = 1;
  r.zero = zero.size();
  // Extremes over the entries not classified as zero (zeros are reported
  // by count; their ±1e-17 noise says nothing).
  for (Index f = 0; f < s.size(); ++f) {
    if (is_zero[f]) continue;
    r.negative += s[f] < 0;
    if (r.argmin < 0 || s[f] < r.min_ratio) r.min_ratio = s[f], r.argmin = f;
    if (r.argmax < 0 || s[f] > r.max_ratio) r.max_ratio = s[f], r.argmax = f;
  }
  return r;
}

SparseMatrix Geometry::hodge_star_matrix(int k) const {
  const Eigen::VectorXd& s = hodge_star(k);
  SparseMatrix M(s.size(), s.size());
  M.reserve(Eigen::VectorXi::Constant(s.size(), 1));
  for (Index i = 0; i < s.size(); ++i) M.insert(i, i) = s[i];
  return M;
}

SparseMatrix Geometry::inverse_hodge_star(int k) const {
  const Eigen::VectorXi zero = zero_star_entries(k);
  if (zero.size() > 0) {
    std::ostringstream msg;
    msg << "inverse_hodge_star(" << k << "): " << zero.size() << " of " << hodge_star(k).size()
        << " entries are zero (circumcenters on faces), e.g. at " << complex_->describe(k, zero[0])
        << "; use the weak form or the Galerkin star";
    throw InputError(msg.str());
  }
  const Eigen::VectorXd& s = hodge_star(k);
  SparseMatrix M(s.size(), s.size());
  M.reserve(Eigen::VectorXi::Constant(s.size(), 1));
  for (Index i = 0; i < s.size(); ++i) M.insert(i, i) = 1 / s[i];
  return M;
}

SparseMatrix Geometry::dual_hodge_star(int k) const {
  const int n = complex_->dimension();
  return ((k * (n - k)) % 2 ? -1.0 : 1.0) * inverse_hodge_star(k);
}

SparseMatrix Geometry::dual_coboundary(int j) const { return dec::dual_coboundary(*complex_, j); }

SparseMatrix Geometry::codifferential(int k) const {
  const int n = complex_->dimension();
  if (k < 1 || k > n) throw InputError("codifferential: degree must be in 1..n");
  const double sign = (n * (k + 1) + 1) % 2 ? -1.0 : 1.0;
  return sign * (dual_hodge_star(k - 1) * (dual_coboundary(n - k) * hodge_star_matrix(k)));
}

SparseMatrix Geometry::dual_codifferential(int j) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (j < 1 || j > n) throw InputError("dual_codifferential: dual degree must be in 1..n");
  const double sign = (n * (j + 1) + 1) % 2 ? -1.0 : 1.0;
  const int k = n - j;  // β lives on the duals of k-simplices
  return sign * (hodge_star_matrix(k + 1) * (SparseMatrix(K.coboundary(k)) * dual_hodge_star(k)));
}

SparseMatrix Geometry::dual_laplacian(int j) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (j < 0 || j > n) throw InputError("dual_laplacian: dual degree must be in 0..n");
  const Index size = K.num_simplices(n - j);
  SparseMatrix L(size, size);
  if (j > 0) L += dual_coboundary(j - 1) * dual_codifferential(j);
  if (j < n) L += dual_codifferential(j + 1) * dual_coboundary(j);
  return L;
}

SparseMatrix Geometry::divergence() const { return -codifferential(1); }

SparseMatrix Geometry::laplacian(int k) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  SparseMatrix L(K.num_simplices(k), K.num_simplices(k));
  if (k > 0) L += SparseMatrix(K.coboundary(k - 1)) * codifferential(k);
  if (k < n) L += codifferential(k + 1) * SparseMatrix(K.coboundary(k));
  return L;
}

namespace {

// d_0ᵀ diag(w) d_0 assembled straight from the edge list in O(#edges): on
// a 10^6-tetrahedron box the general sparse products took 0.6–0.85 s, the
// Poisson demos' whole operator. Same pattern as the product (both
// off-diagonal entries of every edge and every diagonal, zero weights
// included). Edges are sorted tuples (a < b) in lexicographic order, so
// column j lists its lower neighbours (edges (a, j), increasing a), then
// j, then its upper neighbours (edges (j, b), increasing b): three passes
// over the edges fill each column already sorted.
SparseMatrix edge_laplacian(const SimplicialComplex& K, const Eigen::VectorXd& w) {
  const Index nv = K.num_simplices(0);
  const IndexMatrixView E = K.simplices(1);
  const Index ne = static_cast<Index>(E.rows());
  SparseMatrix L(nv, nv);
  L.resizeNonZeros(nv + 2 * ne);
  int* outer = L.outerIndexPtr();
  std::fill(outer, outer + nv + 1, 0);
  for (Index e = 0; e < ne; ++e) ++outer[E(e, 0) + 1], ++outer[E(e, 1) + 1];
  for (Index j = 0; j < nv; ++j) outer[j + 1] += outer[j] + 1;  // + 1: the diagonal
  std::vector<int> next(outer, outer + nv);
  int* row = L.innerIndexPtr();
  double* value = L.valuePtr();
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(nv);
  for (Index e = 0; e < ne; ++e) {  // lower neighbours of b
    const int a = E(e, 0), b = E(e, 1);
    row[next[b]] = a, value[next[b]++] = -w[e];
    diagonal[a] += w[e], diagonal[b] += w[e];
  }
  for (Index j = 0; j < nv; ++j) row[next[j]] = static_cast<int>(j), value[next[j]++] = diagonal[j];
  for (Index e = 0; e < ne; ++e) {  // upper neighbours of a
    const int a = E(e, 0), b = E(e, 1);
    row[next[a]] = b, value[next[a]++] = -w[e];
  }
  return L;
}

}  // namespace

SparseMatrix Geometry::weak_laplacian(int k) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (k == 0 && n >= 1) return edge_laplacian(K, hodge_star(1));
  SparseMatrix L(K.num_simplices(k), K.num_simplices(k));
  if (k < n) {
    const SparseMatrix d(K.coboundary(k));
    L += SparseMatrix(d.transpose()) * hodge_star_matrix(k + 1) * d;
  }
  if (k > 0) {
    const SparseMatrix d(K.coboundary(k - 1));
    const SparseMatrix sd = hodge_star_matrix(k) * d;
    L += sd * inverse_hodge_star(k - 1) * SparseMatrix(sd.transpose());
  }
  return L;
}

double Geometry::inner_product(const Cochain& a, const Cochain& b) const {
  if (a.side() != Side::primal || b.side() != Side::primal || a.degree() != b.degree() ||
      a.size() != complex_->num_simplices(a.degree()) || b.size() != a.size())
    throw InputError("inner_product: needs two primal cochains of the same degree on this complex");
  return a.values().dot(hodge_star(a.degree()).cwiseProduct(b.values()));
}

double Geometry::norm(const Cochain& a) const { return std::sqrt(inner_product(a, a)); }

Eigen::MatrixXd Geometry::gradient_inner_products(Index t) const {
  const int n = complex_->dimension();
  if (t < 0 || t >= complex_->num_top_simplices()) throw InputError("gradient_inner_products: no such top simplex");
  Eigen::MatrixXd R(n, n);
  if (!FrameBuilder(*complex_, lengths_, cache_->local).build(t, n, cache_->local.positions(n, 0), R.data()) ||
      R.diagonal().prod() == 0) {
    std::ostringstream msg;
    msg << "gradient_inner_products: " << complex_->describe(n, t) << " has zero volume";
    throw InputError(msg.str());
  }
  // ∇λ_i, i ≥ 1, are the rows of the pseudo-inverse of the edge vectors:
  // their Gram matrix is (RᵀR)⁻¹; ∇λ_0 = −Σ ∇λ_i.
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd Ginv = Rinv * Rinv.transpose();
  Eigen::MatrixXd out(n + 1, n + 1);
  out.bottomRightCorner(n, n) = Ginv;
  const Eigen::VectorXd row = -Ginv.rowwise().sum();
  out.block(1, 0, n, 1) = row;
  out.block(0, 1, 1, n) = row.transpose();
  out(0, 0) = Ginv.sum();
  return out;
}

bool Geometry::well_centered() const {
  for (int k = 2; k <= complex_->dimension(); ++k)
    if (circumcenter_barycentric(k).minCoeff() <= 0) return false;
  return true;
}

bool Geometry::delaunay() const {
  const int n = complex_->dimension();
  if (n < 1) return true;
  const Eigen::VectorXd& d = dual_volume(n - 1);
  const Eigen::VectorXi zero = zero_star_entries(n - 1);
  std::vector<char> is_zero(static_cast<std::size_t>(d.size()), 0);
  for (Index i = 0; i < zero.size(); ++i) is_zero[zero[i]] = 1;
  for (Index f = 0; f < d.size(); ++f)
    if (d[f] < 0 && !is_zero[f]) return false;
  return true;
}

std::vector<std::string> Geometry::computed_quantities() const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  std::vector<std::string> names;
  const int n = complex_->dimension();
  auto add = [&](const char* what, int k) { names.push_back(std::string(what) + "(" + std::to_string(k) + ")"); };
  for (int k = 0; k <= n; ++k)
    if (cache_->volume[k]) add("volume", k), add("circumcenter", k);
  for (int k = 0; k <= n; ++k)
    if (cache_->dual[k]) add("dual_volume", k);
  for (int k = 0; k <= n; ++k)
    if (cache_->star[k]) add("hodge_star", k);
  return names;
}

}  // namespace dec
