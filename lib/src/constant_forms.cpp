// Piecewise-constant forms (constant_forms.hpp).

#include "constant_forms.hpp"

#include <dec/error.hpp>
#include <dec/flat.hpp>

#include "face_tables.hpp"
#include "small_determinant.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <numeric>
#include <sstream>

namespace dec::detail {
namespace {

int bits(unsigned mask) {
  int count = 0;
  for (; mask; mask &= mask - 1) ++count;
  return count;
}

// The sign of the permutation that sorts I's elements followed by J's
// (disjoint masks): (−1)^{#pairs i ∈ I, j ∈ J with i > j}.
int shuffle_sign(unsigned I, unsigned J) {
  int inversions = 0;
  for (unsigned i = 0; i < 32; ++i)
    if (I >> i & 1u) inversions += bits(J & ((1u << i) - 1u));
  return inversions % 2 == 0 ? 1 : -1;
}

double factorial(int m) {
  double f = 1;
  for (int i = 2; i <= m; ++i) f *= i;
  return f;
}

}  // namespace

std::vector<unsigned> lexicographic_faces(int n, int k) {
  std::vector<unsigned> faces;
  for (unsigned mask = 0; mask < (1u << (n + 1)); ++mask)
    if (bits(mask) == k + 1) faces.push_back(mask);
  std::sort(faces.begin(), faces.end(), [](unsigned a, unsigned b) {
    for (unsigned i = 0; i < 32; ++i) {  // lexicographic in the local vertex lists
      const bool x = a >> i & 1u, y = b >> i & 1u;
      if (x != y) return x;
    }
    return false;
  });
  return faces;
}

ConstantForms::ConstantForms(const Geometry& geometry, std::string who)
    : geometry_(geometry),
      complex_(geometry.complex()),
      who_(std::move(who)),
      n_(complex_.dimension()),
      N_(static_cast<int>(complex_.ambient_dimension())) {
  const SimplicialComplex& K = complex_;
  if (n_ < 1) throw InputError(who_ + ": needs a complex of dimension n ≥ 1");
  if (!geometry.from_positions()) throw InputError(who_ + ": needs vertex positions (an intrinsic geometry has none)");
  const OrientationReport& report = K.orientation();
  if (!report.orientable)
    throw InputError(who_ + ": the wedge of dual (twisted) forms needs an orientable complex; " + report.message);
  masks_.resize(static_cast<std::size_t>(n_ + 1));
  index_.assign(1u << n_, 0);
  for (unsigned mask = 0; mask < (1u << n_); ++mask) {
    auto& list = masks_[static_cast<std::size_t>(bits(mask))];
    index_[mask] = static_cast<int>(list.size());
    list.push_back(mask);
  }
  hodge_to_.resize(1u << n_), hodge_sign_.resize(1u << n_);
  for (unsigned mask = 0; mask < (1u << n_); ++mask) {
    const unsigned complement = ((1u << n_) - 1u) & ~mask;
    hodge_to_[mask] = index_[complement];
    hodge_sign_[mask] = shuffle_sign(mask, complement);
  }
  vertices_.resize(1u << (n_ + 1));
  for (unsigned mask = 0; mask < (1u << (n_ + 1)); ++mask)
    for (int i = 0; i <= n_; ++i)
      if (mask >> i & 1u) vertices_[mask].push_back(i);
  // Clusters: top simplices joined through (n−1)-faces whose dual edge has
  // zero length; the root of each is its smallest top simplex.
  const Index T = K.num_top_simplices();
  std::vector<Index> parent(static_cast<std::size_t>(T));
  std::iota(parent.begin(), parent.end(), Index{0});
  const auto find = [&](Index t) {
    while (parent[static_cast<std::size_t>(t)] != t)
      t = parent[static_cast<std::size_t>(t)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(t)])];
    return t;
  };
  {
    const Eigen::VectorXi zero = geometry.zero_star_entries(n_ - 1);
    std::vector<Index> first(static_cast<std::size_t>(K.num_simplices(n_ - 1)), -2);
    for (Index i = 0; i < zero.size(); ++i) first[static_cast<std::size_t>(zero[i])] = -1;
    const IndexMatrixView facets = K.top_simplex_faces(n_ - 1);
    for (Index t = 0; t < T; ++t)
      for (Index c = 0; c < facets.cols(); ++c) {
        Index& f = first[static_cast<std::size_t>(facets(t, c))];
        if (f == -2) continue;
        if (f == -1) {
          f = t;
        } else {
          const Index a = find(f), b = find(t);
          if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
        }
      }
  }
  root_.resize(T);
  for (Index t = 0; t < T; ++t) root_[t] = static_cast<int>(find(t));
  // Frames and the orientation o against each.
  const IndexMatrixView top = K.simplices(n_);
  const PositionMatrix& X = K.positions();
  orientation_.resize(T);
  if (N_ == n_) {
    std::vector<double> m(static_cast<std::size_t>(n_ * n_));
    for (Index t = 0; t < T; ++t) {
      for (int i = 0; i < n_; ++i)
        for (int j = 0; j < n_; ++j) m[static_cast<std::size_t>(i * n_ + j)] = X(top(t, j + 1), i) - X(top(t, 0), i);
      const double det = determinant(m.data(), n_);
      orientation_[t] = report.sign[t] * (det < 0 ? -1.0 : 1.0);
    }
    return;
  }
  frame_of_.assign(static_cast<std::size_t>(T), -1);
  for (Index t = 0; t < T; ++t) {
    const Index r = root_[t];
    if (r == t) {
      Eigen::MatrixXd E(N_, n_);
      for (int j = 0; j < n_; ++j) E.col(j) = (X.row(top(t, j + 1)) - X.row(top(t, 0))).transpose();
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(E);
      Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(N_, n_);
      const Eigen::MatrixXd R = qr.matrixQR().topRows(n_).triangularView<Eigen::Upper>();
      for (int j = 0; j < n_; ++j)
        if (R(j, j) < 0) Q.col(j) = -Q.col(j);  // the frame ordered as t's sorted vertices
      frame_of_[static_cast<std::size_t>(t)] = static_cast<Index>(frame_.size());
      frame_.push_back(std::move(Q));
    } else {
      frame_of_[static_cast<std::size_t>(t)] = frame_of_[static_cast<std::size_t>(r)];
    }
    orientation_[t] = report.sign[r];
  }
}

void ConstantForms::coordinates(Index t, double* P) const {
  const IndexMatrixView top = complex_.simplices(n_);
  const PositionMatrix& X = complex_.positions();
  const Index v0 = top(t, 0);
  if (N_ == n_) {
    for (int i = 0; i <= n_; ++i)
      for (int r = 0; r < n_; ++r) P[i * n_ + r] = X(top(t, i), r) - X(v0, r);
    return;
  }
  const Eigen::MatrixXd& Q = frame_[static_cast<std::size_t>(frame_of_[static_cast<std::size_t>(t)])];
  for (int i = 0; i <= n_; ++i)
    for (int r = 0; r < n_; ++r) {
      double x = 0;
      for (int c = 0; c < N_; ++c) x += Q(c, r) * (X(top(t, i), c) - X(v0, c));
      P[i * n_ + r] = x;
    }
}

void ConstantForms::multivector(const double* P, unsigned mask, double* e, double* scratch) const {
  const std::vector<int>& vertex = vertices_[mask];
  const int m = static_cast<int>(vertex.size()) - 1;
  if (m == 0) {
    e[0] = 1;
    return;
  }
  const auto& list = masks_[static_cast<std::size_t>(m)];
  const double scale = 1 / factorial(m);
  const double* p0 = P + vertex[0] * n_;
  for (std::size_t c = 0; c < list.size(); ++c) {
    int r = 0;
    for (int i = 0; i < n_; ++i)
      if (list[c] >> i & 1u) {
        for (int j = 0; j < m; ++j) scratch[r * m + j] = P[vertex[static_cast<std::size_t>(j + 1)] * n_ + i] - p0[i];
        ++r;
      }
    e[c] = determinant(scratch, m) * scale;
  }
}

void ConstantForms::hodge(int m, const double* a, double* out) const {
  const auto& list = masks_[static_cast<std::size_t>(m)];
  for (std::size_t c = 0; c < list.size(); ++c) out[hodge_to_[list[c]]] = hodge_sign_[list[c]] * a[c];
}

Eigen::MatrixXd ConstantForms::from_primal(int k, const Eigen::VectorXd& alpha) const {
  const SimplicialComplex& K = complex_;
  const std::vector<unsigned> faces = lexicographic_faces(n_, k);
  const IndexMatrixView ids = K.top_simplex_faces(k);
  const int C = size(k), F = static_cast<int>(faces.size());
  Eigen::MatrixXd a(K.num_top_simplices(), C);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A(F, C);
  Eigen::VectorXd b(F);
  std::vector<double> P(static_cast<std::size_t>((n_ + 1) * n_)), scratch(static_cast<std::size_t>(n_ * n_ + 1));
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(F, C);
  for (Index t = 0; t < a.rows(); ++t) {
    coordinates(t, P.data());
    for (int f = 0; f < F; ++f) {
      multivector(P.data(), faces[static_cast<std::size_t>(f)], A.row(f).data(), scratch.data());
      b[f] = alpha[ids(t, f)];
    }
    qr.compute(A);
    a.row(t) = qr.solve(b).transpose();
  }
  return a;
}

Eigen::MatrixXd ConstantForms::from_dual(int k, const Eigen::VectorXd& alpha) const {
  const SimplicialComplex& K = complex_;
  const int r = n_ - k;  // the primal degree of the cells: ⋆ρ^r carries α̂
  const Eigen::VectorXd& star = geometry_.hodge_star(r);
  std::vector<char> zero(static_cast<std::size_t>(K.num_simplices(r)), 0);
  {
    const Eigen::VectorXi z = geometry_.zero_star_entries(r);
    for (Index i = 0; i < z.size(); ++i) zero[static_cast<std::size_t>(z[i])] = 1;
  }
  const std::vector<unsigned> faces = lexicographic_faces(n_, r);
  const IndexMatrixView ids = K.top_simplex_faces(r);
  const Index T = K.num_top_simplices();
  // The members of each cluster, roots first (counting sort by root).
  std::vector<Index> start(static_cast<std::size_t>(T) + 1, 0), member(static_cast<std::size_t>(T));
  for (Index t = 0; t < T; ++t) ++start[static_cast<std::size_t>(root_[t]) + 1];
  for (Index t = 0; t < T; ++t) start[static_cast<std::size_t>(t) + 1] += start[static_cast<std::size_t>(t)];
  {
    std::vector<Index> next(start.begin(), start.end() - 1);
    for (Index t = 0; t < T; ++t) member[static_cast<std::size_t>(next[static_cast<std::size_t>(root_[t])]++)] = t;
  }
  const int C = size(r);
  Eigen::MatrixXd a(T, size(k));
  std::vector<Index> seen;
  std::vector<double> rows, rhs;
  Eigen::RowVectorXd e(C);
  std::vector<double> P(static_cast<std::size_t>((n_ + 1) * n_)), scratch(static_cast<std::size_t>(n_ * n_ + 1));
  Eigen::MatrixXd A;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  Eigen::VectorXd form(size(k));
  for (Index root = 0; root < T; ++root) {
    const std::size_t begin = static_cast<std::size_t>(start[static_cast<std::size_t>(root)]),
                      end = static_cast<std::size_t>(start[static_cast<std::size_t>(root) + 1]);
    if (begin == end) continue;
    seen.clear(), rows.clear(), rhs.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const Index t = member[i];
      coordinates(t, P.data());
      for (std::size_t f = 0; f < faces.size(); ++f) {
        const Index id = ids(t, static_cast<Index>(f));
        if (zero[static_cast<std::size_t>(id)]) continue;
        if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
        seen.push_back(id);
        multivector(P.data(), faces[f], e.data(), scratch.data());
        for (int c = 0; c < C; ++c) rows.push_back(star[id] * e[c]);
        rhs.push_back(alpha[id]);
      }
    }
    const Index m = static_cast<Index>(rhs.size());
    A = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(rows.data(), m, C);
    const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), m);
    qr.setThreshold(1e-10);
    qr.compute(A);
    if (m < C || qr.rank() < C) {
      std::ostringstream message;
      message << who_ << ": the dual " << k << "-cochain does not determine a " << k << "-form at "
              << K.describe(n_, root) << ": the dual cells through its circumcentre"
              << (end - begin > 1 ? " (shared by " + std::to_string(end - begin) + " top simplices)" : std::string())
              << " span " << qr.rank() << " of " << C << " directions";
      throw InputError(message.str());
    }
    const Eigen::VectorXd q = qr.solve(b);
    hodge(r, q.data(), form.data());
    for (std::size_t i = begin; i < end; ++i) {
      const Index t = member[i];
      a.row(t) = orientation_[t] * form.transpose();
    }
  }
  return a;
}

Eigen::MatrixXd ConstantForms::wedge(int k, const Eigen::MatrixXd& a, int l, const Eigen::MatrixXd& b) const {
  const Index T = a.rows();
  const auto W = [&](int p, const Eigen::MatrixXd& x, int q, const Eigen::MatrixXd& y) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(T, size(p + q));
    const auto& I = masks_[static_cast<std::size_t>(p)];
    const auto& J = masks_[static_cast<std::size_t>(q)];
    for (std::size_t i = 0; i < I.size(); ++i)
      for (std::size_t j = 0; j < J.size(); ++j) {
        if (I[i] & J[j]) continue;
        const int to = index_[I[i] | J[j]];
        const double s = shuffle_sign(I[i], J[j]);
        for (Index t = 0; t < T; ++t) c(t, to) += s * (x(t, static_cast<Index>(i)) * y(t, static_cast<Index>(j)));
      }
    return c;
  };
  const double s = (k * l) % 2 == 0 ? 1.0 : -1.0;
  return 0.5 * (W(k, a, l, b) + s * W(l, b, k, a));
}

Eigen::VectorXd ConstantForms::to_dual(int m, const Eigen::MatrixXd& c) const {
  const SimplicialComplex& K = complex_;
  const int r = n_ - m;
  const Eigen::MatrixXd pieces = dual_pieces(geometry_, r);
  const Eigen::VectorXd& volume = geometry_.volume(r);
  const std::vector<unsigned> faces = lexicographic_faces(n_, r);
  const IndexMatrixView ids = K.top_simplex_faces(r);
  const double sign = (m * (n_ - m)) % 2 == 0 ? 1.0 : -1.0;  // ⋆⁻¹ = (−1)^{m(n−m)} ⋆ on m-forms
  Eigen::VectorXd out = Eigen::VectorXd::Zero(K.num_simplices(r));
  Eigen::VectorXd e(size(r)), q(size(r));
  Eigen::RowVectorXd row(size(m));
  std::vector<double> P(static_cast<std::size_t>((n_ + 1) * n_)), scratch(static_cast<std::size_t>(n_ * n_ + 1));
  for (Index t = 0; t < c.rows(); ++t) {
    row = c.row(t);
    hodge(m, row.data(), q.data());
    q *= orientation_[t] * sign;
    coordinates(t, P.data());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Index id = ids(t, static_cast<Index>(f));
      multivector(P.data(), faces[f], e.data(), scratch.data());
      out[id] += pieces(t, static_cast<Index>(f)) / volume[id] * e.dot(q);
    }
  }
  return out;
}

Eigen::MatrixXd ConstantForms::vectors(const Eigen::MatrixXd& a) const {
  if (N_ == n_) return a;
  Eigen::MatrixXd field(a.rows(), N_);
  for (Index t = 0; t < a.rows(); ++t)
    field.row(t) =
        (frame_[static_cast<std::size_t>(frame_of_[static_cast<std::size_t>(t)])] * a.row(t).transpose()).transpose();
  return field;
}

Eigen::MatrixXd ConstantForms::covectors(const Eigen::MatrixXd& field) const {
  if (N_ == n_) return field;
  Eigen::MatrixXd a(field.rows(), n_);
  for (Index t = 0; t < field.rows(); ++t)
    a.row(t) = field.row(t) * frame_[static_cast<std::size_t>(frame_of_[static_cast<std::size_t>(t)])];
  return a;
}

}  // namespace dec::detail
