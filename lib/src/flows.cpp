// Cochains under simplicial maps (flows.hpp).

#include <dec/flows.hpp>

#include <dec/error.hpp>

#include "local_faces.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace dec {
namespace {

// The image of a simplex's vertices: its id in `to` and the sign of its
// order against the reference one, or id −1 when degenerate, −2 when it
// is no simplex of `to`.
std::pair<Index, int> image(const SimplicialComplex& to, const Eigen::VectorXi& vertex, const IndexMatrixView& s,
                            Index row) {
  std::vector<int> w;
  for (Index j = 0; j < s.cols(); ++j) w.push_back(vertex[s(row, j)]);
  int sign = 1;
  for (std::size_t a = 0; a < w.size(); ++a)
    for (std::size_t b = a + 1; b < w.size(); ++b) {
      if (w[a] == w[b]) return {-1, 0};
      if (w[a] > w[b]) sign = -sign;
    }
  const Index id = to.find_simplex(w);
  return {id < 0 ? -2 : id, sign};
}

}  // namespace

SimplicialMap::SimplicialMap(const SimplicialComplex& from, const SimplicialComplex& to, Eigen::VectorXi vertex)
    : from_(&from), to_(&to), vertex_(std::move(vertex)) {
  if (vertex_.size() != from.num_vertices()) {
    std::ostringstream message;
    message << "SimplicialMap: " << vertex_.size() << " vertex images for " << from.num_vertices() << " vertices";
    throw InputError(message.str());
  }
  for (Index v = 0; v < vertex_.size(); ++v)
    if (vertex_[v] < 0 || vertex_[v] >= to.num_vertices()) {
      std::ostringstream message;
      message << "SimplicialMap: " << from.describe(0, v) << " goes to vertex " << vertex_[v] << ", not in 0.."
              << to.num_vertices() - 1;
      throw InputError(message.str());
    }
  // Every top simplex onto a simplex (then so is every face: faces of a
  // simplex of `to` are in `to`).
  const int n = from.dimension();
  const IndexMatrixView top = from.simplices(n);
  for (Index t = 0; t < top.rows(); ++t) {
    std::vector<int> w;
    for (int j = 0; j <= n; ++j) w.push_back(vertex_[top(t, j)]);
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    if (static_cast<int>(w.size()) - 1 > to.dimension() || to.find_simplex(w) < 0) {
      std::ostringstream message;
      message << "SimplicialMap: " << from.describe(n, t) << " goes to vertices [";
      for (std::size_t i = 0; i < w.size(); ++i) message << (i ? " " : "") << w[i];
      message << "], which span no simplex of the target";
      throw InputError(message.str());
    }
  }
}

SparseMatrix SimplicialMap::pull_back_matrix(int k) const {
  if (k < 0 || k > std::min(from_->dimension(), to_->dimension()))
    throw InputError("SimplicialMap: degree " + std::to_string(k) + " is outside 0.." +
                     std::to_string(std::min(from_->dimension(), to_->dimension())));
  const IndexMatrixView s = from_->simplices(k);
  std::vector<Eigen::Triplet<double>> entries;
  for (Index i = 0; i < s.rows(); ++i) {
    const auto [id, sign] = image(*to_, vertex_, s, i);
    if (id >= 0) entries.emplace_back(i, id, sign);
  }
  SparseMatrix P(s.rows(), to_->num_simplices(k));
  P.setFromTriplets(entries.begin(), entries.end());
  return P;
}

Eigen::VectorXd SimplicialMap::pull_back(int k, const Eigen::VectorXd& alpha) const {
  const SparseMatrix P = pull_back_matrix(k);
  if (alpha.size() != P.cols())
    throw InputError("SimplicialMap::pull_back: the " + std::to_string(k) + "-cochain has " +
                     std::to_string(alpha.size()) + " values, the target " + std::to_string(P.cols()) + " " +
                     std::to_string(k) + "-simplices");
  return P * alpha;
}

Eigen::VectorXd SimplicialMap::push_forward(int k, const Eigen::VectorXd& chain) const {
  const SparseMatrix P = pull_back_matrix(k);
  if (chain.size() != P.rows())
    throw InputError("SimplicialMap::push_forward: the " + std::to_string(k) + "-chain has " +
                     std::to_string(chain.size()) + " values, the source " + std::to_string(P.rows()) + " " +
                     std::to_string(k) + "-simplices");
  return P.transpose() * chain;
}

}  // namespace dec

// --- piecewise-linear maps --------------------------------------------------

namespace dec {
namespace {

// A half-space of the parameter domain of a mapped k-simplex (y ∈ R^k,
// x = P_0 + F y): c + d·y ≥ 0, a barycentric coordinate of a target
// simplex along the image; values down to −tol count as inside.
struct HalfSpace {
  double c;
  Eigen::Vector3d d;  // entries past k are 0
  double tol;
  double at(const Eigen::Vector3d& y) const { return c + d.dot(y); }
};

using Polygon = std::vector<Eigen::Vector3d>;  // parameter points in cyclic order (z = 0 when k = 2)
using Polyhedron = std::vector<Polygon>;       // its faces

// Sutherland–Hodgman: the part of a convex polygon in h. A crossing is
// computed from its kept end (or is that end, when on the plane to tol),
// so the two faces of a polyhedron through an edge get the same point, bit
// for bit. `cap` collects the result's points on the plane h = 0.
Polygon clip(const Polygon& polygon, const HalfSpace& h, Polygon* cap) {
  Polygon out;
  const std::size_t m = polygon.size();
  out.reserve(m + 1);
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d& a = polygon[i];
    const Eigen::Vector3d& b = polygon[(i + 1) % m];
    const double va = h.at(a), vb = h.at(b);
    const bool in_a = va >= -h.tol, in_b = vb >= -h.tol;
    if (in_a) {
      out.push_back(a);
      if (cap && va <= h.tol) cap->push_back(a);
    }
    if (in_a != in_b) {
      const Eigen::Vector3d& p = in_a ? a : b;
      const Eigen::Vector3d& q = in_a ? b : a;
      const double vp = in_a ? va : vb, vq = in_a ? vb : va;
      // A kept end on the plane (to tol) is the crossing itself.
      out.push_back(vp <= h.tol ? p : Eigen::Vector3d(p + std::min(1.0, vp / (vp - vq)) * (q - p)));
      if (cap) cap->push_back(out.back());
    }
  }
  return out;
}

// The part of a convex polyhedron in h: each face clipped, and the cap (the
// distinct points on the plane, in angular order about their mean) added.
Polyhedron clip(const Polyhedron& faces, const HalfSpace& h) {
  bool outside = false;
  for (const Polygon& f : faces)
    for (const Eigen::Vector3d& y : f) outside = outside || h.at(y) < -h.tol;
  if (!outside) return faces;
  Polyhedron out;
  Polygon cap;
  out.reserve(faces.size() + 1);
  cap.reserve(2 * faces.size() + 2);
  for (const Polygon& f : faces) {
    Polygon g = clip(f, h, &cap);
    if (g.size() >= 3) out.push_back(std::move(g));
  }
  const auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(cap.begin(), cap.end(), less);
  cap.erase(std::unique(cap.begin(), cap.end()), cap.end());
  if (cap.size() >= 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& y : cap) mean += y / static_cast<double>(cap.size());
    const Eigen::Vector3d normal = h.d.normalized();
    Eigen::Index axis = 0;
    normal.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d e1 = normal.cross(Eigen::Vector3d::Unit(axis)).normalized(), e2 = normal.cross(e1);
    std::vector<std::pair<double, Eigen::Vector3d>> around;
    for (const Eigen::Vector3d& y : cap) around.emplace_back(std::atan2((y - mean).dot(e2), (y - mean).dot(e1)), y);
    std::sort(around.begin(), around.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < cap.size(); ++i) cap[i] = around[i].second;
    out.push_back(std::move(cap));
  }
  return out;
}

// A direction in general position: a piece of an image lying in a facet of
// the target (a triangle of a 3D map in a face of L) belongs to the simplex
// on the side this direction points to, as if the image were moved by an
// infinitesimal multiple of it, so the two simplices through the facet do
// not both count it. (1, √2, √3)/√6: 1, √2 and √3 are independent over the
// rationals, so no facet with a normal of integer (grid) directions is
// parallel to it.
const double kGenericDirection[3] = {0.4082482904638631, 0.5773502691896258, 0.7071067811865476};

// Small matrices (at most 4 × 4) without heap allocation.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;

}  // namespace

// Point location and segment walks in a flat complex: a bucket grid over
// the bounding box (each top simplex in the buckets its box overlaps), the
// barycentric gradients of each simplex, and its neighbours across facets.
struct PiecewiseLinearMap::Locator {
  const SimplicialComplex& K;
  int n;
  Eigen::RowVectorXd lo, cell;
  Eigen::VectorXi cells;
  std::vector<std::vector<Index>> buckets;
  std::vector<Eigen::MatrixXd> gradients;  // per top simplex: N × (n+1), ∇λ of its sorted vertices
  std::vector<double> determinant;         // per top simplex: det[x_j − x_0] (n! × signed volume, sorted order)
  Eigen::MatrixXd box_lo, box_hi;          // #T × n: each top simplex's bounding box
  Eigen::MatrixXi neighbour;               // #T × (n+1): across the facet opposite local vertex i, or −1

  explicit Locator(const SimplicialComplex& complex) : K(complex), n(complex.dimension()) {
    const PositionMatrix& x = K.positions();
    const IndexMatrixView top = K.simplices(n);
    const Index T = top.rows();
    lo = x.colwise().minCoeff();
    const Eigen::RowVectorXd hi = x.colwise().maxCoeff();
    // About one simplex per bucket.
    const double per_side = std::max(1.0, std::floor(std::pow(static_cast<double>(T), 1.0 / n)));
    cells = Eigen::VectorXi::Constant(n, static_cast<int>(per_side));
    cell = ((hi - lo) / per_side).cwiseMax(1e-300);
    long long total = 1;
    for (int c = 0; c < n; ++c) total *= cells[c];
    buckets.resize(static_cast<std::size_t>(total));
    gradients.resize(static_cast<std::size_t>(T));
    determinant.resize(static_cast<std::size_t>(T));
    box_lo.resize(T, n), box_hi.resize(T, n);
    for (Index t = 0; t < T; ++t) {
      Eigen::RowVectorXd a = x.row(top(t, 0)), b = a;
      Eigen::MatrixXd E(n, n);
      for (int j = 1; j <= n; ++j) {
        a = a.cwiseMin(x.row(top(t, j)));
        b = b.cwiseMax(x.row(top(t, j)));
        E.col(j - 1) = (x.row(top(t, j)) - x.row(top(t, 0))).transpose();
      }
      const double det = E.determinant();
      if (!(std::abs(det) > 1e-14 * E.colwise().norm().prod()))
        throw InputError("PiecewiseLinearMap: the target's " + K.describe(n, t) + " has zero volume");
      Eigen::MatrixXd g(n, n + 1);
      g.rightCols(n) = E.inverse().transpose();  // ∇λ_j = rows of E⁻¹ (j ≥ 1)
      g.col(0) = -g.rightCols(n).rowwise().sum();
      gradients[static_cast<std::size_t>(t)] = g;
      determinant[static_cast<std::size_t>(t)] = det;
      box_lo.row(t) = a, box_hi.row(t) = b;
      Eigen::VectorXi first(n), last(n);
      for (int c = 0; c < n; ++c) first[c] = bucket_coordinate(a[c], c), last[c] = bucket_coordinate(b[c], c);
      for_each_bucket(first, last, [&](long long id) { buckets[static_cast<std::size_t>(id)].push_back(t); });
    }
    // Neighbours through the facets (two cofaces at most in a manifold).
    neighbour = Eigen::MatrixXi::Constant(T, n + 1, -1);
    const SparseMatrix& B = K.boundary(n);  // facets × T
    const SparseMatrix Bt = B.transpose();  // T × facets: column f lists its cofaces
    const IndexMatrixView facets_of = K.top_simplex_faces(n - 1);
    for (Index t = 0; t < T; ++t)
      for (int i = 0; i <= n; ++i) {
        // Local facet opposite vertex i: the lexicographic (n)-subsets of
        // {0..n} leave out n, n−1, …, 0 in that order.
        const Index f = facets_of(t, n - i);
        for (SparseMatrix::InnerIterator it(Bt, f); it; ++it)
          if (it.row() != t) neighbour(t, i) = static_cast<int>(it.row());
      }
    // An embedding: across each inner facet the neighbour lies on the far
    // side. A fold would count pieces twice and send the walks back and forth.
    for (Index t = 0; t < T; ++t)
      for (int i = 0; i <= n; ++i) {
        const Index u = neighbour(t, i);
        if (u < 0) continue;
        for (int j = 0; j <= n; ++j)
          if (neighbour(u, j) == t && barycentric(t, x.row(top(u, j)).transpose())[i] > -1e-12) {
            std::ostringstream message;
            message << "PiecewiseLinearMap: the target folds over itself: " << K.describe(n, t) << " and "
                    << K.describe(n, u) << " lie on the same side of their common facet";
            throw InputError(message.str());
          }
      }
  }

  int bucket_coordinate(double v, int c) const {
    const int i = static_cast<int>(std::floor((v - lo[c]) / cell[c]));
    return std::clamp(i, 0, cells[c] - 1);
  }
  template <class F>
  void for_each_bucket(const Eigen::VectorXi& first, const Eigen::VectorXi& last, F&& f) const {
    Eigen::VectorXi i = first;
    while (true) {
      long long id = 0;
      for (int c = n - 1; c >= 0; --c) id = id * cells[c] + i[c];
      f(id);
      int c = 0;
      while (c < n && i[c] == last[c]) i[c] = first[c], ++c;
      if (c == n) return;
      ++i[c];
    }
  }

  Eigen::VectorXd barycentric(Index t, const Eigen::VectorXd& p) const {
    const IndexMatrixView top = K.simplices(n);
    const Eigen::VectorXd x0 = K.positions().row(top(t, 0)).transpose();
    const Eigen::MatrixXd& g = gradients[static_cast<std::size_t>(t)];
    Eigen::VectorXd lambda(n + 1);
    lambda.tail(n) = g.rightCols(n).transpose() * (p - x0);
    lambda[0] = 1 - lambda.tail(n).sum();
    return lambda;
  }

  // The top simplex holding p (the one whose smallest coordinate is
  // largest among those of p's bucket), or −1 outside |K|.
  Index locate(const Eigen::VectorXd& p) const {
    Eigen::VectorXi at(n);
    for (int c = 0; c < n; ++c) {
      if (p[c] < lo[c] - 1e-9 * cell[c] * cells[c] || p[c] > lo[c] + (cell[c] * cells[c]) * (1 + 1e-9)) return -1;
      at[c] = bucket_coordinate(p[c], c);
    }
    long long id = 0;
    for (int c = n - 1; c >= 0; --c) id = id * cells[c] + at[c];
    Index best = -1;
    double best_min = -std::numeric_limits<double>::infinity();
    for (Index t : buckets[static_cast<std::size_t>(id)]) {
      const double m = barycentric(t, p).minCoeff();
      if (m > best_min) best_min = m, best = t;
    }
    return best_min >= -1e-10 ? best : -1;
  }

  // ∫ over [p, q] of the Whitney form of α: the segment walked through the
  // simplices from t (which holds p), each piece by the midpoint rule.
  // False when the segment leaves |K|.
  bool integrate(Index t, const Eigen::VectorXd& p, const Eigen::VectorXd& q, const Eigen::VectorXd& alpha,
                 double& value) const {
    const IndexMatrixView edges_of = K.top_simplex_faces(1);
    const detail::LocalFaces& local = local_faces();
    const Eigen::VectorXd d = q - p;
    value = 0;
    double s = 0;
    for (Index steps = 0; s < 1 && steps < 4 * K.num_top_simplices() + 8; ++steps) {
      const Eigen::VectorXd lambda = barycentric(t, p + s * d);
      const Eigen::MatrixXd& g = gradients[static_cast<std::size_t>(t)];
      const Eigen::VectorXd rate = g.transpose() * d;  // dλ/ds
      // A rate that is round-off (the segment runs along the facet, an edge
      // of the target itself) is no exit.
      const double tangential = 1e-12 * rate.cwiseAbs().maxCoeff();
      double exit = 1;
      int through = -1;
      for (int i = 0; i <= n; ++i)
        if (rate[i] < -tangential) {
          const double hit = s + std::max(0.0, lambda[i]) / -rate[i];
          if (hit < exit) exit = hit, through = i;
        }
      // The piece [s, exit] in t: Wα·d at its midpoint.
      const Eigen::VectorXd mid = barycentric(t, p + 0.5 * (s + exit) * d);
      double w = 0;
      for (int j = 0; j < local.count(1); ++j) {
        const int* ab = local.positions(1, j);
        w += alpha[edges_of(t, j)] * (mid[ab[0]] * rate[ab[1]] - mid[ab[1]] * rate[ab[0]]);
      }
      value += (exit - s) * w;
      s = exit;
      if (through < 0 || s >= 1) return true;
      const Index next = neighbour(t, through);
      if (next < 0) return (1 - s) * d.norm() <= 1e-12 * (cell.norm() + d.norm());  // left |K| (or ends on it)
      t = next;
    }
    return s >= 1;
  }

  // ∫ over the image of a k-simplex (k ≥ 2, corners P: N × (k+1) in its
  // reference order) of the Whitney k-form of α. The parameter simplex
  // {y ≥ 0, Σ y ≤ 1} (x = P_0 + F y) is clipped against every top simplex
  // of the buckets the image's box meets (`seen` marks those done for
  // `stamp`) and each piece integrated exactly: a Whitney top form is
  // constant, a Whitney 2-form in 3D affine (the area and first moment of
  // the piece). False when the pieces do not cover the parameter simplex
  // (the image leaves |K|).
  bool integrate(int k, const Eigen::MatrixXd& P, const Eigen::VectorXd& alpha, std::vector<Index>& seen, Index stamp,
                 double& value) const {
    const Small F = P.rightCols(k).colwise() - P.col(0);
    const double det_F = k == n ? F.determinant() : 0;
    const Eigen::VectorXd low = P.rowwise().minCoeff(), high = P.rowwise().maxCoeff();
    Eigen::VectorXi first(n), last(n);
    for (int c = 0; c < n; ++c) first[c] = bucket_coordinate(low[c], c), last[c] = bucket_coordinate(high[c], c);
    const double margin = 1e-9 * cell.maxCoeff();  // boxes touching to round-off are tested too
    double covered = 0;
    value = 0;
    for_each_bucket(first, last, [&](long long id) {
      for (Index t : buckets[static_cast<std::size_t>(id)]) {
        if (seen[static_cast<std::size_t>(t)] == stamp) continue;
        seen[static_cast<std::size_t>(t)] = stamp;
        bool apart = false;
        for (int c = 0; c < n && !apart; ++c)
          apart = box_hi(t, c) < low[c] - margin || box_lo(t, c) > high[c] + margin;
        if (apart) continue;
        double measure = 0;
        value += piece(t, k, P, F, det_F, alpha, measure);
        covered += measure;
      }
    });
    return covered >= (1 - 1e-9) / detail::factorial(k);
  }

  // The part of the image in top simplex t: its parameter measure and the
  // integral of t's Whitney form of α over it (0 and 0 when they miss).
  // det_F: det F when k = n (W_t, n! dλ_1 ∧ … ∧ dλ_n, on F is n! det F / det E_t).
  double piece(Index t, int k, const Eigen::MatrixXd& P, const Small& F, double det_F, const Eigen::VectorXd& alpha,
               double& measure) const {
    const Eigen::MatrixXd& g = gradients[static_cast<std::size_t>(t)];
    const Eigen::Index x0 = K.simplices(n)(t, 0);
    const Small offset = P.col(0) - K.positions().row(x0).transpose();
    Small lambda0 = g.transpose() * offset;  // (n+1) × 1, λ_i(P_0) − λ_i(x_0)
    lambda0(0, 0) += 1;
    const Small D = g.transpose() * F;  // (n+1) × k: dλ_i(F_j)
    HalfSpace active[4];
    int count = 0;
    for (int i = 0; i <= n; ++i) {
      double low = lambda0(i, 0), high = lambda0(i, 0);  // over the corners
      for (int j = 0; j < k; ++j) {
        low = std::min(low, lambda0(i, 0) + D(i, j));
        high = std::max(high, lambda0(i, 0) + D(i, j));
      }
      HalfSpace h{lambda0(i, 0), Eigen::Vector3d::Zero(), 1e-12 * (1 + D.row(i).cwiseAbs().maxCoeff())};
      if (high < -h.tol) return 0;  // the image misses t
      if (low >= -h.tol) {
        // On the facet's plane throughout: t's unless the facet's other side
        // is the one the generic direction points to.
        if (high <= h.tol && neighbour(t, i) >= 0) {
          double towards = 0;
          for (int c = 0; c < n; ++c) towards += g(c, i) * kGenericDirection[c];
          if (towards <= 0) return 0;
        }
        continue;
      }
      h.d.head(k) = D.row(i).transpose();
      active[count++] = h;
    }
    const double volume_ratio = detail::factorial(n) * det_F / determinant[static_cast<std::size_t>(t)];  // k = n
    if (k == 3) {
      const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                            z = Eigen::Vector3d::UnitZ();
      Polyhedron body{{o, x, y}, {o, x, z}, {o, y, z}, {x, y, z}};
      for (int a = 0; a < count; ++a)
        if ((body = clip(body, active[a])).empty()) return 0;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double points = 0;
      for (const Polygon& f : body)
        for (const Eigen::Vector3d& p : f) mean += p, ++points;
      mean /= points;
      for (const Polygon& f : body)
        for (std::size_t m = 1; m + 1 < f.size(); ++m) {
          Eigen::Matrix3d M;
          M << f[0] - mean, f[m] - mean, f[m + 1] - mean;
          measure += std::abs(M.determinant()) / 6;
        }
      return alpha[t] * volume_ratio * measure;
    }
    Polygon polygon{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    for (int a = 0; a < count; ++a)
      if ((polygon = clip(polygon, active[a], nullptr)).size() < 3) return 0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();  // ∫ y over the piece
    for (std::size_t m = 1; m + 1 < polygon.size(); ++m) {
      const Eigen::Vector3d a = polygon[m] - polygon[0], b = polygon[m + 1] - polygon[0];
      const double area = 0.5 * (a[0] * b[1] - a[1] * b[0]);
      measure += area;
      moment += area * (polygon[0] + polygon[m] + polygon[m + 1]).head(2) / 3;
    }
    if (n == 2) return alpha[t] * volume_ratio * measure;
    // n = 3: Σ_faces α_f W_f(F_0, F_1) = Σ_i coefficient_i λ_i, affine in y.
    const IndexMatrixView faces_of = K.top_simplex_faces(2);
    const detail::LocalFaces& local = local_faces();
    const auto pair = [&](int p, int q) { return D(p, 0) * D(q, 1) - D(q, 0) * D(p, 1); };  // (dλ_p ∧ dλ_q)(F_0, F_1)
    Eigen::Vector4d coefficient = Eigen::Vector4d::Zero();
    for (int j = 0; j < local.count(2); ++j) {
      const int* abc = local.positions(2, j);
      const double w = 2 * alpha[faces_of(t, j)];
      coefficient[abc[0]] += w * pair(abc[1], abc[2]);
      coefficient[abc[1]] -= w * pair(abc[0], abc[2]);
      coefficient[abc[2]] += w * pair(abc[0], abc[1]);
    }
    double integral = 0;
    for (int i = 0; i <= n; ++i) integral += coefficient[i] * (lambda0(i, 0) * measure + D.row(i).dot(moment));
    return integral;
  }

  const detail::LocalFaces& local_faces() const {
    static thread_local std::unique_ptr<detail::LocalFaces> faces;
    if (!faces || faces->dimension() != n) faces = std::make_unique<detail::LocalFaces>(n);
    return *faces;
  }
};

PiecewiseLinearMap::PiecewiseLinearMap(const SimplicialComplex& from, const SimplicialComplex& to,
                                       Eigen::MatrixXd images)
    : from_(&from), to_(&to), images_(std::move(images)) {
  const int n = to.dimension();
  if (!to.has_positions() || (n != 2 && n != 3) || to.ambient_dimension() != n) {
    std::ostringstream message;
    message << "PiecewiseLinearMap: the target must be a flat 2- or 3-complex with positions (a " << n
            << "-complex in R^" << to.ambient_dimension() << " given)";
    throw InputError(message.str());
  }
  if (images_.rows() != from.num_vertices() || images_.cols() != n) {
    std::ostringstream message;
    message << "PiecewiseLinearMap: the images are " << images_.rows() << " x " << images_.cols() << ", not "
            << from.num_vertices() << " x " << n << " (one point per vertex of the source)";
    throw InputError(message.str());
  }
  locator_ = std::make_unique<Locator>(to);
  located_.resize(from.num_vertices());
  for (Index v = 0; v < from.num_vertices(); ++v) {
    located_[v] = static_cast<int>(locator_->locate(images_.row(v).transpose()));
    if (located_[v] < 0) {
      std::ostringstream message;
      message << "PiecewiseLinearMap: " << from.describe(0, v) << " goes to (" << images_.row(v)
              << "), outside the target";
      throw InputError(message.str());
    }
  }
}

PiecewiseLinearMap::~PiecewiseLinearMap() = default;

Eigen::VectorXd PiecewiseLinearMap::pull_back(int k, const Eigen::VectorXd& alpha) const {
  const SimplicialComplex& L = *to_;
  const int highest = std::min(from_->dimension(), L.dimension());
  if (k < 0 || k > highest)
    throw InputError("PiecewiseLinearMap::pull_back: degree " + std::to_string(k) + " is outside 0.." +
                     std::to_string(highest));
  if (alpha.size() != L.num_simplices(k)) {
    std::ostringstream message;
    message << "PiecewiseLinearMap::pull_back: the " << k << "-cochain has " << alpha.size()
            << " values, the target " << L.num_simplices(k);
    throw InputError(message.str());
  }
  const IndexMatrixView top = L.simplices(L.dimension());
  if (k == 0) {
    Eigen::VectorXd result(from_->num_vertices());
    for (Index v = 0; v < result.size(); ++v) {
      const Index t = located_[v];
      const Eigen::VectorXd lambda = locator_->barycentric(t, images_.row(v).transpose());
      double value = 0;
      for (Index j = 0; j < lambda.size(); ++j) value += lambda[j] * alpha[top(t, j)];
      result[v] = value;
    }
    return result;
  }
  const IndexMatrixView simplices = from_->simplices(k);
  Eigen::VectorXd result(simplices.rows());
  std::vector<Index> seen(k >= 2 ? static_cast<std::size_t>(L.num_top_simplices()) : 0, -1);
  Eigen::MatrixXd corners(L.dimension(), k + 1);
  for (Index s = 0; s < simplices.rows(); ++s) {
    double value = 0;
    bool inside = false;
    if (k == 1) {
      const Index a = simplices(s, 0), b = simplices(s, 1);
      inside = locator_->integrate(located_[a], images_.row(a).transpose(), images_.row(b).transpose(), alpha, value);
    } else {
      for (int j = 0; j <= k; ++j) corners.col(j) = images_.row(simplices(s, j)).transpose();
      inside = locator_->integrate(k, corners, alpha, seen, s, value);
    }
    if (!inside) {
      std::ostringstream message;
      message << "PiecewiseLinearMap::pull_back: the image of " << from_->describe(k, s) << " leaves the target";
      throw InputError(message.str());
    }
    result[s] = value;
  }
  return result;
}

}  // namespace dec
