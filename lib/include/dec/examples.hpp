#pragma once
/// @file examples.hpp
/// The example complexes of the Poincaré paper (Desbrun, Leok, Marsden,
/// *Discrete Poincaré Lemma*, Appl. Numer. Math. 53 (2005), "DPL"), and
/// closed surfaces (sphere, torus) to test the calculus on.
///
/// Every generator returns a Mesh with no unused vertex, `source` naming
/// the generator and its parameters, and positively oriented top
/// simplices: for a d-mesh in R^d, det of the edge vectors from the first
/// vertex > 0; for the closed surfaces in R^3, the right-hand normal
/// (b − a) × (c − a) of each triangle [a, b, c] points outward.
/// The figures of DPL are missing from our text extraction
/// (shared/papers/discrete-poincare-lemma.md); where the text leaves the
/// construction open, the reading chosen is stated below.

#include <dec/mesh.hpp>

namespace dec {

/// Which shape the lattice of `regular_plane` has.
enum class PlaneLattice {
  /// Equilateral triangles with sides 1/n: the grid point (i, j) sits at
  /// (i + j/2, j·√3/2)/n, so the patch is a rhombus with unit sides.
  equilateral,
  /// Right isosceles triangles on the unit square: (i, j) at (i/n, j/n).
  /// The diagonals run from (i+1, j) to (i, j+1), the direction in which
  /// DPL Example 42's cube split cuts every face of the cube, so this is
  /// the trace of `box(n)` on each of its faces.
  right,
};

/// The regular triangulation of the plane of DPL Example 37, restricted
/// to a patch of n × n lattice cells: the "three-directional" lattice,
/// whose edges run in the directions of (1,0), (0,1) and (−1,1) in lattice
/// coordinates (i, j). Cell (i, j) is split by its diagonal (i+1, j)–(i, j+1)
/// into [(i,j), (i+1,j), (i,j+1)] and [(i+1,j), (i+1,j+1), (i,j+1)].
/// Both shapes (`PlaneLattice`) have the same combinatorics; one is a shear
/// of the other. Vertices are numbered i·(n+1) + j (first lattice index
/// slowest), triangles cell by cell in the same order. Positions #V × 2.
/// Sizes: (n+1)² vertices, 3n² + 2n edges, 2n² triangles; a disk (Euler 1).
/// DPL Example 37 states that this triangulation can be built by repeated
/// one-ring cone augmentation (Defs. 35–36) from a single triangle, i.e.
/// it is generalized star-shaped; tests/test_examples.cpp checks that.
/// @throws InputError unless n ≥ 1.
Mesh regular_plane(int n, PlaneLattice lattice = PlaneLattice::equilateral);

/// The triangulated sphere S^{d−1} that `star_ball` cones over.
enum class SphereTriangulation {
  /// Boundary of the cross-polytope: vertices ±e_a (numbered +e_0, −e_0,
  /// +e_1, −e_1, …), one facet per choice of a sign on each axis: 2d
  /// vertices, 2^d facets.
  cross_polytope,
  /// Boundary of the regular d-simplex inscribed in the unit sphere:
  /// d + 1 vertices, d + 1 facets.
  simplex,
};

/// DPL Example 26: the trivially star-shaped triangulation of the ball
/// B^d (d = `dimension`) around a centre vertex c, in `shells` concentric
/// shells. The sphere triangulation (`sphere`) has unit vertices u_i;
/// v_i^k = k·u_i is "the projection of v_i to the k-th concentric sphere"
/// (v_i^0 = c = the origin). Since all the v_i^k lie on the rays of the
/// u_i, the k-th "sphere" is the polytope k·(sphere triangulation), and the
/// ball has the volume of the outer polytope.
///
/// Each cone [c, v_1, …, v_d] over a facet is filled as the paper says:
/// - shell 1 is the cone [v_1^0, v_1^1, …, v_d^1] itself;
/// - the shell between the spheres k and k+1, k odd, is the staircase
///   [v_1^{k+1} … v_j^{k+1}, v_j^k … v_d^k], j = 1 … d (for k = 1 the
///   paper's [v_1^2, v_1^1, …, v_d^1], [v_1^2, v_2^2, v_2^1, …, v_d^1], …,
///   [v_1^2 … v_d^2, v_d^1]);
/// - for k even the staircase "leapfrogs at the last vertex":
///   [v_1^k … v_j^k, v_j^{k+1} … v_d^{k+1}], j = d … 1, starting with the
///   paper's [v_1^2, …, v_d^2, v_d^3].
/// Reading of "consistent triangulation of S^{d−1}": the staircase of a
/// cone depends on the order of its base vertices v_1 … v_d, and the
/// staircases of two neighbouring cones agree on their common side only if
/// both orders agree on the shared vertices. We therefore order every
/// facet by one global order of the sphere's vertices (their numbering
/// above), not by its orientation, and orient each simplex afterwards:
/// if its signed volume in the order above is negative, its first two
/// vertices are swapped. (Each shell of a cone is the projective image of
/// a prism over the facet, so a staircase triangulates it.)
/// tests/test_examples.cpp checks that the result tiles the ball and is
/// trivially star-shaped about c (Def. 21: every cone c ◇ σ is a chain of
/// the complex). In 2D and 3D that holds without the leapfrogging too;
/// we keep the paper's pattern.
///
/// Numbering: vertex 0 is c, then v_i^k as 1 + (k−1)·m + i (m sphere
/// vertices, k = 1 … shells); positions #V × d. Top simplices shell by
/// shell from the centre out, facet by facet within a shell. Sizes: with F
/// facets, F·(1 + d·(shells − 1)) d-simplices; Euler 1; the boundary is the
/// outer sphere (Euler 1 + (−1)^{d−1}).
/// @throws InputError unless 1 ≤ dimension ≤ 10 and shells ≥ 1.
Mesh star_ball(int dimension, int shells, SphereTriangulation sphere = SphereTriangulation::cross_polytope);

/// DPL Example 46: a trivially star-shaped complex augmented by one vertex
/// so that it becomes non-contractible. Our reading (the figure is
/// missing): by Remark 38 the augmentation must be a cone w ◇ c_1 over a
/// boundary chain c_1 that is *not* connected, i.e. not within a one-ring
/// (Def. 35); a cone over a connected boundary path leaves a contractible
/// complex contractible. So:
/// - K, trivially star-shaped (Def. 21): the fan of 7 triangles [c, v_i,
///   v_{i+1}] of the star-shaped heptagon with a V-shaped notch
///   c = (0,0); v_0..v_6 = (−2,−2), (2,−2), (2,2), (1,2), (0,1), (−1,2),
///   (−2,2) (one shell of Example 26 over this polygon);
/// - w = (0, 3), coned over the two disjoint top edges [v_2, v_3] and
///   [v_5, v_6]: the triangles [v_3, v_2, w] and [v_6, v_5, w].
/// They close the notch into a square hole (v_3, w, v_5, v_4). The result
/// is a planar annulus up to one pinch: its Euler characteristic is 0
/// (Betti numbers 1, 1, 0), it is an orientable pseudomanifold, but w is a
/// pinch vertex (its link is two disjoint edges, as for any one-vertex cone
/// over a disconnected chain), so the boundary is one closed curve through
/// w twice (the outer boundary and the hole's), Euler −1, not two circles.
/// Numbering: c = 0, v_i = 1 + i, w = 8; the 7 fan triangles first
/// (rows 0–6), then the two cone triangles (rows 7, 8). Positions 9 × 2,
/// area 16. `refine` makes it as fine as needed.
Mesh example46();

/// The unit sphere centred at the origin: the icosahedron (12 vertices,
/// 20 triangles) refined `subdivisions` times 1 → 4 at edge midpoints,
/// each new vertex projected to the sphere (`refine` with
/// `RefineOptions::project_to_sphere`). Outward oriented; 20·4^s
/// triangles, 30·4^s edges, 10·4^s + 2 vertices; Euler 2.
/// @throws InputError unless 0 ≤ subdivisions ≤ 12.
Mesh icosphere(int subdivisions);

/// A badly shaped sphere, as scans are: `icosphere(subdivisions)` with each
/// triangle abc split 1-to-3 at the point 0.95·(a + b)/2 + 0.05·c projected
/// to the sphere (close to the middle of ab). The angles opposite each old
/// edge are then near 180°: a third of the edges are not Delaunay and the
/// old vertices' circumcentric dual areas are negative. Vertices: the
/// icosphere's, then one per triangle (row V + t); 60·4^s triangles (3t,
/// 3t + 1, 3t + 2 from triangle t), outward oriented; Euler 2.
/// @throws InputError unless 0 ≤ subdivisions ≤ 11.
Mesh irregular_icosphere(int subdivisions);

/// The torus ((R + r cos φ) cos θ, (R + r cos φ) sin θ, r sin φ) in R^3,
/// sampled at θ_i = 2πi/n_major, φ_j = 2πj/n_minor; vertex (i, j) is row
/// i·n_minor + j; each cell (i, j) gives [(i,j), (i+1,j), (i+1,j+1)] and
/// [(i,j), (i+1,j+1), (i,j+1)] (indices mod n), outward oriented.
/// 2·n_major·n_minor triangles, Euler 0.
/// @throws InputError unless n_major, n_minor ≥ 3 and 0 < r < R (finite).
Mesh torus_surface(int n_major, int n_minor, double R = 1.0, double r = 0.4);

/// The same torus with every odd ring (j odd) rotated by half a step in θ,
/// and each band between two rings cut into triangles with a base on one
/// ring and the apex on the other. The aligned grid of `torus_surface`
/// has cells that are isosceles trapezoids, which are cyclic: each cell
/// diagonal gets ⋆1 = 0. Here, with n_major ≈ 2·n_minor and r/R = 0.4,
/// every triangle is acute and ⋆1 is positive. Same vertex numbering,
/// 2·n_major·n_minor triangles, outward oriented, Euler 0.
/// @throws InputError unless n_major ≥ 3, n_minor ≥ 4 is even, 0 < r < R.
Mesh torus_surface_staggered(int n_major, int n_minor, double R = 1.0, double r = 0.4);

}  // namespace dec
