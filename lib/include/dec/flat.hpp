#pragma once
/// @file flat.hpp
/// ♭ of discrete vector fields: primal 1-cochains (DEC paper §7;
/// docs/calculus.md). Both flats are exact for constant fields on flat
/// meshes: ⟨X♭, e⟩ = X · e⃗ (e⃗ = x_b − x_a for the edge [a, b], a < b),
/// the de Rham map of the constant 1-form X·dx.

#include <dec/complex.hpp>
#include <dec/geometry.hpp>

#include <Eigen/Core>

#include <vector>

namespace dec {

/// How the dual flat weights the top simplices around an edge.
enum class DualShares {
  /// |⋆e ∩ t| / |⋆e| of the circumcentric (or power) dual: DEC Definition
  /// 7.3. Only on well-centred or Delaunay meshes: where the dual cell
  /// is small and signed the weights leave [0, 1] and grow without bound
  /// (docs/calculus.md: 9,874 on a jittered grid, and the error grows
  /// with refinement).
  circumcentric,
  /// The same for the barycentric dual, |t| / Σ_{t' ≻ e} |t'|: convex on
  /// every mesh.
  barycentric,
};

/// w_t(σ): the share of each top simplex t in each of its k-faces σ, in
/// the order of `top_simplex_faces(k)` (#T × C(n+1, k+1)); for every σ the
/// shares of the top simplices around it sum to 1. Circumcentric:
/// |⋆σ ∩ t| / |⋆σ| (dual_pieces over their sum around σ, which is
/// dual_volume to round-off; signed, and 0/0 where
/// ⋆σ has zero volume — Geometry::zero_star_entries(k) — where the
/// barycentric shares are used); barycentric: |t| / Σ_{t' ≻ σ} |t'|. The
/// weights of the dual flat (k = 1) and of the contraction (contraction.hpp).
/// @throws InputError for k outside 0..n.
Eigen::MatrixXd dual_shares(const Geometry& geometry, int k, DualShares shares);

/// The flat of a dual vector field (one vector per top simplex, #T × N,
/// ambient coordinates), DEC Definition 7.3 (DPP♭):
///   ⟨X♭, e⟩ = Σ_{t ≻ e} w_t(e) X_t · e⃗,   Σ_t w_t(e) = 1,
/// weighting each top simplex around the edge by its share of the edge's
/// dual cell (DualShares). Circumcentric: where the dual cell has zero
/// volume (Geometry::zero_star_entries(1): the diagonals of a regular
/// cube split, a cocircular pair) the shares are 0/0 and the barycentric
/// ones are used for that edge.
/// @return #edges values
/// @throws InputError without positions (e⃗ needs them), for n = 0, or a
///         field of the wrong shape.
Eigen::VectorXd flat_of_dual_field(const Geometry& geometry, const Eigen::MatrixXd& field,
                                   DualShares shares = DualShares::circumcentric);

/// The flat of a primal vector field (one vector per vertex, #V × N, in
/// the complex's vertex order): the trapezoid rule along each edge,
///   ⟨X♭, [a, b]⟩ = ½ (X_a + X_b) · e⃗,
/// second-order accurate for smooth fields (Hirani 2003's primal–primal ♭).
/// @throws InputError as flat_of_dual_field.
Eigen::VectorXd flat_of_primal_field(const SimplicialComplex& complex, const Eigen::MatrixXd& field);

/// ♭ to a dual 1-cochain (Hirani 2003, §5.6's dual–dual ♭, DDD♭): one
/// value per dual edge ⋆σ^{n−1}, the line integral of the field along it,
///   ⟨X♭, ⋆σ⟩ = Σ_{t ≻ σ} X_t · (c(t) − c(σ)) (signed pieces, oriented so
///   that (σ, ⋆σ) is positive in the complex's orientation),
/// in the order of `simplices(n−1)`. Exact for constant fields on flat
/// meshes: it equals ⋆_{n−1} R(⋆⁻¹ X·dx). On a surface each simplex
/// contributes its field's tangential part. The complex must be orientable
/// (a dual 1-form is twisted, a vector field is not).
/// @throws InputError without positions, for n = 0, a non-orientable
///         complex, or a field of the wrong shape.
Eigen::VectorXd dual_flat_of_dual_field(const Geometry& geometry, const Eigen::MatrixXd& field);

/// The same for a primal field (one vector per vertex), each top simplex
/// taking the mean of its vertices' vectors (the linear interpolant at its
/// barycentre): exact for constant fields, first order otherwise.
/// @throws InputError as dual_flat_of_dual_field.
Eigen::VectorXd dual_flat_of_primal_field(const Geometry& geometry, const Eigen::MatrixXd& field);

/// |⋆σ ∩ t|: the piece inside each top simplex t of the dual cell of each
/// of its k-faces, in the order of `top_simplex_faces(k)` (#T × C(n+1,
/// k+1)), signed as Geometry::dual_volume (whose entries are their sums
/// over the top simplices). From the circumcentres alone: the piece in a
/// face ρ ⊇ σ is the cone from c(ρ) over the pieces in its facets ρ∖u ⊇ σ,
/// of height λ_u(c(ρ)) · m|ρ|/|ρ∖u| (m = dim ρ).
/// @throws InputError for k outside 0..n.
Eigen::MatrixXd dual_pieces(const Geometry& geometry, int k);
/// The same for the listed top simplices only (one row each, in the
/// list's order; an empty list means all).
/// @throws InputError as above, or for a top simplex out of range.
Eigen::MatrixXd dual_pieces(const Geometry& geometry, int k, const std::vector<Index>& top_simplices);

}  // namespace dec
