#pragma once
/// @file wedge.hpp
/// Products of cochains (DEC paper, Desbrun–Hirani–Leok–Marsden, §8 and
/// §12; docs/calculus.md): primal–primal, dual–dual and primal–dual.
///
/// Cochains are in the complex's reference orientation: the value of a
/// k-simplex is its integral over [v_0, …, v_k] with ascending vertex ids
/// (`simplices(k)`); a permuted tuple carries the permutation's sign.
///
/// - `cup_product`: the simplicial cup product (Hatcher, p. 206),
///   ⟨α ⌣ β, [v_0 … v_{k+l}]⟩ = ⟨α, [v_0 … v_k]⟩ ⟨β, [v_k … v_{k+l}]⟩ in
///   the reference order. Metric-free, the Leibniz rule holds exactly
///   (integers stay integers), but it depends on the vertex order and is
///   graded-commutative only up to a coboundary.
/// - `wedge_product`: the primal–primal wedge of Definition 8.1,
///       ⟨α ∧ β, σ⟩ = 1/(k+l)! Σ_{τ ∈ S_{k+l+1}} sign(τ) w_σ(v_{τ(k)})
///                    ⟨α, [v_{τ(0)} … v_{τ(k)}]⟩ ⟨β, [v_{τ(k)} … v_{τ(k+l)}]⟩,
///   the cup product averaged over every vertex order, each order weighted
///   by the share w_σ(v) = |σ ∩ ⋆v| / |σ| of σ in the dual cell of the
///   vertex the two faces share. Graded anticommutative
///   (α ∧ β = (−1)^{kl} β ∧ α, Lemma 8.1) and independent of the vertex
///   numbering; exact on constant forms of a flat simplex (the weights of
///   a simplex sum to 1). With the `barycentric` weights w = 1/(p+1) it
///   needs no metric.
///
/// The circumcentric share follows from the circumcentres alone: the part
/// of σ nearer to v is the cone from c(σ) over the parts of the facets
/// τ ∋ v nearer to v, whose height over τ is λ_u(c(σ)) times u's height
/// (u the vertex opposite τ, λ the barycentric coordinates), so
///     w_σ(v) = Σ_{u ∈ σ, u ≠ v} λ_u(c(σ)) w_{σ∖u}(v),   w_{v}(v) = 1,
/// signed where a circumcentre lies outside its simplex. The same
/// recursion with power centres (GeometryOptions::vertex_weights) gives
/// the weighted dual's shares.

#include <dec/complex.hpp>
#include <dec/geometry.hpp>

#include <Eigen/Core>

namespace dec {

/// The cup product α^k ⌣ β^l, a (k+l)-cochain (#F_{k+l}).
/// @throws InputError when k, l ≥ 0 and k + l ≤ n fail, or a cochain has
///         not one value per simplex of its degree.
Eigen::VectorXd cup_product(const SimplicialComplex& complex, int k, const Eigen::VectorXd& alpha, int l,
                            const Eigen::VectorXd& beta);

/// The primal–primal wedge α^k ∧ β^l of Definition 8.1 (file comment) with
/// the circumcentric shares of `geometry` (positions or edge lengths,
/// power duals included).
/// @throws as cup_product.
Eigen::VectorXd wedge_product(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                              const Eigen::VectorXd& beta);
/// The same with barycentric weights: no geometry needed.
Eigen::VectorXd wedge_product(const SimplicialComplex& complex, int k, const Eigen::VectorXd& alpha, int l,
                              const Eigen::VectorXd& beta);

/// The primal–dual wedge of complementary degrees (DEC Definition 12.1): a
/// primal k-cochain α and a dual (n−k)-cochain β̂ give one value per
/// support volume V_σ (the convex hull of σ and ⋆σ, one per k-simplex):
///     ⟨α ∧ β̂, V_σ⟩ = α(σ) β̂(⋆σ).
/// The paper's factor |V_σ| / (|σ||⋆σ|) (printed as 1/n; k!(n−k)!/n! in
/// general) is left out: with it the total Σ_σ would be C(n, k) times too
/// small (the known misprint of Definitions 12.1–12.3); without it Σ_σ
/// ⟨α ∧ β̂, V_σ⟩ approximates ∫ α ∧ β, and for β̂ = ⋆α it is αᵀ⋆α, the L²
/// product of Geometry::inner_product. #F_k values, in the primal k-simplex
/// order (the dual (n−k)-cochain's own numbering).
/// @throws InputError for k outside 0..n or wrongly sized cochains.
Eigen::VectorXd primal_dual_wedge(const SimplicialComplex& complex, int k, const Eigen::VectorXd& alpha,
                                  const Eigen::VectorXd& beta_dual);

/// The dual–dual wedge α̂^k ∧ β̂^l: dual k- and l-cochains (values on the
/// dual cells ⋆ρ of the (n−k)- and (n−l)-simplices) give a dual
/// (k+l)-cochain (#F_{n−k−l} values). Definition 8.2 of the DEC paper
/// multiplies the values of whole dual cells around each top simplex with
/// no metric weights; measured, that is not consistent (docs/calculus.md),
/// so this is its geometric form: each dual cochain read as a constant
/// form a_t on each top simplex (fitted from the dual cells through its
/// circumcentre, exact for the image ⋆R(q) of a constant form), the
/// product a_t ∧ b_t integrated over the pieces ⋆ρ ∩ t of the target
/// cells. A degree-0 factor (a function on the top simplices) is instead
/// averaged onto each target cell with the circumcentric shares
/// |⋆ρ ∩ t| / |⋆ρ| and multiplies the other cochain's own value. Exact for
/// constant forms on flat meshes (Kuhn grids included: top simplices that
/// share a circumcentre share one fitted form); graded anticommutative bit
/// for bit; first-order accurate on smooth forms. Twisted forms multiply
/// to an untwisted one, so the complex must be orientable (its consistent
/// orientation, SimplicialComplex::orientation(), is used).
/// @throws InputError for degrees with k + l > n, wrong sizes, a
///         non-orientable complex, an intrinsic geometry, or dual cells
///         that do not determine a form near some top simplex (naming it).
Eigen::VectorXd dual_dual_wedge(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                                const Eigen::VectorXd& beta);

/// The primal–dual wedge α^k ∧ β̂^l as a dual (k+l)-cochain, for any
/// k + l ≤ n: α read as Whitney's constant part on each top simplex (the
/// least-squares fit to its k-faces), β̂ as in dual_dual_wedge, the
/// product integrated over the target dual cells; a primal 0-form is
/// averaged over each top simplex's vertices and then onto each target
/// cell with the circumcentric shares. Exact for constant forms on flat
/// meshes; β̂ ∧ α = (−1)^{kl} α ∧ β̂. Where k + l = n this is a dual
/// n-cochain (per vertex), not Definition 12.1's per-support-volume values
/// (the overload above).
/// @throws as dual_dual_wedge.
Eigen::VectorXd primal_dual_wedge(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                                  const Eigen::VectorXd& beta);

/// w_σ(v) for every p-simplex σ and each of its vertices in ascending
/// order: #F_p × (p+1), each row summing to 1 (to round-off; entries may
/// be negative where circumcentres lie outside), from
/// Geometry::circumcenter_barycentric of degrees 1..p (file comment).
/// @throws InputError for p outside 0..n.
Eigen::MatrixXd vertex_shares(const Geometry& geometry, int p);

}  // namespace dec
