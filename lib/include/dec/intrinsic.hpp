#pragma once
/// @file intrinsic.hpp
/// The intrinsic Delaunay triangulation of a triangle surface, and the
/// transfer of cochains onto it (docs/intrinsic.md).
///
/// A surface's edge lengths define a flat metric on each triangle. Flipping
/// an interior edge ab shared by triangles abc and abd replaces it by the
/// other diagonal cd of the quad, laid out flat: the metric — the surface —
/// does not change, only its triangulation (Fisher, Springborn, Bobenko,
/// Schröder, "An algorithm for the construction of intrinsic Delaunay
/// triangulations with applications to digital geometry processing", 2006;
/// Bobenko & Springborn, "A discrete Laplace–Beltrami operator for simplicial
/// surfaces", 2007). Lawson's algorithm flips every edge whose opposite
/// angles α, β have cot α + cot β < 0 until none is left; on the result
/// every interior cotan weight ⋆1 = ½(cot α + cot β) is nonnegative and
/// every interior vertex's circumcentric dual cell is its intrinsic Voronoi
/// cell, of positive area.
///
/// **Simplicial flips only.** An intrinsic flip may create an edge between
/// two vertices already joined by another edge (then the result is a
/// Δ-complex, not a simplicial complex) or a triangle equal to an existing
/// one. The library's complexes are simplicial, so such a flip is refused and
/// counted (`IntrinsicDelaunayReport::refused_flips`, with one such edge
/// named): the edge stays, and so does its negative weight. On the meshes
/// measured (docs/intrinsic.md) this leaves none or a handful of edges.
/// Edges in more than two triangles (non-manifold) and boundary edges are
/// never flipped. A boundary edge whose opposite angle is obtuse (or right) would keep
/// a negative weight ½ cot, and its end vertices may lose dual area: such an
/// edge is split at its midpoint (the boundary part of Delaunay refinement,
/// Sharp & Crane, "Navigating intrinsic triangulations", 2019) and the flips
/// resume, until no such edge is left or `max_boundary_splits` is spent
/// (what is left is counted in `negative_boundary_edges`).
///
/// **Numbering.** The vertices are the input complex's, in its numbering and
/// with its positions, followed by the split vertices (midpoints of input
/// boundary edges, so on the input surface); positions are kept for output
/// only: the metric is the edge lengths, `geometry()` is built from them.
/// Input triangles keep their row (a flip rewrites the two triangles it
/// touches in place; a split adds one after them); edges are numbered as in
/// every complex (lexicographic), and `input_edge()` tells which are input
/// edges.
///
/// **Cochains.** `transfer(k, α)` maps a k-cochain of the input onto the
/// intrinsic complex by following each flip with the Whitney forms of the
/// quad: the new edge cd gets ∫_cd of the Whitney 1-form of α, the two new
/// triangles the integrals of its Whitney 2-form. This is the remeshing map
/// of the DEC paper §14 for k = 2 (values from area overlaps), and for k = 1
/// it keeps every value on an edge the flip leaves alone, so the pairing of
/// α with every chain common to both complexes is preserved exactly, and it
/// commutes with d. (DEC §14's k = 1 formula, by overlaps of support
/// volumes, changes the values of unflipped edges next to a flip.) A split
/// halves an edge's value and a triangle's; 0-cochains keep every input
/// vertex's value and interpolate linearly at split vertices.

#include <dec/complex.hpp>
#include <dec/geometry.hpp>

#include <memory>
#include <string>

namespace dec {

struct IntrinsicDelaunayOptions {
  /// An interior edge is Delaunay when cot α + cot β ≥ −tolerance
  /// (dimensionless; 0 would flip cocircular quads back and forth on
  /// round-off).
  double tolerance = 1e-12;
  /// Boundary edges opposite an obtuse angle are split at their midpoint
  /// (then flipped around again), at most this many times in all; −1: eight
  /// times the input's boundary edges; 0: no split (vertices stay the input's).
  Index max_boundary_splits = -1;
};

/// What the flips did and what is left.
struct IntrinsicDelaunayReport {
  Index flips = 0;                  ///< edges flipped
  Index refused_flips = 0;          ///< non-Delaunay interior edges left: their flip is not simplicial
  Index refused_edge = -1;          ///< one of them (an edge of `complex()`), or −1
  Index non_manifold_edges = 0;     ///< edges in more than two triangles (never flipped)
  /// Boundary edges left opposite an angle that is obtuse or right (to
  /// 1e-6 in cot: weights ½ cot the stars would call negative or zero).
  Index negative_boundary_edges = 0;
  Index boundary_splits = 0;        ///< boundary edges split (vertices added)
  Index input_non_delaunay = 0;     ///< interior edges of the input with cot α + cot β < −tolerance
  double seconds = 0;
};

class IntrinsicTriangulation {
 public:
  /// The intrinsic Delaunay triangulation of a triangle surface (n = 2)
  /// with positions, its metric the distances between its vertices. Keeps no
  /// reference to `surface`.
  /// @throws InputError if `surface` is not 2-dimensional or has no positions.
  explicit IntrinsicTriangulation(const SimplicialComplex& surface, const IntrinsicDelaunayOptions& options = {});
  /// The same with the metric of given edge lengths (#F_1, in `surface.simplices(1)`
  /// order). @throws InputError on a length ≤ 0 or non-finite (naming the edge).
  IntrinsicTriangulation(const SimplicialComplex& surface, const Eigen::VectorXd& edge_lengths,
                         const IntrinsicDelaunayOptions& options = {});
  IntrinsicTriangulation(IntrinsicTriangulation&&) noexcept;
  IntrinsicTriangulation& operator=(IntrinsicTriangulation&&) noexcept;
  ~IntrinsicTriangulation();

  /// The flipped complex: the input's vertices (and positions) first, then
  /// the split vertices; as many triangles and edges as the input when
  /// nothing was split.
  const SimplicialComplex& complex() const { return *complex_; }
  /// One length per edge of `complex()`, in `simplices(1)` order.
  const Eigen::VectorXd& edge_lengths() const { return lengths_; }
  /// The metric of `edge_lengths()` on `complex()` (built on first request).
  const Geometry& geometry() const;
  const IntrinsicDelaunayReport& report() const { return report_; }
  /// For each edge of `complex()`, the id of the same edge in the input, or
  /// −1 for an edge a flip created.
  const Eigen::VectorXi& input_edge() const { return input_edge_; }
  /// The input's k-cochain α (#F_k of the input, 0 ≤ k ≤ 2) on `complex()`
  /// (file comment, "Cochains"). @throws InputError on a wrong degree or size.
  Eigen::VectorXd transfer(int k, const Eigen::VectorXd& alpha) const;
  /// The other way: a k-cochain β of `complex()` on the input, the steps
  /// replayed backwards with the same Whitney rule (an unflipped edge keeps
  /// its value, the old diagonal ab gets ∫_ab of β's Whitney 1-form, a split
  /// edge the sum of its halves, the two old triangles of a flip their
  /// integrals of β's Whitney 2-form; vertex values are kept and the split
  /// vertices dropped). It commutes with d; `to_input(k, transfer(k, α))`
  /// is α where the Whitney forms reproduce α (a constant 1-form on a flat
  /// surface), and keeps α on every common simplex. For output: fields
  /// computed on the intrinsic triangulation, written on the user's mesh.
  /// @throws InputError on a wrong degree or size.
  Eigen::VectorXd to_input(int k, const Eigen::VectorXd& beta) const;

 private:
  struct Flip;
  void build(const SimplicialComplex& surface, const Eigen::VectorXd& lengths, const IntrinsicDelaunayOptions& options);

  std::unique_ptr<SimplicialComplex> complex_;
  Eigen::VectorXd lengths_;
  Eigen::VectorXi input_edge_;
  Eigen::VectorXi edge_of_slot_;  // working edge slot (= input edge id) → edge of complex()
  std::unique_ptr<std::vector<Flip>> flips_;
  std::unique_ptr<Geometry> geometry_;  // built with the triangulation
  IntrinsicDelaunayReport report_;
  Index input_sizes_[3] = {0, 0, 0};
};

}  // namespace dec
