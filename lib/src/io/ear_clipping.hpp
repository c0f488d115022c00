#pragma once
/// @file io/ear_clipping.hpp (internal)
/// Splitting one simple polygon of a surface file into triangles, for
/// ReadOptions::triangulate (docs/io-surface.md, "Polygons").
///
/// The polygon is projected to its best-fit plane and cut by ear clipping
/// (Meisters, "Polygons have ears", Amer. Math. Monthly 82, 1975; the
/// O(k²) bookkeeping of Eberly, "Triangulation by ear clipping", 2002).
/// The plane is spanned by the polygon's area bivector
/// B = Σ p_i ∧ p_{i+1}, which in R³ is Newell's normal (Sutherland, Sproull
/// and Schumacker, "A characterization of ten hidden-surface algorithms",
/// 1974, p. 15) written as a 2-form; the same sum works in any dimension,
/// so 2D and nOFF polygons take the same path. Ear clipping never makes a
/// duplicate or overlapping triangle and handles non-convex polygons; a
/// polygon that is not simple in that plane, or has zero area, is refused
/// with the reason, never repaired.

#include <string>
#include <vector>

namespace dec::io::detail {

class EarClipper {
 public:
  /// Cuts the polygon of `k` ≥ 3 vertex rows `corners` (positions: row r
  /// is `coordinates[r * dimension …]`) into k − 2 triangles written to
  /// `triangles` (3(k − 2) rows), each in the polygon's orientation. A
  /// convex polygon gives the fan from its first corner: (c0, c1, c2),
  /// (c0, c2, c3), …
  /// @return empty, or why the polygon cannot be triangulated (zero area,
  /// corners at one position, edges that cross or touch, folds), naming
  /// vertices by the file's numbers (row + `base`).
  std::string triangulate(const int* corners, int k, const double* coordinates, int dimension, int base,
                          int* triangles);
  /// Polygons of more corners than this are refused: the check that the
  /// polygon is simple takes O(k²): 1.2–1.4 s for a convex polygon of
  /// this size on the 2-core development VM.
  static constexpr int max_corners = 20000;

 private:
  double orient(int a, int b, int c) const;  // twice the signed area of (a, b, c) in the plane
  std::string check_simple(int k, const int* corners, int base) const;
  bool is_ear(int corner) const;
  void update_reflex(int corner);

  std::vector<double> bivector_, centre_, axes_;  // scratch, kept between polygons
  std::vector<double> x_, y_;                     // the corners in the plane
  std::vector<int> prev_, next_;                  // the polygon left to cut, as a ring
  std::vector<char> ear_, reflex_;                // reflex_: not strictly convex, still in the ring
  std::vector<int> reflex_list_;                  // the reflex corners, and stale entries
  std::size_t stale_ = 0;
  double tolerance_ = 0;                          // |orient| below this is 0
};

}  // namespace dec::io::detail
