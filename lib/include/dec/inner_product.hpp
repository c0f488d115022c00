#pragma once
/// @file inner_product.hpp
/// The inner product a job computes with, chosen once per mesh so that it
/// is positive definite on every mesh users bring (docs/inner-products.md).
///
/// On k-cochains the library offers two inner products ⟨α, β⟩ = αᵀ W_k β:
/// - the diagonal circumcentric Hodge star W_k = ⋆_k (DEC paper §4–§5),
///   an inner product only where every entry is positive — it is not on
///   obtuse, non-Delaunay meshes, which is most of what users bring;
/// - the Whitney (Galerkin) mass matrix W_k = M_k, always symmetric
///   positive definite, sparse but not diagonal.
/// On a triangle surface there is a third way: compute on the surface's
/// intrinsic Delaunay triangulation (intrinsic.hpp), the same surface
/// triangulated so that its interior cotan weights are nonnegative and its
/// interior vertices' dual areas positive, and keep the diagonal stars.
///
/// A job says which degrees it needs and how: a *definite* degree is used
/// as a mass (inverted, or the metric of an eigenproblem), so W_k must be
/// positive definite; a *semidefinite* degree only enters a stiffness
/// d_{k−1}ᵀ W_k d_{k−1}, for which W_k ≥ 0 will do (a zero cotan weight on
/// the diagonal of a cocircular quad is harmless there).
///
/// `InnerProduct::automatic` decides per mesh, in this order:
/// 1. the diagonal stars of the input, when they meet every requirement;
/// 2. on a triangle surface, the intrinsic Delaunay triangulation, with the
///    diagonal star in each degree where it meets its requirement there and
///    the Whitney mass where it does not (cocircular zeros in a definite
///    degree, refused flips);
/// 3. otherwise, per degree, the diagonal star where it meets its
///    requirement and the Whitney mass where not.
/// The choice made is reported (`Discretization::summary()`), never hidden.

#include <dec/complex.hpp>
#include <dec/geometry.hpp>
#include <dec/intrinsic.hpp>

#include <memory>
#include <string>
#include <vector>

namespace dec {

enum class InnerProduct {
  automatic,  ///< the first of diagonal, intrinsic, galerkin that is positive (file comment)
  diagonal,   ///< the circumcentric diagonal star ⋆_k of the input
  intrinsic,  ///< the diagonal star of the intrinsic Delaunay triangulation (surfaces only)
  galerkin,   ///< the Whitney mass matrix M_k of the input
};

/// "automatic", "diagonal", "intrinsic", "galerkin".
const char* to_string(InnerProduct kind);
/// The inverse of to_string. @throws InputError listing the names.
InnerProduct inner_product_from_name(const std::string& name);

/// W_k of one kind on `geometry`'s own complex: the one function every job
/// builds its inner product with (docs/inner-products.md).
/// @param[in] geometry  the metric of the complex the cochains live on
/// @param[in] k         degree, 0..n
/// @param[in] kind      diagonal: ⋆_k (DEC paper §5, the circumcentric —
///                      or, with vertex weights, power — dual volume over
///                      the primal one) as a diagonal matrix; galerkin: the
///                      Whitney mass matrix M_k (whitney.hpp); automatic:
///                      diagonal when ⋆_k has no zero or negative entry
///                      (nonpositive_star_entries), else galerkin. Not
///                      intrinsic: that is another complex (Discretization).
/// @param[in] weights   empty, or a material weight per top simplex
///                      (#top simplices, > 0): ⋆_k^w (Geometry::weighted_hodge_star)
///                      or the weighted Whitney mass
/// @return #k-simplices × #k-simplices, symmetric
/// @throws InputError for InnerProduct::intrinsic, k outside 0..n, or
///         wrongly sized weights.
SparseMatrix mass_matrix(const Geometry& geometry, int k, InnerProduct kind, const Eigen::VectorXd& weights = {});
/// The kind `mass_matrix(geometry, k, kind)` builds: `kind` itself, or for
/// automatic the diagonal or galerkin it picks. @throws as mass_matrix.
InnerProduct resolved_kind(const Geometry& geometry, int k, InnerProduct kind);

/// A complex with its metric and, per degree, the inner product to use: the
/// input itself, or its intrinsic Delaunay triangulation.
class Discretization {
 public:
  /// @param[in] input         the mesh's complex (copied: the discretization does not refer to it)
  /// @param[in] kind          the inner product asked for
  /// @param[in] definite      degrees whose W_k must be positive definite
  /// @param[in] semidefinite  degrees whose W_k need only be ≥ 0 (stiffness only)
  /// @throws InputError for InnerProduct::intrinsic on a complex that is not a
  ///         triangle surface with positions, and whatever Geometry throws
  ///         (a zero-area simplex, naming it).
  Discretization(const SimplicialComplex& input, InnerProduct kind, std::vector<int> definite,
                 std::vector<int> semidefinite = {});
  Discretization(Discretization&&) noexcept;
  ~Discretization();
  Discretization(const Discretization&) = delete;
  Discretization& operator=(const Discretization&) = delete;

  /// The complex to compute on: the input's, or the intrinsic triangulation
  /// (the input's vertices first, in their numbering and positions, then
  /// the boundary split vertices; other edges).
  const SimplicialComplex& complex() const;
  const Geometry& geometry() const;
  /// The intrinsic triangulation in use, or null.
  const IntrinsicTriangulation* intrinsic() const { return intrinsic_.get(); }
  /// The kind asked for.
  InnerProduct requested() const { return requested_; }
  /// Whether degree k uses the Whitney mass (else the diagonal star of
  /// `geometry()`). Degrees the job did not list use the diagonal star.
  bool galerkin(int k) const;
  /// W_k: ⋆_k as a diagonal matrix, or M_k (dec::mass_matrix with the kind
  /// chosen for degree k), optionally with a material weight per top
  /// simplex of `complex()`.
  SparseMatrix mass_matrix(int k, const Eigen::VectorXd& weights = {}) const;
  /// An input k-cochain on `complex()` (identity unless intrinsic; then
  /// IntrinsicTriangulation::transfer).
  Eigen::VectorXd transfer(int k, const Eigen::VectorXd& input_cochain) const;
  /// A k-cochain of `complex()` on the input (identity unless intrinsic;
  /// then IntrinsicTriangulation::to_input): for writing results on the
  /// user's mesh.
  Eigen::VectorXd to_input(int k, const Eigen::VectorXd& cochain) const;
  /// One line, e.g. "intrinsic Delaunay triangulation (812 flips, 0 refused,
  /// 5 boundary splits): W0 = diagonal star ⋆0, W1 = diagonal star ⋆1; the
  /// input's diagonal stars fail in 1 entry of ⋆0, 269 of ⋆1".
  std::string summary() const;
  /// "diagonal", "intrinsic", "galerkin" or e.g. "intrinsic+galerkin(1)":
  /// the short name of what is used.
  std::string name() const;
  /// Entries of the input's diagonal star ⋆_k that fail degree k's
  /// requirement (the reason for the choice); −1 where not looked at.
  Index input_failures(int k) const;

 private:
  // On the heap: the geometry refers to it, and a move keeps its address.
  std::unique_ptr<const SimplicialComplex> input_;
  std::unique_ptr<Geometry> input_geometry_;
  std::unique_ptr<IntrinsicTriangulation> intrinsic_;
  InnerProduct requested_;
  std::vector<int> degrees_;            // definite, then semidefinite
  std::vector<char> definite_;          // per degree 0..n
  std::vector<char> galerkin_;          // per degree 0..n
  std::vector<Index> input_failures_;   // per degree 0..n, −1 where not looked at
};

/// Entries of the diagonal star ⋆_k that are zero (Geometry::zero_star_entries)
/// or negative — or, with `zero_allowed`, negative only — with the first such
/// simplex.
struct NonPositiveEntries {
  Index count = 0;
  Index example = -1;
};
NonPositiveEntries nonpositive_star_entries(const Geometry& geometry, int k, bool zero_allowed = false);

}  // namespace dec
