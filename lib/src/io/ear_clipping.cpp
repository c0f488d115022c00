/// @file io/ear_clipping.cpp
/// Ear clipping of one polygon in its best-fit plane (ear_clipping.hpp).

#include "ear_clipping.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

namespace dec::io::detail {

namespace {

std::string vertex_pair(const int* corners, int i, int j, int base) {
  return std::to_string(static_cast<long long>(corners[i]) + base) + "–" +
         std::to_string(static_cast<long long>(corners[j]) + base);
}

}  // namespace

double EarClipper::orient(int a, int b, int c) const {
  return (x_[b] - x_[a]) * (y_[c] - y_[a]) - (y_[b] - y_[a]) * (x_[c] - x_[a]);
}

std::string EarClipper::triangulate(const int* corners, int k, const double* coordinates, int dimension, int base,
                                    int* triangles) {
  if (k > max_corners) {
    return "a polygon of " + std::to_string(k) + " corners is more than the " + std::to_string(max_corners) +
           " that are triangulated";
  }
  const std::size_t d = static_cast<std::size_t>(dimension);
  const auto point = [&](int i) { return coordinates + static_cast<std::size_t>(corners[i]) * d; };

  // Positions relative to the centroid: the bivector is translation
  // invariant, and small relative coordinates round better.
  centre_.assign(d, 0.0);
  for (int i = 0; i < k; ++i) {
    for (std::size_t c = 0; c < d; ++c) centre_[c] += point(i)[c];
  }
  for (double& c : centre_) c /= k;
  double scale2 = 0;  // the largest squared distance from the centroid
  for (int i = 0; i < k; ++i) {
    double r2 = 0;
    for (std::size_t c = 0; c < d; ++c) r2 += (point(i)[c] - centre_[c]) * (point(i)[c] - centre_[c]);
    scale2 = std::max(scale2, r2);
  }

  // B = Σ u_i ∧ u_{i+1} (twice the area 2-form); in R³ its entries are
  // Newell's normal. Its column of largest norm lies in its plane.
  bivector_.assign(d * d, 0.0);
  for (int i = 0; i < k; ++i) {
    const double* p = point(i);
    const double* q = point((i + 1) % k);
    for (std::size_t a = 0; a < d; ++a) {
      for (std::size_t b = a + 1; b < d; ++b) {
        const double w = (p[a] - centre_[a]) * (q[b] - centre_[b]) - (p[b] - centre_[b]) * (q[a] - centre_[a]);
        bivector_[a * d + b] += w;
        bivector_[b * d + a] -= w;
      }
    }
  }
  std::size_t column = 0;
  double column_norm2 = 0;
  for (std::size_t b = 0; b < d; ++b) {
    double n2 = 0;
    for (std::size_t a = 0; a < d; ++a) n2 += bivector_[a * d + b] * bivector_[a * d + b];
    if (n2 > column_norm2) column = b, column_norm2 = n2;
  }
  // e1 = that column, normalised; e2 = −B e1 / σ. Then the projected
  // polygon's doubled signed area is e1ᵀ B e2 = |B e1|²/σ = σ > 0: the
  // projection keeps the polygon's orientation.
  tolerance_ = 64 * DBL_EPSILON * scale2;
  axes_.assign(2 * d, 0.0);
  double* e1 = axes_.data();
  double* e2 = axes_.data() + d;
  double sigma = 0;
  if (column_norm2 > 0) {
    const double norm = std::sqrt(column_norm2);
    for (std::size_t a = 0; a < d; ++a) e1[a] = bivector_[a * d + column] / norm;
    for (std::size_t a = 0; a < d; ++a) {
      for (std::size_t b = 0; b < d; ++b) e2[a] -= bivector_[a * d + b] * e1[b];
    }
    for (std::size_t a = 0; a < d; ++a) sigma += e2[a] * e2[a];
    sigma = std::sqrt(sigma);
  }
  if (!(sigma > tolerance_)) return "zero area (its corners lie on a line, or its parts cancel where it crosses itself)";
  for (std::size_t a = 0; a < d; ++a) e2[a] /= sigma;

  x_.assign(static_cast<std::size_t>(k), 0.0);
  y_.assign(static_cast<std::size_t>(k), 0.0);
  for (int i = 0; i < k; ++i) {
    for (std::size_t c = 0; c < d; ++c) {
      const double u = point(i)[c] - centre_[c];
      x_[i] += u * e1[c];
      y_[i] += u * e2[c];
    }
  }
  if (std::string problem = check_simple(k, corners, base); !problem.empty()) return problem;

  // Ear clipping. The search for an ear resumes after the last one cut, so
  // a convex polygon gives the fan from its first corner.
  prev_.resize(static_cast<std::size_t>(k));
  next_.resize(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    prev_[i] = (i + k - 1) % k;
    next_[i] = (i + 1) % k;
  }
  // Only a corner that is not strictly convex can lie in a candidate ear
  // (Eberly, section 2): those are the ones is_ear() looks at.
  reflex_.assign(static_cast<std::size_t>(k), 0);
  reflex_list_.clear();
  stale_ = 0;
  for (int i = 0; i < k; ++i) {
    if (!(orient(prev_[i], i, next_[i]) > tolerance_)) {
      reflex_[i] = 1;
      reflex_list_.push_back(i);
    }
  }
  ear_.resize(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) ear_[i] = is_ear(i);
  int* out = triangles;
  const auto cut = [&](int corner) {
    *out++ = corners[prev_[corner]];
    *out++ = corners[corner];
    *out++ = corners[next_[corner]];
  };
  int cursor = 1, remaining = k;
  for (; remaining > 3; --remaining) {
    for (int steps = 0; !ear_[cursor]; ++steps) {
      if (steps == remaining) return "no corner can be cut off as a triangle of nonzero area (collinear corners)";
      cursor = next_[cursor];
    }
    cut(cursor);
    const int before = prev_[cursor], after = next_[cursor];
    next_[before] = after;
    prev_[after] = before;
    reflex_[cursor] = 0;  // cut off: no longer in the polygon
    cursor = after;
    update_reflex(before);
    update_reflex(after);
    ear_[before] = is_ear(before);
    ear_[after] = is_ear(after);
  }
  if (!(orient(prev_[cursor], cursor, next_[cursor]) > tolerance_)) {
    return "no corner can be cut off as a triangle of nonzero area (collinear corners)";
  }
  cut(cursor);
  return {};
}

// Cutting an ear can make its neighbours convex, never reflex. The list
// keeps stale entries (reflex_ cleared) until they are half of it.
void EarClipper::update_reflex(int i) {
  if (!reflex_[i] || !(orient(prev_[i], i, next_[i]) > tolerance_)) return;
  reflex_[i] = 0;
  if (++stale_ * 2 > reflex_list_.size()) {
    reflex_list_.erase(std::remove_if(reflex_list_.begin(), reflex_list_.end(), [&](int r) { return !reflex_[r]; }),
                       reflex_list_.end());
    stale_ = 0;
  }
}

// Whether corner i with its neighbours in the ring is a strictly convex
// triangle holding no other remaining corner, even on its boundary.
bool EarClipper::is_ear(int i) const {
  const int a = prev_[i], c = next_[i];
  if (!(orient(a, i, c) > tolerance_)) return false;
  for (const int r : reflex_list_) {
    if (!reflex_[r] || r == a || r == i || r == c) continue;
    if (orient(a, i, r) >= -tolerance_ && orient(i, c, r) >= -tolerance_ && orient(c, a, r) >= -tolerance_) {
      return false;
    }
  }
  return true;
}

// A polygon is simple when no two edges meet except neighbours at their
// shared corner; O(k²).
std::string EarClipper::check_simple(int k, const int* corners, int base) const {
  const auto sign = [&](double o) { return o > tolerance_ ? 1 : (o < -tolerance_ ? -1 : 0); };
  // c on segment a–b, given that the three are collinear.
  const auto between = [&](int a, int b, int c) {
    return (x_[a] - x_[c]) * (x_[b] - x_[c]) + (y_[a] - y_[c]) * (y_[b] - y_[c]) <= tolerance_;
  };
  for (int i = 0; i < k; ++i) {
    const int j = (i + 1) % k, h = (i + k - 1) % k;
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
    if (dx * dx + dy * dy <= tolerance_) {
      return "vertices " + vertex_pair(corners, i, j, base) + " are at the same position (a zero-length edge)";
    }
    if (sign(orient(h, i, j)) == 0 &&
        (x_[h] - x_[i]) * (x_[j] - x_[i]) + (y_[h] - y_[i]) * (y_[j] - y_[i]) > 0) {
      return "it folds back on itself at vertex " + std::to_string(static_cast<long long>(corners[i]) + base) +
             " (edges " + vertex_pair(corners, h, i, base) + " and " + vertex_pair(corners, i, j, base) + " overlap)";
    }
  }
  for (int i = 0; i < k; ++i) {
    const int a = i, b = (i + 1) % k;
    for (int j = i + 2; j < k; ++j) {
      const int c = j, e = (j + 1) % k;
      if (e == a) continue;  // neighbours
      const int s1 = sign(orient(a, b, c)), s2 = sign(orient(a, b, e));
      const int s3 = sign(orient(c, e, a)), s4 = sign(orient(c, e, b));
      const bool meet = (s1 * s2 < 0 && s3 * s4 < 0) || (s1 == 0 && between(a, b, c)) ||
                        (s2 == 0 && between(a, b, e)) || (s3 == 0 && between(c, e, a)) ||
                        (s4 == 0 && between(c, e, b));
      if (meet) {
        return "it is not simple: its edges " + vertex_pair(corners, a, b, base) + " and " +
               vertex_pair(corners, c, e, base) + " cross or touch (in its best-fit plane)";
      }
    }
  }
  return {};
}

}  // namespace dec::io::detail
