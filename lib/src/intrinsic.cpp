// Intrinsic Delaunay triangulations by Lawson flips on edge lengths
// (intrinsic.hpp; Fisher et al. 2006, Bobenko & Springborn 2007).

#include <dec/intrinsic.hpp>

#include <dec/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

namespace dec {

// One step of the construction, as the transfer replays it (slots are
// working edge / triangle / vertex ids; see build()).
// - A flip: edge slot `edge` held ab and now holds cd; triangle slots
//   t1 = (a,b,c) → (c,a,d), t2 = (b,a,d) → (d,b,c) (t1's orientation);
//   cd crosses ab at a + s (b − a); ca, ad, cb, bd are the quad's edge slots.
// - A split of the boundary edge ab of t1 = (a,b,c) at d = a + s (b − a),
//   the new vertex: slot `edge` becomes ad, the new slots db and dc;
//   t1 → (a,d,c), the new triangle slot t2 = (d,b,c); ca, cb are the slots
//   of ca and cb.
struct IntrinsicTriangulation::Flip {
  bool split = false;
  int edge = -1, ca = -1, ad = -1, cb = -1, bd = -1, db = -1, dc = -1;
  int t1 = -1, t2 = -1;
  int a = -1, b = -1, c = -1, d = -1;
  double s = 0;
  double r = 0;  // a flip: cd crosses ab at c + r (d − c) (the share of (a, b, c) in the quad's area)
};

namespace {

// Parity of the vertex order (x, y, z) against the sorted one: +1 even, −1 odd.
int order_sign(int x, int y, int z) {
  int inversions = (x > y) + (x > z) + (y > z);
  return inversions % 2 == 0 ? 1 : -1;
}

// Area of a triangle from its side lengths, by Kahan's rearrangement of
// Heron's formula (accurate for needles); 0 where the triangle inequality
// fails or holds with equality.
double triangle_area(double x, double y, double z) {
  if (x < y) std::swap(x, y);
  if (x < z) std::swap(x, z);
  if (y < z) std::swap(y, z);  // x ≥ y ≥ z
  const double p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return p > 0 ? 0.25 * std::sqrt(p) : 0.0;
}

// cot of the angle opposite side x in the triangle with sides x, y, z:
// (y² + z² − x²) / (4 area); ±inf for a flat triangle (−inf at its flat angle).
double cot_opposite(double x, double y, double z) {
  const double area = triangle_area(x, y, z);
  const double numerator = y * y + z * z - x * x;
  if (area > 0) return numerator / (4 * area);
  return numerator < 0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
}

// An open-addressing set of vertex pairs (linear probing, backward-shift
// deletion): the edges present, so that a flip creating a second edge
// between the same two vertices is refused.
class EdgeSet {
 public:
  explicit EdgeSet(std::size_t count) {
    std::size_t capacity = 16;
    while (capacity < 2 * count + 16) capacity *= 2;
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
  }
  static std::uint64_t key(int u, int v) {
    if (u > v) std::swap(u, v);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
  }
  bool contains(std::uint64_t k) const {
    for (std::size_t i = hash(k);; i = (i + 1) & mask_) {
      if (slots_[i] == k) return true;
      if (slots_[i] == kEmpty) return false;
    }
  }
  void insert(std::uint64_t k) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = hash(k);
    while (slots_[i] != kEmpty && slots_[i] != k) i = (i + 1) & mask_;
    size_ += slots_[i] == kEmpty;
    slots_[i] = k;
  }
  void erase(std::uint64_t k) {
    std::size_t i = hash(k);
    while (slots_[i] != k) {
      if (slots_[i] == kEmpty) return;
      i = (i + 1) & mask_;
    }
    // Shift later members of the probe run back into the hole.
    for (std::size_t j = (i + 1) & mask_; slots_[j] != kEmpty; j = (j + 1) & mask_) {
      const std::size_t home = hash(slots_[j]);
      if (((j - home) & mask_) >= ((j - i) & mask_)) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i] = kEmpty;
    --size_;
  }

 private:
  void grow() {
    std::vector<std::uint64_t> old(2 * slots_.size(), kEmpty);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (std::uint64_t k : old)
      if (k != kEmpty) insert(k);
  }
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t hash(std::uint64_t k) const { return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> 20) & mask_; }
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0, size_ = 0;
};

// The working triangulation: edge and triangle slots rewritten in place.
struct Mesh {
  std::vector<int> edge_v0, edge_v1;        // sorted endpoints
  std::vector<int> edge_face0, edge_face1;  // −1: none; unused for non-manifold edges
  std::vector<char> non_manifold;
  std::vector<double> length;
  std::vector<int> tri_v, tri_e;  // 3 per triangle: vertex i, and the edge opposite it

  int local(int t, int v) const {
    for (int i = 0; i < 3; ++i)
      if (tri_v[3 * t + i] == v) return i;
    return -1;
  }
  int opposite_edge(int t, int v) const { return tri_e[3 * t + local(t, v)]; }
  bool interior(int e) const { return !non_manifold[e] && edge_face1[e] >= 0; }
  // cot of the angle of triangle t opposite its edge e.
  double cot_at(int t, int e) const {
    int i = 0;
    while (tri_e[3 * t + i] != e) ++i;
    return cot_opposite(length[e], length[tri_e[3 * t + (i + 1) % 3]], length[tri_e[3 * t + (i + 2) % 3]]);
  }
  double cot_sum(int e) const { return cot_at(edge_face0[e], e) + cot_at(edge_face1[e], e); }
  void set_triangle(int t, int v0, int v1, int v2, int e0, int e1, int e2) {
    const int v[3] = {v0, v1, v2}, e[3] = {e0, e1, e2};
    for (int i = 0; i < 3; ++i) {
      tri_v[3 * t + i] = v[i];
      tri_e[3 * t + i] = e[i];
    }
  }
  void replace_face(int e, int from, int to) {
    if (edge_face0[e] == from)
      edge_face0[e] = to;
    else if (edge_face1[e] == from)
      edge_face1[e] = to;
  }
};

}  // namespace

IntrinsicTriangulation::IntrinsicTriangulation(const SimplicialComplex& surface, const IntrinsicDelaunayOptions& options) {
  if (surface.dimension() != 2 || !surface.has_positions())
    throw InputError("intrinsic Delaunay triangulation: needs a triangle surface (n = 2) with positions, not a " +
                     std::to_string(surface.dimension()) + "-complex" +
                     (surface.has_positions() ? "" : " without positions"));
  const auto edges = surface.simplices(1);
  const PositionMatrix& X = surface.positions();
  Eigen::VectorXd lengths(edges.rows());
  for (Index e = 0; e < edges.rows(); ++e) lengths[e] = (X.row(edges(e, 1)) - X.row(edges(e, 0))).norm();
  build(surface, lengths, options);
}

IntrinsicTriangulation::IntrinsicTriangulation(const SimplicialComplex& surface, const Eigen::VectorXd& edge_lengths,
                                               const IntrinsicDelaunayOptions& options) {
  build(surface, edge_lengths, options);
}

IntrinsicTriangulation::IntrinsicTriangulation(IntrinsicTriangulation&&) noexcept = default;
IntrinsicTriangulation& IntrinsicTriangulation::operator=(IntrinsicTriangulation&&) noexcept = default;
IntrinsicTriangulation::~IntrinsicTriangulation() = default;

void IntrinsicTriangulation::build(const SimplicialComplex& surface, const Eigen::VectorXd& lengths,
                                   const IntrinsicDelaunayOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string who = "intrinsic Delaunay triangulation: ";
  if (surface.dimension() != 2)
    throw InputError(who + "needs a triangle surface (n = 2), not a " + std::to_string(surface.dimension()) +
                     "-complex");
  if (!(options.tolerance >= 0 && options.tolerance < 1)) throw InputError(who + "tolerance must be in [0, 1)");
  if (options.max_boundary_splits < -1) throw InputError(who + "max_boundary_splits must be ≥ −1");
  const auto edges = surface.simplices(1);
  const Index num_edges = edges.rows(), num_triangles = surface.num_top_simplices();
  const Index num_vertices = surface.num_vertices();
  if (lengths.size() != num_edges) {
    std::ostringstream message;
    message << who << lengths.size() << " edge lengths given for " << num_edges << " edges";
    throw InputError(message.str());
  }
  for (Index e = 0; e < num_edges; ++e)
    if (!(lengths[e] > 0 && std::isfinite(lengths[e]))) {
      std::ostringstream message;
      message << who << surface.describe(1, e) << " has length " << lengths[e] << " (must be positive and finite)";
      throw InputError(message.str());
    }
  input_sizes_[0] = num_vertices;
  input_sizes_[1] = num_edges;
  input_sizes_[2] = num_triangles;

  // Working slots: edge slot e is input edge e, triangle slot t top simplex t
  // (its vertices in input orientation), vertex slot v vertex v; splits
  // append new slots.
  Mesh m;
  m.edge_v0.resize(num_edges);
  m.edge_v1.resize(num_edges);
  m.edge_face0.assign(num_edges, -1);
  m.edge_face1.assign(num_edges, -1);
  m.non_manifold.assign(num_edges, 0);
  m.length.assign(lengths.data(), lengths.data() + num_edges);
  for (Index e = 0; e < num_edges; ++e) {
    m.edge_v0[e] = edges(e, 0);
    m.edge_v1[e] = edges(e, 1);
  }
  const auto triangles = surface.simplices(2);
  const auto triangle_edges = surface.top_simplex_faces(1);  // columns {0,1}, {0,2}, {1,2}
  const Eigen::VectorXi& orientation = surface.input_orientation();
  m.tri_v.resize(3 * num_triangles);
  m.tri_e.resize(3 * num_triangles);
  for (Index t = 0; t < num_triangles; ++t) {
    // Sorted s0 < s1 < s2; the edge opposite s_i is column 2 − i.
    int v[3] = {triangles(t, 0), triangles(t, 1), triangles(t, 2)};
    int e[3] = {triangle_edges(t, 2), triangle_edges(t, 1), triangle_edges(t, 0)};
    if (orientation[t] < 0) {
      std::swap(v[0], v[1]);
      std::swap(e[0], e[1]);
    }
    for (int i = 0; i < 3; ++i) {
      m.tri_v[3 * t + i] = v[i];
      m.tri_e[3 * t + i] = e[i];
      int& first = m.edge_face0[e[i]];
      int& second = m.edge_face1[e[i]];
      if (first < 0)
        first = static_cast<int>(t);
      else if (second < 0)
        second = static_cast<int>(t);
      else
        m.non_manifold[e[i]] = 1;
    }
  }
  Index input_boundary_edges = 0;
  for (Index e = 0; e < num_edges; ++e) {
    report_.non_manifold_edges += m.non_manifold[e];
    input_boundary_edges += !m.non_manifold[e] && m.edge_face1[e] < 0;
  }
  const Index max_splits = options.max_boundary_splits >= 0 ? options.max_boundary_splits : 8 * input_boundary_edges;
  // The embedding of split vertices: points of boundary pieces, which are
  // pieces of input boundary edges, so on the input surface.
  PositionMatrix positions = surface.positions();

  const double tolerance = options.tolerance;
  auto non_delaunay = [&](int e) { return m.interior(e) && !(m.cot_sum(e) >= -tolerance); };
  // A boundary edge's weight ½ cot must be positive, not only nonnegative:
  // Geometry classifies |⋆e| ≤ 1e-8 h as zero, so a right angle (a grid's
  // boundary) counts as not positive too.
  constexpr double positive_cot = 1e-6;
  auto obtuse_boundary = [&](int e) {
    return !m.non_manifold[e] && m.edge_face1[e] < 0 && !(m.cot_at(m.edge_face0[e], e) >= positive_cot);
  };
  std::vector<int> stack;
  std::vector<char> queued(num_edges, 0), refused(num_edges, 0);
  for (Index e = num_edges - 1; e >= 0; --e)
    if (non_delaunay(static_cast<int>(e))) {
      stack.push_back(static_cast<int>(e));
      queued[e] = 1;
      ++report_.input_non_delaunay;
    }
  flips_ = std::make_unique<std::vector<Flip>>();
  // About 1.3 flips per non-Delaunay input edge were measured on scans and
  // the irregular sphere: reserving spares the log's reallocations.
  flips_->reserve(static_cast<std::size_t>(1.3 * static_cast<double>(report_.input_non_delaunay)) + 16);
  std::unique_ptr<EdgeSet> present;  // the edges' vertex pairs, built at the first flip
  auto push = [&](int e) {
    if (!queued[e] && m.interior(e)) {
      queued[e] = 1;
      stack.push_back(e);
    }
  };
  auto new_edge = [&](int u, int v, double length) {
    m.edge_v0.push_back(std::min(u, v));
    m.edge_v1.push_back(std::max(u, v));
    m.edge_face0.push_back(-1);
    m.edge_face1.push_back(-1);
    m.non_manifold.push_back(0);
    m.length.push_back(length);
    queued.push_back(0);
    refused.push_back(0);
    if (present) present->insert(EdgeSet::key(u, v));
    return static_cast<int>(m.length.size()) - 1;
  };

  // Lawson's algorithm: flip non-Delaunay edges until none is left.
  auto flip_until_delaunay = [&] {
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      queued[e] = 0;
      refused[e] = 0;
      if (!non_delaunay(e)) continue;
      const int t1 = m.edge_face0[e], t2 = m.edge_face1[e];
      // t1 = (a, b, c) in its stored orientation, c opposite e.
      int i = 0;
      while (m.tri_e[3 * t1 + i] != e) ++i;
      const int c = m.tri_v[3 * t1 + i], a = m.tri_v[3 * t1 + (i + 1) % 3], b = m.tri_v[3 * t1 + (i + 2) % 3];
      int j = 0;
      while (m.tri_e[3 * t2 + j] != e) ++j;
      const int d = m.tri_v[3 * t2 + j];
      if (!present) {
        present = std::make_unique<EdgeSet>(m.length.size());
        for (std::size_t f = 0; f < m.length.size(); ++f) present->insert(EdgeSet::key(m.edge_v0[f], m.edge_v1[f]));
      }
      if (c == d || present->contains(EdgeSet::key(c, d))) {
        refused[e] = 1;  // the flip would not be simplicial
        continue;
      }
      const int ca = m.opposite_edge(t1, b), cb = m.opposite_edge(t1, a);
      const int ad = m.opposite_edge(t2, b), bd = m.opposite_edge(t2, a);
      // Lay the quad out flat: a = (0, 0), b = (L, 0), c above, d below.
      const double L = m.length[e];
      const double area1 = triangle_area(L, m.length[ca], m.length[cb]);
      const double area2 = triangle_area(L, m.length[ad], m.length[bd]);
      const double xc = (L * L + m.length[ca] * m.length[ca] - m.length[cb] * m.length[cb]) / (2 * L);
      const double xd = (L * L + m.length[ad] * m.length[ad] - m.length[bd] * m.length[bd]) / (2 * L);
      const double yc = 2 * area1 / L, yd = 2 * area2 / L;
      const double s = (yc + yd) > 0 ? (xc * yd + xd * yc) / ((yc + yd) * L) : -1;
      if (!(s > 0 && s < 1)) {  // not a convex quad (two flat triangles): cannot flip
        refused[e] = 1;
        continue;
      }
      Flip f;
      f.edge = e, f.ca = ca, f.ad = ad, f.cb = cb, f.bd = bd, f.t1 = t1, f.t2 = t2;
      f.a = a, f.b = b, f.c = c, f.d = d, f.s = s, f.r = yc / (yc + yd);
      flips_->push_back(f);
      present->erase(EdgeSet::key(a, b));
      present->insert(EdgeSet::key(c, d));
      m.edge_v0[e] = std::min(c, d);
      m.edge_v1[e] = std::max(c, d);
      m.length[e] = std::hypot(xc - xd, yc + yd);
      // t1 = (c, a, d): opposite c is ad, opposite a is cd, opposite d is ca;
      // t2 = (d, b, c): opposite d is bc, opposite b is cd, opposite c is bd.
      m.set_triangle(t1, c, a, d, ad, e, ca);
      m.set_triangle(t2, d, b, c, cb, e, bd);
      m.replace_face(ad, t2, t1);
      m.replace_face(cb, t1, t2);
      ++report_.flips;
      for (int g : {ca, ad, cb, bd}) push(g);
    }
  };
  flip_until_delaunay();

  // Boundary edges opposite an obtuse angle: split (the
  // boundary part of Delaunay refinement; Sharp & Crane, "Navigating
  // intrinsic triangulations", 2019), then flip again, until none is left
  // or the budget of splits is spent.
  for (;;) {
    std::vector<int> obtuse;
    for (std::size_t e = 0; e < m.length.size(); ++e)
      if (obtuse_boundary(static_cast<int>(e))) obtuse.push_back(static_cast<int>(e));
    if (obtuse.empty() || report_.boundary_splits >= max_splits) break;
    for (int e : obtuse) {
      if (report_.boundary_splits >= max_splits) break;
      if (!obtuse_boundary(e)) continue;
      const int t1 = m.edge_face0[e];
      int i = 0;
      while (m.tri_e[3 * t1 + i] != e) ++i;
      const int c = m.tri_v[3 * t1 + i], a = m.tri_v[3 * t1 + (i + 1) % 3], b = m.tri_v[3 * t1 + (i + 2) % 3];
      const int ca = m.opposite_edge(t1, b), cb = m.opposite_edge(t1, a);
      const double L = m.length[e], lca = m.length[ca], lcb = m.length[cb];
      // Where to split: the midpoint, except on a piece with exactly one
      // input vertex p, which is split at the power of two nearest L/2 from p
      // (Ruppert's concentric shells: the pieces on two boundary edges
      // meeting at a small angle reach equal lengths there, and the
      // cascade of splits toward the corner stops).
      double t = 0.5;  // the new vertex is a + t (b − a)
      const bool a_input = a < num_vertices, b_input = b < num_vertices;
      if (a_input != b_input) {
        const double from_input = std::exp2(std::round(std::log2(0.5 * L)));
        t = a_input ? from_input / L : 1 - from_input / L;
      }
      // Stewart's theorem: |dc|² = (1 − t)|ca|² + t|cb|² − t(1 − t)|ab|².
      const double cevian =
          std::sqrt(std::max(0.0, (1 - t) * lca * lca + t * lcb * lcb - t * (1 - t) * L * L));
      const int d = static_cast<int>(positions.rows());
      positions.conservativeResize(d + 1, Eigen::NoChange);
      positions.row(d) = (1 - t) * positions.row(a) + t * positions.row(b);
      if (present) present->erase(EdgeSet::key(a, b));
      m.edge_v0[e] = std::min(a, d);
      m.edge_v1[e] = std::max(a, d);
      m.length[e] = t * L;
      if (present) present->insert(EdgeSet::key(a, d));
      const int db = new_edge(d, b, (1 - t) * L), dc = new_edge(d, c, cevian);
      const int t2 = static_cast<int>(m.tri_v.size() / 3);
      m.tri_v.resize(m.tri_v.size() + 3);
      m.tri_e.resize(m.tri_e.size() + 3);
      // t1 = (a, d, c): opposite a is dc, opposite d is ca, opposite c is ad;
      // t2 = (d, b, c): opposite d is bc, opposite b is dc, opposite c is db.
      m.set_triangle(t1, a, d, c, dc, ca, e);
      m.set_triangle(t2, d, b, c, cb, dc, db);
      m.edge_face0[db] = t2;
      m.edge_face0[dc] = t1;
      m.edge_face1[dc] = t2;
      m.replace_face(cb, t1, t2);
      Flip f;
      f.split = true;
      f.edge = e, f.db = db, f.dc = dc, f.ca = ca, f.cb = cb, f.t1 = t1, f.t2 = t2;
      f.a = a, f.b = b, f.c = c, f.d = d, f.s = t;
      flips_->push_back(f);
      ++report_.boundary_splits;
      for (int g : {ca, cb, dc}) push(g);
    }
    flip_until_delaunay();
  }

  // The final complex: vertices (input ones first, in their numbering, then
  // the split vertices), triangle rows in slot order (top simplex ids are
  // the slots).
  const Index final_triangles = static_cast<Index>(m.tri_v.size() / 3), final_edges = static_cast<Index>(m.length.size());
  Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>> rows(m.tri_v.data(), final_triangles, 3);
  complex_ = std::make_unique<SimplicialComplex>(rows, positions);
  if (complex_->num_simplices(1) != final_edges || complex_->num_vertices() != positions.rows())
    throw InputError(who + "internal error: the flipped complex's edges or vertices do not match its slots");
  const auto new_triangle_edges = complex_->top_simplex_faces(1);
  const auto new_triangles = complex_->simplices(2);
  edge_of_slot_.resize(final_edges);
  for (Index t = 0; t < final_triangles; ++t)
    for (int i = 0; i < 3; ++i) {
      const int v = m.tri_v[3 * t + i];
      const int position = v == new_triangles(t, 0) ? 0 : v == new_triangles(t, 1) ? 1 : 2;
      edge_of_slot_[m.tri_e[3 * t + i]] = new_triangle_edges(t, 2 - position);
    }
  std::vector<char> changed(final_edges, 0);
  for (const Flip& f : *flips_) changed[f.edge] = 1;
  lengths_.resize(final_edges);
  input_edge_ = Eigen::VectorXi::Constant(final_edges, -1);
  for (Index slot = 0; slot < final_edges; ++slot) {
    const Index edge = edge_of_slot_[slot];
    lengths_[edge] = m.length[slot];
    if (slot < num_edges && !changed[slot]) input_edge_[edge] = static_cast<int>(slot);
  }
  for (Index slot = 0; slot < final_edges; ++slot) {
    if (!refused[slot] || !non_delaunay(static_cast<int>(slot))) continue;
    if (report_.refused_flips++ == 0) report_.refused_edge = edge_of_slot_[slot];
  }
  for (Index e = 0; e < final_edges; ++e) report_.negative_boundary_edges += obtuse_boundary(static_cast<int>(e));
  geometry_ = std::make_unique<Geometry>(*complex_, lengths_);
  report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const Geometry& IntrinsicTriangulation::geometry() const { return *geometry_; }

Eigen::VectorXd IntrinsicTriangulation::transfer(int k, const Eigen::VectorXd& alpha) const {
  if (k < 0 || k > 2)
    throw InputError("IntrinsicTriangulation::transfer: degree " + std::to_string(k) + " is outside 0..2");
  if (alpha.size() != input_sizes_[k]) {
    std::ostringstream message;
    message << "IntrinsicTriangulation::transfer: a " << k << "-cochain of the input has " << input_sizes_[k]
            << " values, not " << alpha.size();
    throw InputError(message.str());
  }
  // Slot values, each in the sorted orientation of its slot's current simplex.
  Eigen::VectorXd slots = Eigen::VectorXd::Zero(complex_->num_simplices(k));
  slots.head(alpha.size()) = alpha;
  if (k == 0) {
    // The Whitney 0-form (linear interpolation) at a split vertex.
    for (const Flip& f : *flips_)
      if (f.split) slots[f.d] = (1 - f.s) * slots[f.a] + f.s * slots[f.b];
    return slots;  // vertex slots are the complex's vertex ids
  }
  if (k == 1) {
    // The Whitney 1-form of the current values integrated along each new
    // edge: over a segment [x, y] of a triangle that is
    // Σ_{i<j} ω_ij (λ_i(x)λ_j(y) − λ_i(y)λ_j(x)); along cd across a flipped
    // quad it is (1 − s)(ω(c→a) + ω(a→d)) + s(ω(c→b) + ω(b→d)); along the
    // pieces of an edge ab split at d = a + t(b − a), t ω(a→b) and
    // (1 − t) ω(a→b), and from d to c, (1 − t) ω(a→c) + t ω(b→c).
    auto along = [&](int slot, int u, int v) { return u < v ? slots[slot] : -slots[slot]; };
    auto store = [&](int slot, int u, int v, double value) { slots[slot] = u < v ? value : -value; };
    for (const Flip& f : *flips_) {
      if (f.split) {
        const double ab = along(f.edge, f.a, f.b);
        const double to_c = (1 - f.s) * along(f.ca, f.a, f.c) + f.s * along(f.cb, f.b, f.c);  // ∫ from d to c
        store(f.edge, f.a, f.d, f.s * ab);
        store(f.db, f.d, f.b, (1 - f.s) * ab);
        store(f.dc, f.d, f.c, to_c);
      } else {
        const double cd = (1 - f.s) * (along(f.ca, f.c, f.a) + along(f.ad, f.a, f.d)) +
                          f.s * (along(f.cb, f.c, f.b) + along(f.bd, f.b, f.d));
        store(f.edge, f.c, f.d, cd);
      }
    }
    Eigen::VectorXd result(slots.size());
    for (Index slot = 0; slot < slots.size(); ++slot) result[edge_of_slot_[slot]] = slots[slot];
    return result;
  }
  // k = 2: the Whitney 2-form (constant density per triangle) integrated
  // over the new triangles: a flip splits the quad's total, oriented as
  // t1 = (a, b, c), by area — (c, a, d) holds the part s of both triangles,
  // (d, b, c) the rest; a split at a + t(b − a) gives (a, d, c) the part t.
  for (const Flip& f : *flips_) {
    if (f.split) {
      const double total = order_sign(f.a, f.b, f.c) * slots[f.t1];
      slots[f.t1] = order_sign(f.a, f.d, f.c) * f.s * total;
      slots[f.t2] = order_sign(f.d, f.b, f.c) * (1 - f.s) * total;
    } else {
      const double total = order_sign(f.a, f.b, f.c) * slots[f.t1] + order_sign(f.b, f.a, f.d) * slots[f.t2];
      slots[f.t1] = order_sign(f.c, f.a, f.d) * f.s * total;
      slots[f.t2] = order_sign(f.d, f.b, f.c) * (1 - f.s) * total;
    }
  }
  return slots;  // triangle slots are the complex's top simplex ids
}

Eigen::VectorXd IntrinsicTriangulation::to_input(int k, const Eigen::VectorXd& beta) const {
  if (k < 0 || k > 2)
    throw InputError("IntrinsicTriangulation::to_input: degree " + std::to_string(k) + " is outside 0..2");
  if (beta.size() != complex_->num_simplices(k)) {
    std::ostringstream message;
    message << "IntrinsicTriangulation::to_input: a " << k << "-cochain of the intrinsic complex has "
            << complex_->num_simplices(k) << " values, not " << beta.size();
    throw InputError(message.str());
  }
  // Vertex slots and triangle slots are the complex's ids; the input's come
  // first. A vertex value is its own (the split vertices are dropped).
  if (k == 0) return beta.head(input_sizes_[0]);
  const std::vector<Flip>& steps = *flips_;
  if (k == 1) {
    Eigen::VectorXd slots(beta.size());
    for (Index slot = 0; slot < slots.size(); ++slot) slots[slot] = beta[edge_of_slot_[slot]];
    auto along = [&](int slot, int u, int v) { return u < v ? slots[slot] : -slots[slot]; };
    auto store = [&](int slot, int u, int v, double value) { slots[slot] = u < v ? value : -value; };
    for (auto f = steps.rbegin(); f != steps.rend(); ++f) {
      if (f->split) {  // ab = ad + db, exactly
        store(f->edge, f->a, f->b, along(f->edge, f->a, f->d) + along(f->db, f->d, f->b));
      } else {
        // ∫ along ab of the Whitney 1-form of (c, a, d) and (d, b, c): ab
        // crosses cd at c + r (d − c), so it runs from a to that point in
        // (c, a, d) and on to b in (d, b, c).
        const double ab = (1 - f->r) * (along(f->ca, f->a, f->c) + along(f->cb, f->c, f->b)) +
                          f->r * (along(f->ad, f->a, f->d) + along(f->bd, f->d, f->b));
        store(f->edge, f->a, f->b, ab);
      }
    }
    return slots.head(input_sizes_[1]);  // input edges are the first slots
  }
  // k = 2: ∫ over each old triangle of the Whitney 2-form (constant density
  // per triangle) of the current ones: across a flip (a, b, c) takes the
  // part r of the quad's total, (b, a, d) the rest; a split's two halves sum.
  Eigen::VectorXd slots = beta;
  for (auto f = steps.rbegin(); f != steps.rend(); ++f) {
    if (f->split) {
      const double total =
          order_sign(f->a, f->d, f->c) * slots[f->t1] + order_sign(f->d, f->b, f->c) * slots[f->t2];
      slots[f->t1] = order_sign(f->a, f->b, f->c) * total;
    } else {
      const double total =
          order_sign(f->c, f->a, f->d) * slots[f->t1] + order_sign(f->d, f->b, f->c) * slots[f->t2];
      slots[f->t1] = order_sign(f->a, f->b, f->c) * f->r * total;
      slots[f->t2] = order_sign(f->b, f->a, f->d) * (1 - f->r) * total;
    }
  }
  return slots.head(input_sizes_[2]);
}

}  // namespace dec
