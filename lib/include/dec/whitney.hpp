#pragma once
/// @file whitney.hpp
/// The Galerkin (Whitney-form mass matrix) Hodge star: an always
/// symmetric positive-definite alternative to the diagonal circumcentric
/// star ⋆_k of geometry.hpp, for meshes whose circumcentric duals have
/// bad (zero or negative) signs (docs/geometry.md, "Galerkin star").
///
/// Whitney forms (H. Whitney, *Geometric Integration Theory*, Princeton
/// University Press 1957; A. Bossavit, *Whitney forms: a class of finite elements
/// for three-dimensional computations in electromagnetism*, IEE Proc. A 135
/// (1988) 493–500). For a k-simplex σ = [σ_0 … σ_k] in its reference
/// (sorted) orientation,
///
///   W_σ = k! Σ_{i=0}^{k} (−1)^i λ_{σ_i} dλ_{σ_0} ∧ … ∧ (dλ_{σ_i} omitted) ∧ … ∧ dλ_{σ_k},
///
/// λ_v the barycentric coordinate (P1 hat function) of vertex v; W_σ is
/// supported on the star of σ. The factor k! normalises ∫_σ W_σ = 1, so
/// that the Whitney map W(c) = Σ_σ c_σ W_σ is a right inverse of the de
/// Rham map (R W = I), commutes with d (d W = W d_k) and reproduces
/// constant forms on flat simplices (W R ω = ω for constant ω).
///
/// The mass matrix (Arnold, Falk, Winther, *Finite element exterior
/// calculus, homological techniques, and applications*, Acta Numerica 15
/// (2006) 1–155: the Whitney forms are the basis of P_1^−Λ^k; Bossavit
/// 1988 for the edge elements, k = 1 in 3D) is
///
///   M_k[σ, τ] = ∫_K ⟨W_σ, W_τ⟩
///             = Σ_{T ⊇ σ ∪ τ} (k!)² Σ_{i,j} (−1)^{i+j} ∫_T λ_{σ_i} λ_{τ_j}
///                 · det[⟨∇λ_a, ∇λ_b⟩]_{a ∈ σ∖σ_i, b ∈ τ∖τ_j},
///
/// with ∫_T λ_a λ_b = |T| (1 + δ_ab) / ((n+1)(n+2)) (the case |α| = 2 of
/// ∫_T λ^α = |T| α! n! / (|α| + n)!) and the Gram determinant
/// ⟨dλ_{a_1} ∧ … ∧ dλ_{a_k}, dλ_{b_1} ∧ … ∧ dλ_{b_k}⟩ = det[⟨∇λ_{a_i}, ∇λ_{b_j}⟩]
/// (the metric on k-covectors induced by the one on covectors). It is
/// assembled top simplex by top simplex from intrinsic data only:
/// `Geometry::gradient_inner_products(t)` and `Geometry::volume(n)[t]`, so
/// it is the same for positions in any R^N (surfaces included) and for an
/// intrinsic metric given by edge lengths.
///
/// Special cases: M_0 is the P1 mass matrix; M_n = diag(1/|T|);
/// d_0ᵀ M_1 d_0 is the P1 (Galerkin) stiffness matrix Σ_T |T| ⟨∇λ_i, ∇λ_j⟩
/// exactly (up to round-off), since d W = W d.
///
/// Use M_k in place of ⋆_k in weak (variational) formulations, e.g. the
/// Hodge Laplacian d_kᵀ M_{k+1} d_k + M_k d_{k−1} M_{k−1}⁻¹ d_{k−1}ᵀ M_k
/// (with M_{k−1}⁻¹ applied by a sparse solve, never formed: the inverse of
/// a mass matrix is dense).

#include <dec/geometry.hpp>
#include <dec/types.hpp>

namespace dec {

/// M_k[σ, τ] = ∫_K ⟨W_σ, W_τ⟩ for the Whitney k-forms of the k-simplices
/// in their reference orientation: a symmetric positive-definite
/// #F_k × #F_k sparse matrix (exactly symmetric: each pair is computed
/// once), nonzero where σ and τ lie in a common top simplex. Any n ≥ 0,
/// 0 ≤ k ≤ n.
/// @throws InputError if k is outside 0..n, or (from Geometry::volume) a
///         top simplex has zero volume.
SparseMatrix whitney_mass_matrix(const Geometry& geometry, int k);
/// The same with a piecewise-constant material: M_k[σ, τ] = ∫_K w ⟨W_σ, W_τ⟩,
/// w = top_weights[t] on top simplex t (the Galerkin counterpart of
/// Geometry::weighted_hodge_star).
/// @throws InputError as above, and on a wrong size or a weight ≤ 0 or
///         non-finite (naming the top simplex).
SparseMatrix whitney_mass_matrix(const Geometry& geometry, int k, const Eigen::VectorXd& top_weights);

/// The element matrix of whitney_mass_matrix(G, k) on top simplex t:
/// ∫_t ⟨W_a, W_b⟩ for its C(n+1, k+1) k-faces, rows and columns in the
/// order of `complex.top_simplex_faces(k)`'s row t, so that the mass matrix
/// is the sum of these over the top simplices (what a per-partition
/// assembly adds, dec::petsc). Symmetric, positive definite.
/// @throws InputError for a degree outside 0..n or t out of range, or a
///         degenerate simplex (as whitney_mass_matrix).
Eigen::MatrixXd whitney_mass_element(const Geometry& geometry, int k, Index t);

/// The P1 (linear Lagrange) stiffness matrix Σ_T |T| ⟨∇λ_i, ∇λ_j⟩,
/// #V × #V, symmetric positive semidefinite, constants in its kernel; it
/// equals d_0ᵀ M_1 d_0. Needs n ≥ 1.
/// @throws InputError if the complex has dimension 0.
SparseMatrix p1_stiffness(const Geometry& geometry);

/// A vector per top simplex from a primal 1-cochain α: its Whitney
/// interpolant W(α) = Σ_e α_e W_e at the simplex's barycentre, in the
/// ambient coordinates of the positions (#T × N; tangent to the simplex).
/// There λ_i = 1/(n+1), so W_{ab} = (∇λ_b − ∇λ_a)/(n+1) for the edge a < b.
/// Exact for constant forms on flat simplices (W R ω = ω): the de Rham map
/// of a constant field X, α_e = X·(x_b − x_a), gives X's tangential part.
/// A ♯ for output and inspection (vector fields of demos; DEC §7 defines
/// others); not cached.
/// @throws InputError without positions, for n = 0, or when α has not one
///         value per edge.
Eigen::MatrixXd whitney_sharp(const SimplicialComplex& complex, const Eigen::VectorXd& alpha);

}  // namespace dec
