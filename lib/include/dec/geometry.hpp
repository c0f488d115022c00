#pragma once
/// @file geometry.hpp
/// Circumcentric duals and diagonal Hodge stars (DEC paper §2–§5, design
/// notes "Circumcentric dual", "Hodge star").
///
/// Everything is intrinsic: it depends on the edge lengths only, through a
/// per-simplex frame (an upper-triangular R with RᵀR = Gram matrix of the
/// edge vectors from the first vertex). With positions, R comes from a QR
/// factorisation of the edge vectors (accurate on slivers and far from the
/// origin); with edge lengths only, from the Cholesky factor of the Gram
/// matrix of squared lengths, whose relative accuracy is about ε·aspect²
/// (docs/geometry.md). Surfaces in R^3, abstract complexes with a local
/// metric and embedded meshes share this one code path.
///
/// - |σ^k|: volume (|vertex| = 1). c(σ): circumcenter in σ's own affine
///   hull, as barycentric coordinates.
/// - |⋆σ^k|: the signed circumcentric dual volume, Σ over flags
///   σ^k ≺ σ^{k+1} ≺ … ≺ σ^n of Π_j h_j / (n−k)!, with h_j the signed
///   distance from c(σ^{j+1}) to the hull of σ^j in σ^{j+1} (positive on
///   the side of the opposite vertex): the elementary simplices
///   [c(σ^k), …, c(σ^n)] have mutually orthogonal edges. Dual cells of
///   boundary simplices are truncated at the boundary (only flags inside
///   the complex count). |⋆σ^n| = 1.
/// - ⋆_k = diag(|⋆σ^k| / |σ^k|), primal k-cochains → dual (n−k)-cochains;
///   the dual → primal star is (−1)^{k(n−k)} ⋆_k⁻¹.
/// - Negative dual volumes (non-well-centered, non-Delaunay meshes) are
///   kept, never made absolute: `star_report()` counts them.
/// - Weighted (orthogonal, power) duals: with `GeometryOptions::
///   vertex_weights` w (one per vertex, units of length²), c(σ) is σ's
///   *power centre*, the point x of its affine hull with equal power
///   |x − v_i|² − w_i to all its vertices (Mullen, Memari, de Goes,
///   Desbrun 2011, "HOT: Hodge-Optimized Triangulations", §3; de Goes,
///   Memari, Mullen, Desbrun 2014, "Weighted Triangulations for Geometry
///   Processing", §2–3; Glickenstein 2005). In the frame it solves
///   Rᵀx = ½ (|r_j|² − (w_j − w_0)), the circumcentre's system with a
///   shifted right-hand side: it exists and is unique for every
///   nondegenerate simplex (it may lie outside σ). The power centre of
///   σ^{j+1} projects orthogonally onto the hull of σ^j at σ^j's power
///   centre, so the flag formula above, unchanged, gives the orthogonal
///   dual volumes and diagonal stars. On a *regular* triangulation of the
///   weighted points (the projection of the lower convex hull of the
///   lifted points (v_i, |v_i|² − w_i)) the dual cells of interior
///   simplices are the faces of the power diagram: no interior entry is
///   negative, in any degree, where the circumcentric stars of the same
///   mesh may be (docs/inner-products.md, "Weighted (orthogonal) duals").
///   Weights that differ by a constant give the same duals; constant
///   weights give the circumcentric ones bit for bit.
///
/// Each quantity is computed on first request and cached;
/// `computed_quantities()` lists what was built. The geometry refers to its
/// complex, which must outlive it.

#include <dec/cochain.hpp>
#include <dec/complex.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dec {

/// Barycentric coordinates, one simplex a row.
using BarycentricMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct GeometryOptions {
  /// A star entry is zero when |⋆σ| ≤ zero_tolerance · S(σ), S the same
  /// flag sum as |⋆σ| with every signed height h = λ_opp · a (a the
  /// altitude of the opposite vertex) replaced by max(|h|, a): scale-free
  /// (unchanged by uniform scaling; by anisotropic stretches of a
  /// rectangular box's Kuhn tetrahedra), it says that the barycentric
  /// coordinates the dual cell is made of cancel or vanish to this
  /// relative precision (docs/geometry.md, "Stars and their zeros").
  double zero_tolerance = 1e-8;
  /// Power weights, one per vertex of the complex in its numbering
  /// (`simplices(0)`; `input_vertex()` maps to the mesh's rows), in units
  /// of length² (a weight is a squared radius: power |x − v|² − w).
  /// Empty (the default): circumcentric duals. Given: power centres and
  /// the weighted (orthogonal) dual, in every degree and for both
  /// constructors (the power centre needs only lengths and weights). Not
  /// to be confused with `weighted_hodge_star`'s material weights per top
  /// simplex. Any finite values are accepted; whether they make the
  /// triangulation regular is what `star_report` tells.
  /// @throws InputError (from the constructor) on a size other than #V or
  ///         a non-finite weight, naming the vertex.
  Eigen::VectorXd vertex_weights;
  /// Threads for the per-top-simplex and per-simplex loops of volumes and
  /// dual volumes: 0, the default, takes the hardware's threads for loops
  /// of at least ~50,000 items per thread (smaller ones run on the calling
  /// thread); a positive count splits every loop in that many ranges.
  /// Results are bit for bit those of one thread, for any count (each sum
  /// is added in the order of the top simplices, as one thread adds it).
  int threads = 0;
};

/// Findings about one diagonal star ⋆_k.
struct StarReport {
  int degree = 0;
  Index zero = 0;          ///< entries classified as zero
  Index negative = 0;      ///< entries below −tolerance (negative dual volumes)
  double min_ratio = 0;    ///< min and max of ⋆_k's entries not classified as zero
  double max_ratio = 0;
  Index argmin = -1;       ///< simplex with the smallest such entry (−1 if all are zero)
  Index argmax = -1;
  /// False when an entry not classified as zero leaves double's normal
  /// range in lengths (the star scales as length^(n−2k)): `hodge_star(k)`
  /// refuses, and min_ratio / max_ratio are those of `unit_hodge_star(k)`
  /// (the counts do not depend on the unit).
  bool in_range = true;
};

class Geometry {
 public:
  /// The metric of the complex's vertex positions.
  /// @throws InputError if the complex has no positions.
  explicit Geometry(const SimplicialComplex& complex, const GeometryOptions& options = {});
  /// An intrinsic metric: one length per edge, in `simplices(1)` order.
  /// @throws InputError on a non-positive or non-finite length (naming the edge).
  Geometry(const SimplicialComplex& complex, Eigen::VectorXd edge_lengths, const GeometryOptions& options = {});
  /// A geometry refers to its complex: one built on a temporary (e.g.
  /// `Geometry G(mesh.complex())`) would dangle, so it does not compile.
  Geometry(SimplicialComplex&&, const GeometryOptions& = {}) = delete;
  Geometry(SimplicialComplex&&, Eigen::VectorXd, const GeometryOptions& = {}) = delete;
  ~Geometry();
  Geometry(Geometry&&) noexcept;

  const SimplicialComplex& complex() const { return *complex_; }
  bool from_positions() const { return lengths_.size() == 0; }
  const GeometryOptions& options() const { return options_; }
  /// True when the duals are power duals (`options().vertex_weights` given).
  bool power_dual() const { return options_.vertex_weights.size() > 0; }

  /// |σ^k| for every k-simplex (#F_k); 1 for vertices.
  /// @throws InputError naming a simplex of zero volume (or a violated
  ///         triangle inequality, for edge lengths).
  const Eigen::VectorXd& volume(int k) const;
  /// Barycentric coordinates of each k-simplex's circumcenter (#F_k × (k+1));
  /// with vertex weights, of its power centre (the centre the dual uses).
  const BarycentricMatrix& circumcenter_barycentric(int k) const;
  /// Circumcenters (power centres, with weights) as points (#F_k × N);
  /// needs positions.
  Eigen::MatrixXd circumcenters(int k) const;
  /// Signed |⋆σ^k| (#F_k).
  const Eigen::VectorXd& dual_volume(int k) const;
  /// Signed support volume |V_σ| = |σ| |⋆σ| k!(n−k)!/n!; sums to |K| per degree.
  Eigen::VectorXd support_volume(int k) const;

  /// Diagonal of ⋆_k (#F_k).
  /// @throws InputError when an entry not classified as zero over- or
  ///         underflows double in lengths (naming ⋆k and the simplex).
  const Eigen::VectorXd& hodge_star(int k) const;
  /// ⋆_k in the unit of `unit_exponent()`: hodge_star(k) · 2^(−e(n−2k)),
  /// always finite (the same signs and zeros). Not cached.
  Eigen::VectorXd unit_hodge_star(int k) const;
  /// ⋆_k of a piecewise-constant material: the part of each dual cell
  /// ⋆σ inside top simplex t is scaled by w_t, i.e. Σ_t w_t |⋆σ ∩ t| / |σ|
  /// (the flags σ ≺ … ≺ t of the definition above, weighted by their top
  /// simplex). E.g. a conductivity κ in the stiffness d_0ᵀ ⋆_1^κ d_0, a
  /// permittivity ε in ⋆_1^ε. Not cached. All weights 1 give hodge_star(k).
  /// @param[in] top_weights  #T positive, finite weights, one per top simplex
  /// @throws InputError on a wrong size or a weight ≤ 0 or non-finite
  ///         (naming the top simplex).
  Eigen::VectorXd weighted_hodge_star(int k, const Eigen::VectorXd& top_weights) const;
  /// Zero / negative entries, extremes.
  StarReport star_report(int k) const;
  /// Entries of ⋆_k classified as zero (ids, ascending).
  Eigen::VectorXi zero_star_entries(int k) const;
  /// ⋆_k as a diagonal sparse matrix.
  SparseMatrix hodge_star_matrix(int k) const;
  /// ⋆_k⁻¹. @throws InputError when an entry is zero (naming how many and
  ///         the first simplex): use the weak forms or the Galerkin star.
  SparseMatrix inverse_hodge_star(int k) const;
  /// Dual → primal star on dual (n−k)-cochains: (−1)^{k(n−k)} ⋆_k⁻¹.
  SparseMatrix dual_hodge_star(int k) const;

  /// The dual exterior derivative on dual j-cochains: (−1)^k ∂_k, k = n − j
  /// (Hirani's sign; no boundary terms), #F_{k−1} × #F_k; the same as the
  /// free `dec::dual_coboundary(complex, j)`, which needs no geometry.
  SparseMatrix dual_coboundary(int j) const;
  /// Codifferential on primal k-cochains, 1 ≤ k ≤ n:
  /// δ = (−1)^{n(k+1)+1} ⋆̃ d̃ ⋆_k, built from the dual d and the dual star;
  /// it equals ⋆_{k−1}⁻¹ d_{k−1}ᵀ ⋆_k. Needs ⋆_{k−1} invertible.
  SparseMatrix codifferential(int k) const;
  /// Laplace–de Rham Δ_k = d δ + δ d on primal k-cochains (Δ_0 = δ_1 d_0 =
  /// −∇², positive semidefinite). Needs the stars it inverts invertible.
  SparseMatrix laplacian(int k) const;
  /// ⋆_k Δ_k = d_kᵀ ⋆_{k+1} d_k + ⋆_k d_{k−1} ⋆_{k−1}⁻¹ d_{k−1}ᵀ ⋆_k: symmetric,
  /// never inverts ⋆_k (k = 0: the cotan-type stiffness d_0ᵀ ⋆_1 d_0); for
  /// k ≥ 1 it still inverts ⋆_{k−1}, and refuses when that has zeros.
  SparseMatrix weak_laplacian(int k) const;

  /// Codifferential on dual j-cochains, 1 ≤ j ≤ n: δ̃ = (−1)^{n(j+1)+1} ⋆ d ⋆̃,
  /// dual j → primal (n−j) → primal (n−j+1) → dual (j−1). Needs ⋆_{n−j}
  /// invertible.
  SparseMatrix dual_codifferential(int j) const;
  /// Laplace–de Rham on dual j-cochains: Δ̃ = d̃ δ̃ + δ̃ d̃ (the dual d without
  /// boundary terms: on a complex with boundary this is the Laplacian of
  /// the truncated dual cells with no boundary condition added).
  SparseMatrix dual_laplacian(int j) const;
  /// Divergence of DEC Def. 9.1, div X = −δ X♭, as the operator taking the
  /// primal 1-cochain X♭ to a primal 0-cochain: −δ_1 = −⋆_0⁻¹ d_0ᵀ ⋆_1
  /// (n ≥ 1). The flat X ↦ X♭ itself is not provided.
  SparseMatrix divergence() const;

  /// Discrete L² product ⟨α, β⟩ = αᵀ ⋆_k β of primal k-cochains (not the
  /// DEC paper's §12 formula, which is off by C(n, k)).
  double inner_product(const Cochain& a, const Cochain& b) const;
  double norm(const Cochain& a) const;

  /// ⟨∇λ_i, ∇λ_j⟩ on top simplex t ((n+1) × (n+1)), λ its barycentric
  /// coordinates in the order of its sorted vertices (row t of
  /// `simplices(n)`): the Galerkin / Whitney forms' metric.
  /// @throws InputError for a bad t or a simplex of zero volume.
  Eigen::MatrixXd gradient_inner_products(Index t) const;

  /// Well-centered: every circumcenter (power centre, with weights)
  /// strictly inside its simplex.
  bool well_centered() const;
  /// Delaunay in the DEC sense: every dual edge length |⋆σ^{n−1}| ≥ 0,
  /// boundary faces included (their truncated duals can be negative on a
  /// Delaunay mesh); with vertex weights, the same test of the power dual
  /// (weighted Delaunay in that sense).
  bool delaunay() const;

  std::vector<std::string> computed_quantities() const;

  /// Everything is computed in the unit of length 2^e, e = ilogb of the
  /// largest extent of the positions (or of the longest edge length), an
  /// exact power of two: volumes, circumcentres and dual volumes of meshes
  /// from 1e-150 to 1e150 keep their usual relative accuracy. The values
  /// returned (volumes ~ length^k, dual volumes ~ length^(n−k), stars
  /// ~ length^(n−2k)) are scaled back exactly; one that leaves double's
  /// normal range (over- or underflows) is refused, naming the quantity
  /// and the simplex (an entry classified as zero is returned as 0).
  int unit_exponent() const { return unit_exponent_; }

 private:
  struct Cache;
  struct Shapes;    // a degree's volumes (in the unit) and circumcentres
  struct DualSums;  // some degrees' dual volumes and zero-test scales (in the unit)
  const Shapes& shapes(int k) const;
  // A degree's volumes in the unit: closed forms for well-shaped simplices
  // with positions, else the frames' (shapes(k)); no circumcentres.
  const Eigen::VectorXd& unit_volume(int k) const;
  // |⋆σ^k| in the unit, and its zero-test scale (a pass of its own: only
  // zero tests and entries out of range need it).
  const Eigen::VectorXd& dual_sum(int k) const;
  const Eigen::VectorXd& dual_scale(int k) const;
  const Eigen::VectorXd& dual_pass(int k, bool scale) const;  // either, by a pass if not yet computed
  // The degrees a pass for degree k computes, and the cache's store of them.
  std::vector<char> pass_degrees(int k, const std::vector<std::shared_ptr<const Eigen::VectorXd>>& slots) const;
  void store(DualSums& sums) const;
  // |⋆σ^j| for the degrees j marked in one pass over the top simplices
  // (with their zero-test scales if asked), each top simplex's flags
  // scaled by its weight when given.
  DualSums accumulate_dual_volumes(const std::vector<char>& degrees, bool with_scale,
                                   const Eigen::VectorXd* top_weights) const;
  // A quantity computed in the unit, back in lengths: scaled · 2^(e·power);
  // zero_scale(f), if given, is the zero test's scale of entry f.
  Eigen::VectorXd from_unit(const Eigen::VectorXd& scaled, int power, int k, const char* what,
                            const std::function<double(Index)>& zero_scale) const;
  const SimplicialComplex* complex_;
  Eigen::VectorXd lengths_;
  GeometryOptions options_;
  int unit_exponent_ = 0;
  std::unique_ptr<Cache> cache_;
};

/// Negative and zero entries of ⋆_k, classified as `star_report` does,
/// split between interior simplices and boundary ones
/// (`SimplicialComplex::on_boundary(k)`), whose dual cells are truncated at
/// the boundary. A Delaunay mesh's circumcentric stars and a regular
/// triangulation's power-dual stars have no negative interior entry.
struct StarSigns {
  Index negative_interior = 0, zero_interior = 0;
  Index negative_boundary = 0, zero_boundary = 0;
};
StarSigns star_signs(const Geometry& geometry, int k);

}  // namespace dec
