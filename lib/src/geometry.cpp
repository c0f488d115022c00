#include <dec/error.hpp>
#include <dec/geometry.hpp>

#include "huge_pages.hpp"
#include "lazy.hpp"
#include "local_faces.hpp"
#include "parallel.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <type_traits>
#include <utility>
#include <sstream>
#include <vector>

namespace dec {

// The lazily built quantities (lazy.hpp), one slot per quantity and degree:
// a degree's volumes and circumcentres come from the same frames, and the
// dual volumes of all degrees from one pass over the top simplices.
struct Geometry::Shapes {
  Eigen::VectorXd volume;
  BarycentricMatrix bary;  // circumcentres (power centres), barycentric
};

struct Geometry::DualSums {
  std::vector<char> degrees;  // [k]: computed
  // [k], in the unit, for the degrees a pass was asked for (others empty);
  // scale: FlagSums::S, only when asked for.
  std::vector<Eigen::VectorXd> dual, scale;
};

// Shapes and DualSums are in the geometry's unit 2^e (unit_exponent());
// volume, dual_volume and star hold the values in lengths.
struct Geometry::Cache {
  std::recursive_mutex mutex;
  std::vector<std::shared_ptr<const Shapes>> shapes;
  // Dual volumes and their zero-test scales (FlagSums::S) in the unit.
  std::vector<std::shared_ptr<const Eigen::VectorXd>> dual_sum, dual_scale;
  std::vector<std::shared_ptr<const Eigen::VectorXd>> unit_volume, volume, dual_volume, star;
  detail::LocalFaces local;
  explicit Cache(int n)
      : shapes(n + 1), dual_sum(n + 1), dual_scale(n + 1), unit_volume(n + 1), volume(n + 1), dual_volume(n + 1),
        star(n + 1), local(n) {}
};

namespace {

using detail::factorial;

// Householder QR of the N × k column-major block `E` in place; the upper
// triangle of its first k rows is R (diagonal signs arbitrary). NC, KC > 0
// fix N and k at compile time (the hot cases: unrolled, the same
// operations in the same order, so the same numbers as the general code).
template <int NC, int KC>
void householder_r(double* E, int N_, int k_) {
  const int N = NC > 0 ? NC : N_, k = KC > 0 ? KC : k_;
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

// Volume and centre of a k-simplex from its frame R (k × k upper
// triangular, R(r, j) = R[j·ld + r], only the upper triangle read): writes
// |σ| = |det R| / k! and the k+1 barycentric coordinates of c(σ); false
// when the simplex is degenerate (det R zero or not finite).
// `weight_difference` (k entries w_{i+1} − w_0, or null for none) makes
// c(σ) the power centre: the point x of the hull with equal power
// |x − v_i|² − w_i to every vertex (Mullen et al. 2011, HOT §3; de Goes et
// al. 2014 §2.2). Subtracting |x − v_0|² − w_0 from each equation leaves
// the linear system 2 x·r_i = |r_i|² − (w_i − w_0), the circumcentre's
// with a shifted right-hand side: it has one solution whenever det R ≠ 0.
template <int KC, int LDC>
bool simplex_shape(const double* R, int k_, int ld_, const double* weight_difference, double* volume, double* bary) {
  const int k = KC > 0 ? KC : k_, ld = LDC > 0 ? LDC : ld_;
  double det = 1, kf = 1;
  for (int i = 0; i < k; ++i) det *= R[i * ld + i];
  for (int i = 2; i <= k; ++i) kf *= i;
  if (det == 0 || !std::isfinite(det)) return false;
  *volume = std::abs(det) / kf;
  // Circumcenter x in the frame (vertex 0 at the origin, vertex i at
  // column i of R): Rᵀx = ½ (|r_i|²), then λ_{1..k} = R⁻¹ x; the power
  // centre: Rᵀx = ½ (|r_i|² − (w_i − w_0)). Forward substitution in the
  // form x_i = ½R_ii − ½(w_i − w_0)/R_ii + Σ_{r<i} R_ri (½R_ri − x_r)/R_ii:
  // the same solution, but |r_i|² is never formed, so a needle's short
  // components are not lost beside the square of its long one (|r|² of
  // (2.5e8, 0.25) rounds the 0.0625 away; ½R_ri − x_r keeps it).
  double x[KC > 0 ? KC : 21];
  for (int i = 0; i < k; ++i) {
    const double Rii = R[i * ld + i];
    double b = 0;
    for (int r = 0; r < i; ++r) b += R[i * ld + r] * (0.5 * R[i * ld + r] - x[r]);
    x[i] = 0.5 * Rii + b / Rii;
    if (weight_difference) x[i] -= 0.5 * weight_difference[i] / Rii;
  }
  for (int i = k - 1; i >= 0; --i) {
    double v = x[i];
    for (int c2 = i + 1; c2 < k; ++c2) v -= R[c2 * ld + i] * x[c2];
    x[i] = v / R[i * ld + i];
  }
  double sum = 0;
  for (int i = 0; i < k; ++i) sum += bary[i + 1] = x[i];
  bary[0] = 1 - sum;
  return true;
}

// Volume and centre from the N × k edge vectors E (column j: vertex
// j+1 minus vertex 0), overwritten.
template <int NC, int KC>
bool shape_from_edges(double* E, int N, int k, const double* weight_difference, double* volume, double* bary) {
  householder_r<NC, KC>(E, N, k);
  return simplex_shape<KC, NC>(E, k, N, weight_difference, volume, bary);
}

using ShapeFunction = bool (*)(double* E, int N, int k, const double* weight_difference, double* volume,
                               double* bary);

// The k differences w(vertex(i+1)) − w(vertex(0)) of a k-face's vertex
// weights, into `out`; null (the circumcentre) without weights.
// `unit2` (2^−2e, the unit of length² of the frame) scales them exactly.
template <class VertexOf>
const double* weight_differences(const Eigen::VectorXd& weights, int k, VertexOf vertex, double unit2, double* out) {
  if (weights.size() == 0) return nullptr;
  const double w0 = weights[vertex(0)];
  for (int i = 0; i < k; ++i) out[i] = (weights[vertex(i + 1)] - w0) * unit2;
  return out;
}

ShapeFunction shape_function(int N, int k) {
  if (N == 3 && k == 1) return &shape_from_edges<3, 1>;
  if (N == 3 && k == 2) return &shape_from_edges<3, 2>;
  if (N == 3 && k == 3) return &shape_from_edges<3, 3>;
  if (N == 2 && k == 1) return &shape_from_edges<2, 1>;
  if (N == 2 && k == 2) return &shape_from_edges<2, 2>;
  return &shape_from_edges<0, 0>;
}

// The frame R (k × k upper triangular, column-major) of a k-face of a top
// simplex, given by its vertex positions `pos` in the top simplex: from a
// Householder QR of its edge vectors, or the Cholesky factor of the Gram
// matrix G_ij = (l_0i² + l_0j² − l_ij²)/2 of its squared edge lengths.
// Returns false when the Gram matrix is not positive definite.
class FrameBuilder {
 public:
  // `unit` = 2^−e: lengths are measured in the geometry's unit 2^e
  // (an exact power of two, Geometry's constructor).
  FrameBuilder(const SimplicialComplex& K, const Eigen::VectorXd& lengths, const Eigen::VectorXd& weights,
               const detail::LocalFaces& local, double unit)
      : K_(K), lengths_(lengths), weights_(weights), unit_(unit), verts_(K.top_simplex_faces(0)),
        edges_(K.dimension() >= 1 && lengths.size() > 0 ? K.top_simplex_faces(1) : K.top_simplex_faces(0)),
        n_(K.dimension()), N_(static_cast<int>(K.positions().cols())), edge_of_((n_ + 1) * (n_ + 1), -1) {
    for (int a = 0; a <= n_; ++a)
      for (int b = a + 1; b <= n_; ++b) edge_of_[a * (n_ + 1) + b] = local.index(1, (1u << a) | (1u << b));
  }
  bool build(Index t, int k, const int* pos, double* R) {
    if (lengths_.size() == 0) {
      const PositionMatrix& X = K_.positions();
      E_.resize(static_cast<std::size_t>(std::max(N_, k)) * k);
      const int v0 = verts_(t, pos[0]);
      for (int j = 0; j < k; ++j)
        for (int r = 0; r < N_; ++r) E_[j * N_ + r] = (X(verts_(t, pos[j + 1]), r) - X(v0, r)) * unit_;
      householder_r<0, 0>(E_.data(), N_, k);
      for (int j = 0; j < k; ++j)
        for (int r = 0; r < k; ++r) R[j * k + r] = r <= j ? E_[j * N_ + r] : 0.0;
      return true;
    }
    auto l2 = [&](int a, int b) {
      const double l = lengths_[edges_(t, edge_of_[pos[a] * (n_ + 1) + pos[b]])] * unit_;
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
  // Volume and centre (k+1 barycentric coordinates) of the k-face `pos`
  // of top simplex t; false when degenerate.
  bool shape(Index t, int k, const int* pos, double* volume, double* bary) {
    R_.resize(static_cast<std::size_t>(k) * k);
    dw_.resize(static_cast<std::size_t>(k));
    const double* dw = weight_differences(weights_, k, [&](int i) { return verts_(t, pos[i]); }, unit_ * unit_, dw_.data());
    return build(t, k, pos, R_.data()) && simplex_shape<0, 0>(R_.data(), k, k, dw, volume, bary);
  }

 private:
  const SimplicialComplex& K_;
  const Eigen::VectorXd& lengths_;
  const Eigen::VectorXd& weights_;
  double unit_;
  IndexMatrixView verts_, edges_;
  int n_, N_;
  std::vector<int> edge_of_;
  std::vector<double> E_, R_, dw_;
};

// Flag sums of one top simplex in closed form, for the common cases
// (triangles in R^2 or R^3, tetrahedra in R^3, with positions). The same
// quantities as the frame-based recursion below, from the edge vectors
// (coordinate differences: translation-invariant, accurate far from the
// origin) by the textbook formulas:
//   h(edge ⊂ triangle) = |e| cot θ / 2 = |e| (u·w) / (2 |u × w|), θ the
//     angle opposite e between the edges u, w (signed: negative when θ
//     is obtuse, the circumcenter beyond e);
//   h(triangle ⊂ tetrahedron) = signed distance from the circumcenter
//     c = p0 + (|a|² b×c + |b|² c×a + |c|² a×b) / (2 a·(b×c)) to the
//     triangle's plane, positive towards the opposite vertex;
//   h(vertex ⊂ edge) = |e| / 2.
// Equal to the recursion up to round-off (tests compare both with each
// other and with explicit flag simplices); ~5× cheaper, with no per-face
// QR. Outputs P[j][c] in local face order (LocalFaces: lexicographic
// subsets). False, leaving the simplex to the recursion, unless it is
// well shaped: 6|T| ≥ 10^-2 l_max³, 2|t| ≥ 10^-2 l_max² (a regular
// tetrahedron has 0.71, a Kuhn one 0.19; then every face and edge is
// well shaped too). On needles and slivers below that the circumcenter
// formula cancels (errors up to ε·aspect², where the QR frames stay
// backward stable); above it, against quad-precision flag sums on random
// shapes, its errors stay below 1e-13 like those of the recursion.
constexpr double well_shaped = 1e-2;
struct Vec3 {
  double x, y, z;
};
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Tetrahedron p0..p3 (sorted vertex order). Local edges 01 02 03 12 13 23,
// triangles 012 013 023 123. S0..S2: the zero-test scales of FlagSums,
// computed only with Scale (a star needs P alone; its zero test, S too).
template <bool Scale>
bool tetrahedron_flags(const Vec3* p, double* P0, double* P1, double* P2, double* S0, double* S1, double* S2) {
  const Vec3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const Vec3 e12 = p[2] - p[1], e13 = p[3] - p[1], e23 = p[3] - p[2];
  const double aa = dot(a, a), bb = dot(b, b), cc = dot(c, c);
  const double l[6] = {std::sqrt(aa), std::sqrt(bb), std::sqrt(cc),
                       std::sqrt(dot(e12, e12)), std::sqrt(dot(e13, e13)), std::sqrt(dot(e23, e23))};
  const Vec3 n0 = cross(a, b), n1 = cross(a, c), n2 = cross(b, c), n3 = cross(e12, e13);
  const double area2[4] = {std::sqrt(dot(n0, n0)), std::sqrt(dot(n1, n1)), std::sqrt(dot(n2, n2)),
                           std::sqrt(dot(n3, n3))};
  const double D = dot(a, n2);  // 6 × signed volume
  const double check = D * l[0] * l[1] * l[2] * l[3] * l[4] * l[5] * area2[0] * area2[1] * area2[2] * area2[3];
  if (check == 0 || !std::isfinite(check)) return false;
  const double longest = std::max({l[0], l[1], l[2], l[3], l[4], l[5]});
  if (!(std::abs(D) >= well_shaped * longest * longest * longest)) return false;
  // u = 2D (c − p0); heights u·n / (2|D| |n|), signed towards the opposite
  // vertex (a·n2 = c·n0 = D, b·n1 = −D; for 123, p0 − p1 = −a, a·n3 = D).
  const Vec3 u = {aa * n2.x - bb * n1.x + cc * n0.x, aa * n2.y - bb * n1.y + cc * n0.y,
                  aa * n2.z - bb * n1.z + cc * n0.z};
  const Vec3 u1 = {u.x - 2 * D * a.x, u.y - 2 * D * a.y, u.z - 2 * D * a.z};  // 2D (c − p1)
  const double r = 1 / (2 * std::abs(D));
  double inverse_area2[4];
  for (int i = 0; i < 4; ++i) inverse_area2[i] = 1 / area2[i];
  P2[0] = dot(u, n0) * r * inverse_area2[0];
  P2[1] = -dot(u, n1) * r * inverse_area2[1];
  P2[2] = dot(u, n2) * r * inverse_area2[2];
  P2[3] = -dot(u1, n3) * r * inverse_area2[3];
  // h(e ⊂ T) P(T) = |e| (u·w) g_T with g_T = P(T) / (2 |n_T|); u·w the
  // dot product of T's edges at the vertex opposite e.
  double g[4];
  for (int i = 0; i < 4; ++i) g[i] = 0.5 * P2[i] * inverse_area2[i];
  P1[0] = l[0] * (dot(b, e12) * g[0] + dot(c, e13) * g[1]);    // 01 in 012 (at 2), 013 (at 3)
  P1[1] = l[1] * (-dot(a, e12) * g[0] + dot(c, e23) * g[2]);   // 02 in 012 (at 1), 023 (at 3)
  P1[2] = l[2] * (-dot(a, e13) * g[1] - dot(b, e23) * g[2]);   // 03 in 013 (at 1), 023 (at 2)
  P1[3] = l[3] * (dot(a, b) * g[0] + dot(e13, e23) * g[3]);    // 12 in 012 (at 0), 123 (at 3)
  P1[4] = l[4] * (dot(a, c) * g[1] - dot(e12, e23) * g[3]);    // 13 in 013 (at 0), 123 (at 2)
  P1[5] = l[5] * (dot(b, c) * g[2] + dot(e12, e13) * g[3]);    // 23 in 023 (at 0), 123 (at 1)
  double m[6];
  for (int e = 0; e < 6; ++e) m[e] = 0.5 * l[e] * P1[e];
  P0[0] = m[0] + m[1] + m[2];
  P0[1] = m[0] + m[3] + m[4];
  P0[2] = m[1] + m[3] + m[5];
  P0[3] = m[2] + m[4] + m[5];
  if constexpr (!Scale) return true;
  // Scales: max(|h|, altitude) per step; altitudes |D| / |n_t| of the
  // opposite vertex over triangle t, |n_t| / l_e over edge e in t, and l_e
  // (h = l_e / 2) for a vertex in e.
  for (int i = 0; i < 4; ++i) S2[i] = std::max(std::abs(P2[i]), std::abs(D) * inverse_area2[i]);
  auto step = [&](int e, double dot_at_opposite, int t) {  // max(|h(e ⊂ t)|, altitude) S(t)
    return std::max(std::abs(0.5 * l[e] * dot_at_opposite * inverse_area2[t]), area2[t] / l[e]) * S2[t];
  };
  S1[0] = step(0, dot(b, e12), 0) + step(0, dot(c, e13), 1);
  S1[1] = step(1, dot(a, e12), 0) + step(1, dot(c, e23), 2);
  S1[2] = step(2, dot(a, e13), 1) + step(2, dot(b, e23), 2);
  S1[3] = step(3, dot(a, b), 0) + step(3, dot(e13, e23), 3);
  S1[4] = step(4, dot(a, c), 1) + step(4, dot(e12, e23), 3);
  S1[5] = step(5, dot(b, c), 2) + step(5, dot(e12, e13), 3);
  double q[6];
  for (int e = 0; e < 6; ++e) q[e] = l[e] * S1[e];
  S0[0] = q[0] + q[1] + q[2];
  S0[1] = q[0] + q[3] + q[4];
  S0[2] = q[1] + q[3] + q[5];
  S0[3] = q[2] + q[4] + q[5];
  return true;
}

// Triangle p0..p2 in R^2 (z = 0) or R^3. Local edges 01 02 12.
template <bool Scale>
bool triangle_flags(const Vec3* p, double* P0, double* P1, double* S0, double* S1) {
  const Vec3 a = p[1] - p[0], b = p[2] - p[0], e12 = p[2] - p[1];
  const double l[3] = {std::sqrt(dot(a, a)), std::sqrt(dot(b, b)), std::sqrt(dot(e12, e12))};
  const Vec3 normal = cross(a, b);
  const double area2 = std::sqrt(dot(normal, normal));
  const double check = l[0] * l[1] * l[2] * area2;
  if (check == 0 || !std::isfinite(check)) return false;
  const double longest = std::max({l[0], l[1], l[2]});
  if (!(area2 >= well_shaped * longest * longest)) return false;
  const double g = 0.5 / area2;
  P1[0] = l[0] * dot(b, e12) * g;   // 01, at 2
  P1[1] = -l[1] * dot(a, e12) * g;  // 02, at 1
  P1[2] = l[2] * dot(a, b) * g;     // 12, at 0
  double m[3];
  for (int e = 0; e < 3; ++e) m[e] = 0.5 * l[e] * P1[e];
  P0[0] = m[0] + m[1];
  P0[1] = m[0] + m[2];
  P0[2] = m[1] + m[2];
  if constexpr (!Scale) return true;
  double q[3];
  for (int e = 0; e < 3; ++e) q[e] = l[e] * (S1[e] = std::max(std::abs(P1[e]), area2 / l[e]));
  S0[0] = q[0] + q[1];
  S0[1] = q[0] + q[2];
  S0[2] = q[1] + q[2];
  return true;
}

// The volume of a k-simplex in R^N (k ≤ N ≤ 3) from its edge vectors
// from vertex 0 (E, k × N, in the unit) by the textbook formulas: |e|,
// |u × w| / 2, |a · (b × c)| / 6; −1 where the simplex is not well shaped
// (2|t| < 10⁻² l_max², 6|T| < 10⁻² l_max³, the gate of the closed-form flag
// sums) or degenerate, where the formulas cancel and the frame decides.
template <int N, int K>
double closed_form_volume(const double* E) {
  constexpr double gate = 1e-2;
  if constexpr (K == 1) {
    double s = 0;
    for (int r = 0; r < N; ++r) s += E[r] * E[r];
    const double v = std::sqrt(s);
    return v > 0 && std::isfinite(v) ? v : -1;
  } else if constexpr (K == 2) {
    const double* u = E;
    const double* w = E + N;
    double uu = 0, ww = 0, dd = 0;
    for (int r = 0; r < N; ++r) uu += u[r] * u[r], ww += w[r] * w[r], dd += (u[r] - w[r]) * (u[r] - w[r]);
    double twice = 0;
    if constexpr (N == 3) {
      const double cx = u[1] * w[2] - u[2] * w[1], cy = u[2] * w[0] - u[0] * w[2], cz = u[0] * w[1] - u[1] * w[0];
      twice = std::sqrt(cx * cx + cy * cy + cz * cz);
    } else {
      twice = std::abs(u[0] * w[1] - u[1] * w[0]);
    }
    return twice >= gate * std::max({uu, ww, dd}) && std::isfinite(twice) && twice > 0 ? 0.5 * twice : -1;
  } else {
    static_assert(K == 3 && N == 3, "closed forms up to tetrahedra in R^3");
    const double* a = E;
    const double* b = E + 3;
    const double* c = E + 6;
    const double det =
        a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    double l2 = 0;  // the longest of the six edges, squared
    const double* p[4] = {nullptr, a, b, c};
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        double s = 0;
        for (int r = 0; r < 3; ++r) {
          const double d = (p[j][r]) - (i == 0 ? 0.0 : p[i][r]);
          s += d * d;
        }
        l2 = std::max(l2, s);
      }
    const double six = std::abs(det);
    return six >= gate * l2 * std::sqrt(l2) && std::isfinite(six) && six > 0 ? six / 6 : -1;
  }
}

// P[j][c] = Σ over the flags σ^j = c ≺ … ≺ σ^n of top simplex t of the
// product of their heights (the dual volume inside t times (n−j)!), by
// dynamic programming from the top down:
//   P(σ^n) = 1,  P(σ^j) = Σ_{σ^{j+1} ⊃ σ^j} h(σ^j ⊂ σ^{j+1}) P(σ^{j+1}),
//   h = λ_opp(c(σ^{j+1})) (j+1) |σ^{j+1}| / |σ^j|  (signed height),
// with the volume and circumcenter of each face of t computed on the spot
// from the face's own frame, as `Geometry::volume` computes them (so the
// same numbers, without global per-face tables); or in closed form where
// there is one and the simplex is well shaped.
// With vertex weights the centres are power centres and the same
// recursion gives the power (orthogonal) dual: the power centre of
// σ^{j+1} projects orthogonally onto the hull of σ^j at σ^j's power centre
// (the projection p of x keeps the power differences, |x − v|² = |x − p|² +
// |p − v|² for v in the hull, so p has equal power to σ^j's vertices), so
// the elementary duals [c(σ^k), …, c(σ^n)] still have mutually orthogonal
// edges and volume Π h_j / (n−k)! (HOT §3; de Goes et al. 2014 §3;
// Glickenstein 2005). A top simplex whose vertices have equal weights has
// its circumcentres as power centres, faces included, and takes the closed
// forms as without weights: constant weights give the circumcentric
// duals bit for bit.
class FlagSums {
 public:
  FlagSums(const SimplicialComplex& K, const Eigen::VectorXd& lengths, const Eigen::VectorXd& weights,
           const detail::LocalFaces& local, double unit)
      : K_(K), local_(local), frames_(K, lengths, weights, local, unit), weights_(weights), unit_(unit),
        verts_(K.top_simplex_faces(0)), n_(K.dimension()),
        N_(static_cast<int>(K.positions().cols())), positions_(lengths.size() == 0), first_(n_ + 1), up_(n_ + 1),
        opposite_(n_ + 1), P_(n_ + 1), S_(n_ + 1), volume_(n_ + 1), bary_(n_ + 1), shape_(n_ + 1) {
    closed_form_ = positions_ && ((n_ == 3 && N_ == 3) || (n_ == 2 && (N_ == 2 || N_ == 3)));
    // Cofaces of local j-face c: entries [first[j][c], first[j][c+1]) of
    // up[j] / opposite[j] (local (j+1)-face, position of the vertex it adds).
    for (int j = 0; j < n_; ++j) {
      first_[j].assign(static_cast<std::size_t>(local.count(j)) + 1, 0);
      for (int c = 0; c < local.count(j + 1); ++c)
        for (int i = 0; i <= j + 1; ++i) ++first_[j][local.drop(j + 1, c, i) + 1];
      for (int c = 0; c < local.count(j); ++c) first_[j][c + 1] += first_[j][c];
      up_[j].resize(static_cast<std::size_t>(first_[j].back()));
      opposite_[j].resize(up_[j].size());
      std::vector<int> next(first_[j].begin(), first_[j].end() - 1);
      for (int c = 0; c < local.count(j + 1); ++c)
        for (int i = 0; i <= j + 1; ++i) {
          const int at = next[local.drop(j + 1, c, i)]++;
          up_[j][at] = c, opposite_[j][at] = i;
        }
    }
    for (int j = 0; j <= n_; ++j) {
      P_[j].resize(static_cast<std::size_t>(local.count(j)));
      S_[j].resize(static_cast<std::size_t>(local.count(j)));
      volume_[j].assign(static_cast<std::size_t>(local.count(j)), 1.0);
      bary_[j].assign(static_cast<std::size_t>(local.count(j)) * (j + 1), 1.0);
      shape_[j] = shape_function(N_, j);
    }
    coordinates_.resize(static_cast<std::size_t>(N_) * (n_ + 1));
    E_.resize(static_cast<std::size_t>(N_) * std::max(n_, 1));
    dw_.resize(static_cast<std::size_t>(std::max(n_, 1)));
  }
  // Fills P (and S, with `scale`) for top simplex t; false when one of its
  // faces is degenerate.
  bool compute(Index t, bool scale) {
    P_[n_][0] = 1;
    S_[n_][0] = 1;
    if (positions_) {
      const PositionMatrix& X = K_.positions();
      for (int i = 0; i <= n_; ++i)
        for (int r = 0; r < N_; ++r) coordinates_[i * N_ + r] = X(verts_(t, i), r) * unit_;
    }
    if (closed_form_ && equal_weights(t)) {
      Vec3 p[4];
      for (int i = 0; i <= n_; ++i) p[i] = {coordinates_[i * N_], coordinates_[i * N_ + 1], N_ == 3 ? coordinates_[i * N_ + 2] : 0.0};
      double* P0 = P_[0].data();
      double* S0 = S_[0].data();
      const bool done = n_ == 3 ? (scale ? tetrahedron_flags<true>(p, P0, P_[1].data(), P_[2].data(), S0,
                                                                   S_[1].data(), S_[2].data())
                                         : tetrahedron_flags<false>(p, P0, P_[1].data(), P_[2].data(), S0,
                                                                    S_[1].data(), S_[2].data()))
                                : (scale ? triangle_flags<true>(p, P0, P_[1].data(), S0, S_[1].data())
                                         : triangle_flags<false>(p, P0, P_[1].data(), S0, S_[1].data()));
      if (done) {
        condition_ = 1 / well_shaped;  // the closed forms take only well-shaped simplices
        return true;
      }
      // Badly shaped or degenerate: the recursion decides (and a caller
      // names a degenerate face).
    }
    if (!shapes(t)) return false;
    // κ = l_max / (smallest altitude) = l_max |largest facet| / (n |t|):
    // the aspect ratio of t (a needle or a sliver), the factor by which
    // the centres' barycentric coordinates lose precision (QR frames:
    // ε κ; Gram frames from lengths: ε κ², docs/geometry.md).
    double longest = 0, largest_facet = 0;
    for (int c = 0; c < local_.count(1) && n_ >= 1; ++c) longest = std::max(longest, volume_[1][c]);
    for (int c = 0; c < local_.count(n_ - 1) && n_ >= 1; ++c) largest_facet = std::max(largest_facet, volume_[n_ - 1][c]);
    condition_ = n_ >= 1 ? longest * largest_facet / (n_ * volume_[n_][0]) : 1.0;
    if (!positions_) condition_ *= condition_;
    for (int j = n_ - 1; j >= 0; --j)
      for (int c = 0; c < local_.count(j); ++c) {
        double sum = 0, scale = 0;
        for (int e = first_[j][c]; e < first_[j][c + 1]; ++e) {
          const int g = up_[j][e];
          const double lambda = bary_[j + 1][static_cast<std::size_t>(g) * (j + 2) + opposite_[j][e]];
          const double altitude = (j + 1) * volume_[j + 1][g] / volume_[j][c];
          sum += lambda * (j + 1) * volume_[j + 1][g] / volume_[j][c] * P_[j + 1][g];
          scale += std::max(std::abs(lambda), 1.0) * altitude * S_[j + 1][g];
        }
        P_[j][c] = sum;
        S_[j][c] = scale;
      }
    return true;
  }
  const std::vector<double>& P(int j) const { return P_[j]; }
  // The zero-test scale of P(σ^j): the same flag sum with every height h
  // = λ_opp · altitude replaced by max(|h|, altitude), the altitude being
  // that of the opposite vertex over σ^j ((j+1)|σ^{j+1}|/|σ^j|). P is
  // zero (circumcentres on faces) when |P| ≤ tolerance · S: the test
  // compares dimensionless barycentric coordinates, so it is unchanged by
  // uniform scaling and, on meshes whose circumcentres move affinely
  // (rectangular boxes' Kuhn tetrahedra), by anisotropic stretches.
  const std::vector<double>& S(int j) const { return S_[j]; }
  // How many times ε the barycentric coordinates of this top simplex's
  // centres may be off (its aspect ratio; squared from edge lengths).
  double condition() const { return condition_; }

 private:
  bool equal_weights(Index t) const {
    if (weights_.size() == 0) return true;
    for (int i = 1; i <= n_; ++i)
      if (weights_[verts_(t, i)] != weights_[verts_(t, 0)]) return false;
    return true;
  }

  // Volume and circumcenter of every face of degree ≥ 1 of t, each from
  // its own frame; false when one is degenerate. With positions, each
  // face's edge vectors are differences of t's vertex coordinates.
  bool shapes(Index t) {
    for (int j = 1; j <= n_; ++j)
      for (int c = 0; c < local_.count(j); ++c) {
        const int* pos = local_.positions(j, c);
        double* volume = &volume_[j][c];
        double* bary = &bary_[j][static_cast<std::size_t>(c) * (j + 1)];
        if (!positions_) {
          if (!frames_.shape(t, j, pos, volume, bary)) return false;
          continue;
        }
        const double* x0 = &coordinates_[pos[0] * N_];
        for (int m = 0; m < j; ++m) {
          const double* x = &coordinates_[pos[m + 1] * N_];
          for (int r = 0; r < N_; ++r) E_[m * N_ + r] = x[r] - x0[r];
        }
        const double* dw =
            weight_differences(weights_, j, [&](int i) { return verts_(t, pos[i]); }, unit_ * unit_, dw_.data());
        if (!shape_[j](E_.data(), N_, j, dw, volume, bary)) return false;
      }
    return true;
  }

  const SimplicialComplex& K_;
  const detail::LocalFaces& local_;
  FrameBuilder frames_;
  const Eigen::VectorXd& weights_;
  double unit_;
  IndexMatrixView verts_;
  int n_, N_;
  bool positions_, closed_form_ = false;
  double condition_ = 1;
  std::vector<std::vector<int>> first_, up_, opposite_;
  std::vector<std::vector<double>> P_, S_, volume_, bary_;  // per local face of t
  std::vector<ShapeFunction> shape_;
  std::vector<double> coordinates_, E_, dw_;
};

}  // namespace

namespace {

// The unit 2^e of a mesh of this size (largest extent or edge length):
// e = ilogb(size), so that sizes are in [1, 2) units and squares, Gram
// determinants and products of heights stay far from over- and underflow
// whatever the mesh's scale. 0 (no scaling) for sizes in [1, 2), where
// every result is bit for bit what it was without a unit; in general the
// scaling by a power of two is exact, so the results are the unscaled
// computation's wherever that one stays in the normal range.
int unit_exponent_of(double size) {
  if (!(size > 0) || !std::isfinite(size)) return 0;
  return std::clamp(std::ilogb(size), -1000, 1000);
}

// Vertex weights: none, or one finite weight per vertex of K.
void require_vertex_weights(const SimplicialComplex& K, const Eigen::VectorXd& weights) {
  if (weights.size() == 0) return;
  if (weights.size() != K.num_vertices()) {
    std::ostringstream msg;
    msg << "geometry: " << weights.size() << " vertex weights for " << K.num_vertices() << " vertices";
    throw InputError(msg.str());
  }
  for (Index v = 0; v < weights.size(); ++v)
    if (!std::isfinite(weights[v])) {
      std::ostringstream msg;
      msg << "geometry: " << K.describe(0, v) << " has weight " << weights[v] << " (weights must be finite)";
      throw InputError(msg.str());
    }
}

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
  require_vertex_weights(K, options_.vertex_weights);
  double extent = 0;
  for (Index c = 0; c < K.positions().cols() && K.num_vertices() > 0; ++c)
    extent = std::max(extent, K.positions().col(c).maxCoeff() - K.positions().col(c).minCoeff());
  unit_exponent_ = unit_exponent_of(extent);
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
  require_vertex_weights(K, options_.vertex_weights);
  unit_exponent_ = unit_exponent_of(lengths_.size() > 0 ? lengths_.maxCoeff() : 0.0);
}

Geometry::~Geometry() = default;
Geometry::Geometry(Geometry&&) noexcept = default;

const Eigen::VectorXd& Geometry::volume(int k) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  if (unit_exponent_ == 0 || k == 0) return unit_volume(k);
  return detail::lazy(cache_->mutex, cache_->volume[k], [&](Eigen::VectorXd& v) {
    v = from_unit(unit_volume(k), k, k, "the volume", {});
  });
}

const Eigen::VectorXd& Geometry::unit_volume(int k) const {
  const SimplicialComplex& K = *complex_;
  const int N = from_positions() ? static_cast<int>(K.positions().cols()) : 0;
  // Closed forms for edges, triangles in R² and R³ and tetrahedra in R³;
  // anything else (and intrinsic geometries) from the frames.
  if (k == 0 || !(N == 3 || (N == 2 && k <= 2))) return shapes(k).volume;
  return detail::lazy(cache_->mutex, cache_->unit_volume[k], [&](Eigen::VectorXd& volume) {
    // closed_form_volume where the simplex is well shaped (there the
    // relative error stays below ~10² ε), the Householder frame elsewhere,
    // as for the circumcentre: ~4× cheaper than the frames for the volumes
    // the stars need.
    const Index F = K.num_simplices(k);
    volume.resize(F);
    detail::advise_huge_pages(volume.data(), static_cast<std::size_t>(F) * sizeof(double));
    const PositionMatrix& X = K.positions();
    const IndexMatrixView S = K.simplices(k);
    const double unit = std::ldexp(1.0, -unit_exponent_);
    const ShapeFunction shape = shape_function(N, k);
    // Each entry on its own: the faces split over threads as they come.
    // False for a degenerate simplex.
    auto volume_of = [&](auto dimensions, Index f) {
      constexpr int n = decltype(dimensions)::first_type::value, m = decltype(dimensions)::second_type::value;
      double E[9], bary[4];
      const int v0 = S(f, 0);
      for (int j = 0; j < m; ++j)
        for (int r = 0; r < n; ++r) E[j * n + r] = (X(S(f, j + 1), r) - X(v0, r)) * unit;
      double v = closed_form_volume<n, m>(E);
      // Not well shaped: the frame's volume.
      if (v < 0 && !shape(E, n, m, nullptr, &v, bary)) return false;
      volume[f] = v;
      return true;
    };
    // The dimensions as types, so that each kernel is compiled for them.
    auto all_volumes = [&](auto dimensions, std::size_t begin, std::size_t end) -> Index {
      for (std::size_t f = begin; f < end; ++f)
        if (!volume_of(dimensions, static_cast<Index>(f))) return static_cast<Index>(f);
      return -1;
    };
    using One = std::integral_constant<int, 1>;
    using Two = std::integral_constant<int, 2>;
    using Three = std::integral_constant<int, 3>;
    const int parts = detail::loop_threads(options_.threads, static_cast<std::size_t>(F));
    std::vector<Index> degenerate(static_cast<std::size_t>(parts), -1);
    detail::parallel_ranges(static_cast<std::size_t>(F), parts, [&](int p, std::size_t begin, std::size_t end) {
      Index& first = degenerate[static_cast<std::size_t>(p)];
      if (N == 3)
        first = k == 1   ? all_volumes(std::pair<Three, One>(), begin, end)
                : k == 2 ? all_volumes(std::pair<Three, Two>(), begin, end)
                         : all_volumes(std::pair<Three, Three>(), begin, end);
      else
        first = k == 1 ? all_volumes(std::pair<Two, One>(), begin, end) : all_volumes(std::pair<Two, Two>(), begin, end);
    });
    for (Index f : degenerate)
      if (f >= 0) {
        // Refused by shapes(k), naming the first occurrence in a top simplex.
        shapes(k);
        throw InputError("geometry: " + K.describe(k, f) + " has zero volume");
      }
  });
}

Eigen::VectorXd Geometry::from_unit(const Eigen::VectorXd& scaled, int power, int k, const char* what,
                                    const std::function<double(Index)>& zero_scale) const {
  const int p = unit_exponent_ * power;
  if (p == 0) return scaled;
  Eigen::VectorXd out(scaled.size());
  for (Index f = 0; f < scaled.size(); ++f) {
    out[f] = std::ldexp(scaled[f], p);
    if (scaled[f] == 0 || std::isnormal(out[f])) continue;
    // Over- or underflowed: an entry classified as zero is 0; any other
    // is refused rather than returned as inf, a subnormal or 0.
    if (zero_scale && std::abs(scaled[f]) <= options_.zero_tolerance * zero_scale(f)) {
      out[f] = 0;
      continue;
    }
    const double log10_value = std::log10(std::abs(scaled[f])) + p * std::log10(2.0);
    const double exponent10 = std::floor(log10_value);
    std::ostringstream msg;
    msg.precision(3);
    msg << "geometry: " << what << " of " << complex_->describe(k, f) << " is " << (scaled[f] < 0 ? "-" : "")
        << std::pow(10.0, log10_value - exponent10) << "e" << (exponent10 >= 0 ? "+" : "")
        << static_cast<long>(exponent10) << ", outside double's normal range (it scales as length^" << power
        << " and the mesh's unit of length is 2^" << unit_exponent_ << " ≈ " << std::ldexp(1.0, unit_exponent_)
        << ")";
    throw InputError(msg.str());
  }
  return out;
}

const Geometry::Shapes& Geometry::shapes(int k) const {
  const SimplicialComplex& K = *complex_;
  return detail::lazy(cache_->mutex, cache_->shapes[k], [&](Shapes& built) {
    // Volume and circumcenter of each k-simplex from its frame.
    const Index F = K.num_simplices(k);
    built.volume.resize(F);
    built.bary.resize(F, k + 1);
    Eigen::VectorXd* volume = &built.volume;
    BarycentricMatrix* bary = &built.bary;
    detail::advise_huge_pages(volume->data(), static_cast<std::size_t>(F) * sizeof(double));
    detail::advise_huge_pages(bary->data(), static_cast<std::size_t>(F) * (k + 1) * sizeof(double));
    // A zero-volume simplex is reported at its first occurrence in a top
    // simplex (the order of the top simplices, then of their local faces).
    auto refuse = [&](int f) {
      std::ostringstream msg;
      msg << "geometry: " << K.describe(k, f) << " has zero volume"
          << (from_positions() ? "" : " (or its edge lengths violate the triangle inequality)");
      throw InputError(msg.str());
    };
    auto first_occurrences = [&](auto&& visit) {
      const IndexMatrixView faces = K.top_simplex_faces(k);
      std::vector<char> done(static_cast<std::size_t>(F), 0);
      for (Index t = 0; t < K.num_top_simplices(); ++t)
        for (Index c = 0; c < faces.cols(); ++c) {
          const int f = faces(t, c);
          if (done[f]) continue;
          done[f] = 1;
          visit(t, static_cast<int>(c), f);
        }
    };
    const Eigen::VectorXd& weights = options_.vertex_weights;
    const double unit = std::ldexp(1.0, -unit_exponent_);
    FrameBuilder frames(K, lengths_, weights, cache_->local, unit);
    auto shape_at = [&](Index t, int c, int f) {
      if (!frames.shape(t, k, cache_->local.positions(k, c), &(*volume)[f], &(*bary)(f, 0))) refuse(f);
    };
    if (k == 0) {
      volume->setOnes();
      bary->setOnes();
    } else if (from_positions()) {
      // Each simplex from its own sorted vertices, in order: the same frame
      // as at any of its occurrences (whose local positions list the same
      // vertices ascending).
      const PositionMatrix& X = K.positions();
      const IndexMatrixView S = K.simplices(k);
      const int N = static_cast<int>(X.cols());
      const ShapeFunction shape = shape_function(N, k);
      std::vector<double> E(static_cast<std::size_t>(N) * k), dw(static_cast<std::size_t>(k));
      bool degenerate = false;
      for (Index f = 0; f < F && !degenerate; ++f) {
        const int v0 = S(f, 0);
        for (int j = 0; j < k; ++j)
          for (int r = 0; r < N; ++r) E[j * N + r] = (X(S(f, j + 1), r) - X(v0, r)) * unit;
        const double* w = weight_differences(weights, k, [&](int i) { return S(f, i); }, unit * unit, dw.data());
        degenerate = !shape(E.data(), N, k, w, &(*volume)[f], &(*bary)(f, 0));
      }
      if (degenerate) first_occurrences(shape_at);  // throws, naming the first
    } else {
      first_occurrences(shape_at);
    }
  });
}

const BarycentricMatrix& Geometry::circumcenter_barycentric(int k) const {
  if (k < 0 || k > complex_->dimension()) throw InputError("geometry: degree out of range");
  return shapes(k).bary;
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

std::vector<char> Geometry::pass_degrees(int k,
                                        const std::vector<std::shared_ptr<const Eigen::VectorXd>>& slots) const {
  // Degree k, and every degree whose face table the complex already has (0
  // and n always: the top simplices are their own vertex and n-face
  // tables), unless already computed: a job asking for every star makes
  // one pass, one asking for ⋆1 never builds the triangles.
  const int n = complex_->dimension();
  std::vector<char> degrees(static_cast<std::size_t>(n) + 1, 0);
  for (int j = 0; j <= n; ++j) degrees[j] = !slots[j] && (j == k || complex_->has_face_table(j));
  return degrees;
}

void Geometry::store(DualSums& sums) const {
  for (std::size_t j = 0; j < sums.degrees.size(); ++j) {
    if (!sums.degrees[j]) continue;
    if (!cache_->dual_sum[j]) cache_->dual_sum[j] = std::make_shared<const Eigen::VectorXd>(std::move(sums.dual[j]));
    if (sums.scale[j].size() > 0 && !cache_->dual_scale[j])
      cache_->dual_scale[j] = std::make_shared<const Eigen::VectorXd>(std::move(sums.scale[j]));
  }
}

const Eigen::VectorXd& Geometry::dual_sum(int k) const { return dual_pass(k, false); }

const Eigen::VectorXd& Geometry::dual_scale(int k) const { return dual_pass(k, true); }

const Eigen::VectorXd& Geometry::dual_pass(int k, bool scale) const {
  std::lock_guard<std::recursive_mutex> lock(cache_->mutex);
  std::vector<std::shared_ptr<const Eigen::VectorXd>>& slots = scale ? cache_->dual_scale : cache_->dual_sum;
  if (!slots[k]) {
    DualSums sums = accumulate_dual_volumes(pass_degrees(k, slots), scale, nullptr);
    store(sums);
  }
  return *slots[k];
}

const Eigen::VectorXd& Geometry::dual_volume(int k) const {
  const int n = complex_->dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  const Eigen::VectorXd& d = dual_sum(k);
  if (unit_exponent_ == 0 || k == n) return d;
  return detail::lazy(cache_->mutex, cache_->dual_volume[k], [&](Eigen::VectorXd& out) {
    out = from_unit(d, n - k, k, "the dual volume", [&](Index f) { return dual_scale(k)[f]; });
  });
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
  std::vector<char> degree(static_cast<std::size_t>(n) + 1, 0);
  degree[k] = 1;
  const DualSums sums = accumulate_dual_volumes(degree, false, &top_weights);
  const Eigen::VectorXd& v = unit_volume(k);
  const std::string what = "the weighted ⋆" + std::to_string(k);
  std::optional<DualSums> scales;  // a second pass, only if an entry leaves the range
  return from_unit(sums.dual[k].cwiseQuotient(v), n - 2 * k, k, what.c_str(), [&](Index f) {
    if (!scales) scales = accumulate_dual_volumes(degree, true, &top_weights);
    return scales->scale[k][f] / v[f];
  });
}

Geometry::DualSums Geometry::accumulate_dual_volumes(const std::vector<char>& degrees, bool with_scale,
                                                     const Eigen::VectorXd* top_weights) const {
  const SimplicialComplex& K = *complex_;
  const int n = K.dimension();
  const Index T = K.num_top_simplices();
  // One pass over the top simplices for the degrees asked, each adding its
  // flag sums (FlagSums), |⋆σ^j| += P(σ^j) / (n−j)!. The volumes and
  // circumcenters of the top simplex's faces are computed on the spot:
  // no global per-face tables (on a 10^6-tetrahedron box those cost more
  // to allocate and look up than recomputing them at every occurrence).
  const detail::LocalFaces& local = cache_->local;
  std::vector<int> asked;
  for (int j = 0; j <= n; ++j)
    if (degrees[j]) asked.push_back(j);
  std::vector<const int*> faces(static_cast<std::size_t>(n) + 1, nullptr);  // top-face tables, T × count(j)
  DualSums sums;
  sums.degrees = degrees;
  sums.dual.resize(n + 1);
  sums.scale.resize(n + 1);
  std::vector<Eigen::VectorXd*> sum_arrays;  // zeroed below, by a thread that would wait otherwise
  for (int j : asked) {
    faces[j] = K.top_simplex_faces(j).data();
    sum_arrays.push_back(&sums.dual[j]);
    if (with_scale) sum_arrays.push_back(&sums.scale[j]);
    for (std::size_t a = sum_arrays.size() - (with_scale ? 2 : 1); a < sum_arrays.size(); ++a) {
      sum_arrays[a]->resize(K.num_simplices(j));
      detail::advise_huge_pages(sum_arrays[a]->data(), static_cast<std::size_t>(K.num_simplices(j)) * sizeof(double));
    }
  }
  auto zero_sums = [&] {
    for (Eigen::VectorXd* v : sum_arrays) v->setZero();
  };
  std::vector<double> inverse_factorial(n + 1);
  for (int j = 0; j <= n; ++j) inverse_factorial[j] = 1 / factorial(n - j);
  const double unit = std::ldexp(1.0, -unit_exponent_);

  // Threads (docs/performance.md, "Threads"), bit for bit one thread's
  // sums: the top simplices are split into contiguous ranges, and every
  // face's sum must add its top simplices' terms in their order. A range
  // adds straight into the sums the terms of faces no lower range touches
  // (it is then the only one adding to them, in order); the terms of the
  // faces a lower range touches (on a mesh numbered in space, those near
  // the ranges' seams) it defers, in order, and they are added after the
  // threads join, range by range. Which faces a range touches is marked
  // first (one bit per face; the top range zeroes the sums meanwhile). A
  // range whose deferred terms outgrow a quarter of its own (a mesh
  // numbered at random) stops deferring and leaves the rest of its top
  // simplices to the calling thread, which takes them after the lower
  // ranges' terms and its own deferred ones.
  const int parts = detail::loop_threads(options_.threads, static_cast<std::size_t>(T));
  std::vector<std::vector<std::vector<std::uint64_t>>> touched(static_cast<std::size_t>(std::max(parts - 1, 0)));
  if (parts > 1) {
    for (auto& by_degree : touched) {
      by_degree.resize(static_cast<std::size_t>(n) + 1);
      for (int j : asked)
        if (j < n) by_degree[j].assign((static_cast<std::size_t>(K.num_simplices(j)) + 63) / 64, 0);
    }
    detail::parallel_ranges(static_cast<std::size_t>(T), parts, [&](int p, std::size_t begin, std::size_t end) {
      if (p == parts - 1) return zero_sums();  // no range above the last one asks for its faces
      for (int j : asked) {
        if (j == n) continue;  // a top simplex is only its own n-face
        std::uint64_t* bits = touched[p][j].data();
        const int L = local.count(j);
        for (std::size_t i = begin * L; i < end * L; ++i) {
          const auto f = static_cast<std::uint32_t>(faces[j][i]);
          bits[f >> 6] |= std::uint64_t(1) << (f & 63);
        }
      }
    });
    // touched[q]: the faces of ranges 0..q (what range q + 1 asks about).
    for (std::size_t q = 1; q < touched.size(); ++q)
      for (int j : asked)
        for (std::size_t w = 0; w < touched[q][j].size(); ++w) touched[q][j][w] |= touched[q - 1][j][w];
  } else {
    zero_sums();
  }
  struct Deferred {
    int face;
    double dual, scale;
  };
  // A range's state, on a cache line of its own, and what it writes as it
  // goes made in its own thread, on that thread's heap: one thread writing
  // next to another's data (a vector's end pointer beside the other's
  // scratch) made both take turns at every top simplex, two threads
  // slower than one.
  struct alignas(64) Range {
    std::vector<std::vector<Deferred>> deferred;  // [j], in the order of the top simplices
    std::size_t end = 0;                          // where its thread stopped
    Index failed = -1;                            // a top simplex with a degenerate face
  };
  std::vector<Range> ranges(static_cast<std::size_t>(parts));
  if (!from_positions() && n >= 1) K.top_simplex_faces(1);  // built before the threads read it (FrameBuilder)
  const double tolerance = options_.zero_tolerance;
  // Adds top simplex t's terms; false when one of its faces is degenerate.
  using DeferredLists = std::vector<std::vector<Deferred>>;
  auto add = [&](FlagSums& flags, DeferredLists& deferred, int p, Index t, bool defer) {
    if (!flags.compute(t, with_scale)) return false;
    // A material weights the part of each dual cell inside t (the flags
    // through t are exactly that part).
    const double w = top_weights ? (*top_weights)[t] : 1.0;
    // The zero test's tolerance is at least ε κ_t where t is ill
    // conditioned (a needle of aspect 1e9 has λ noise ~1e-7): widening
    // the scale by that ratio widens the test only there.
    const double widen = with_scale && tolerance > 0
                             ? std::max(1.0, std::numeric_limits<double>::epsilon() * flags.condition() / tolerance)
                             : 1.0;
    for (int j : asked) {
      const double* P = flags.P(j).data();
      const double* S = flags.S(j).data();
      const int L = local.count(j);
      const int* row = faces[j] + static_cast<std::size_t>(t) * L;
      double* dual = sums.dual[j].data();
      double* scale = with_scale ? sums.scale[j].data() : nullptr;
      const std::uint64_t* below = defer && j < n ? touched[static_cast<std::size_t>(p) - 1][j].data() : nullptr;
      for (int c = 0; c < L; ++c) {
        const int f = row[c];
        const double term = w * P[c] * inverse_factorial[j];
        const double term_scale = with_scale ? w * S[c] * inverse_factorial[j] * widen : 0.0;
        if (defer && j < n && (below[static_cast<std::uint32_t>(f) >> 6] >> (f & 63) & 1)) {
          deferred[j].push_back({f, term, term_scale});
        } else {
          dual[f] += term;
          if (scale) scale[f] += term_scale;
        }
      }
    }
    return true;
  };
  const std::size_t occurrences = [&] {
    std::size_t total = 0;
    for (int j : asked) total += static_cast<std::size_t>(local.count(j));
    return total;
  }();
  detail::parallel_ranges(static_cast<std::size_t>(T), parts, [&](int p, std::size_t begin, std::size_t end) {
    Range& r = ranges[static_cast<std::size_t>(p)];
    FlagSums flags(K, lengths_, options_.vertex_weights, local, unit);
    DeferredLists deferred(static_cast<std::size_t>(n) + 1);
    const std::size_t budget = (end - begin) * occurrences / 4;
    std::size_t t = begin;
    for (; t < end; ++t) {
      if (p > 0) {
        std::size_t count = 0;
        for (const auto& list : deferred) count += list.size();
        if (count > budget) break;
      }
      if (!add(flags, deferred, p, static_cast<Index>(t), p > 0)) {
        r.failed = static_cast<Index>(t);
        break;
      }
    }
    r.end = t;
    r.deferred = std::move(deferred);
  });
  auto refuse = [&](Index t) {
    // A degenerate face: let volume(j) name it, lowest degree first,
    // as the table-based computation did.
    for (int j = 1; j <= n; ++j) shapes(j);
    throw InputError("geometry: " + K.describe(n, t) + " has a degenerate face");
  };
  for (int p = 0; p < parts; ++p) {
    Range& r = ranges[static_cast<std::size_t>(p)];
    if (r.failed >= 0) refuse(r.failed);
    for (int j : asked)
      for (const Deferred& d : r.deferred[static_cast<std::size_t>(j)]) {
        sums.dual[j][d.face] += d.dual;
        if (with_scale) sums.scale[j][d.face] += d.scale;
      }
    const std::size_t end = detail::range_begin(static_cast<std::size_t>(T), parts, p + 1);
    if (r.end == end) continue;
    FlagSums flags(K, lengths_, options_.vertex_weights, local, unit);
    for (std::size_t t = r.end; t < end; ++t)
      if (!add(flags, r.deferred, p, static_cast<Index>(t), false)) refuse(static_cast<Index>(t));
  }
  return sums;
}

Eigen::VectorXd Geometry::support_volume(int k) const {
  const int n = complex_->dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  const Eigen::VectorXd& v = unit_volume(k);
  const double c = factorial(k) * factorial(n - k) / factorial(n);
  return from_unit(v.cwiseProduct(dual_sum(k)) * c, n, k, "the support volume",
                   [&](Index f) { return v[f] * dual_scale(k)[f] * c; });
}

const Eigen::VectorXd& Geometry::hodge_star(int k) const {
  const int n = complex_->dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  const Eigen::VectorXd& d = dual_sum(k);
  const Eigen::VectorXd& v = unit_volume(k);
  return detail::lazy(cache_->mutex, cache_->star[k], [&](Eigen::VectorXd& star) {
    star.resize(d.size());
    detail::advise_huge_pages(star.data(), static_cast<std::size_t>(d.size()) * sizeof(double));
    const std::size_t F = static_cast<std::size_t>(d.size());
    detail::parallel_ranges(F, detail::loop_threads(options_.threads, F, 500000),
                            [&](int, std::size_t begin, std::size_t end) {
                              for (std::size_t f = begin; f < end; ++f) star[f] = d[f] / v[f];
                            });
    if (unit_exponent_ * (n - 2 * k) != 0) {
      const std::string what = "⋆" + std::to_string(k);
      star = from_unit(star, n - 2 * k, k, what.c_str(), [&](Index f) { return dual_scale(k)[f] / v[f]; });
    }
  });
}

Eigen::VectorXi Geometry::zero_star_entries(int k) const {
  const int n = complex_->dimension();
  if (k < 0 || k > n) throw InputError("geometry: degree out of range");
  // |⋆σ| against its own flag sum with every height at least its
  // altitude (FlagSums::S), both in the unit: a ratio of dimensionless
  // barycentric coordinates, whatever the mesh's scale or aspect.
  const Eigen::VectorXd& d = dual_sum(k);
  const Eigen::VectorXd& scale = dual_scale(k);
  std::vector<int> zero;
  for (Index f = 0; f < d.size(); ++f)
    if (std::abs(d[f]) <= options_.zero_tolerance * scale[f]) zero.push_back(static_cast<int>(f));
  return Eigen::Map<const Eigen::VectorXi>(zero.data(), static_cast<Index>(zero.size()));
}

Eigen::VectorXd Geometry::unit_hodge_star(int k) const {
  if (k < 0 || k > complex_->dimension()) throw InputError("geometry: degree out of range");
  return dual_sum(k).cwiseQuotient(unit_volume(k));
}

StarReport Geometry::star_report(int k) const {
  StarReport r;
  r.degree = k;
  const int p = unit_exponent_ * (complex_->dimension() - 2 * k);
  const Eigen::VectorXd s = unit_hodge_star(k);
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
    r.in_range = r.in_range && std::isnormal(std::ldexp(s[f], p));
  }
  if (r.in_range) r.min_ratio = std::ldexp(r.min_ratio, p), r.max_ratio = std::ldexp(r.max_ratio, p);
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
  detail::advise_huge_pages(L.valuePtr(), static_cast<std::size_t>(nv + 2 * ne) * sizeof(double));
  detail::advise_huge_pages(L.innerIndexPtr(), static_cast<std::size_t>(nv + 2 * ne) * sizeof(int));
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
  const double unit = std::ldexp(1.0, -unit_exponent_);
  if (!FrameBuilder(*complex_, lengths_, options_.vertex_weights, cache_->local, unit)
           .build(t, n, cache_->local.positions(n, 0), R.data()) ||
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
  // In the unit: ⟨∇λ_i, ∇λ_j⟩ scales as length^−2.
  if (unit_exponent_ != 0) {
    out *= unit * unit;
    if (!out.allFinite() || (out.array() != 0 && out.array().abs() < std::numeric_limits<double>::min()).any()) {
      std::ostringstream msg;
      msg << "gradient_inner_products: the gradients of " << complex_->describe(n, t)
          << " leave double's normal range (they scale as length^-1; the mesh's unit of length is 2^" << unit_exponent_
          << ")";
      throw InputError(msg.str());
    }
  }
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
  const Eigen::VectorXd& d = dual_sum(n - 1);  // in the unit: the signs are what counts
  const Eigen::VectorXi zero = zero_star_entries(n - 1);
  std::vector<char> is_zero(static_cast<std::size_t>(d.size()), 0);
  for (Index i = 0; i < zero.size(); ++i) is_zero[zero[i]] = 1;
  for (Index f = 0; f < d.size(); ++f)
    if (d[f] < 0 && !is_zero[f]) return false;
  return true;
}

StarSigns star_signs(const Geometry& G, int k) {
  const Eigen::VectorXd s = G.unit_hodge_star(k);  // the signs, whatever the scale
  const Eigen::VectorXi zero = G.zero_star_entries(k);
  std::vector<char> is_zero(static_cast<std::size_t>(s.size()), 0);
  for (Index i = 0; i < zero.size(); ++i) is_zero[zero[i]] = 1;
  const auto& boundary = G.complex().on_boundary(k);
  StarSigns r;
  for (Index f = 0; f < s.size(); ++f) {
    Index& zeros = boundary[f] ? r.zero_boundary : r.zero_interior;
    Index& negative = boundary[f] ? r.negative_boundary : r.negative_interior;
    if (is_zero[f])
      ++zeros;
    else if (s[f] < 0)
      ++negative;
  }
  return r;
}

std::vector<std::string> Geometry::computed_quantities() const {
  std::vector<std::string> names;
  const int n = complex_->dimension();
  auto add = [&](const char* what, int k) { names.push_back(std::string(what) + "(" + std::to_string(k) + ")"); };
  for (int k = 0; k <= n; ++k) {
    const bool frames = detail::built(cache_->mutex, cache_->shapes[k]);
    if (frames || detail::built(cache_->mutex, cache_->unit_volume[k])) add("volume", k);
    if (frames) add(power_dual() ? "power_center" : "circumcenter", k);
  }
  for (int k = 0; k <= n; ++k)
    if (detail::built(cache_->mutex, cache_->dual_sum[k])) add("dual_volume", k);
  for (int k = 0; k <= n; ++k)
    if (detail::built(cache_->mutex, cache_->star[k])) add("hodge_star", k);
  return names;
}

}  // namespace dec
