#pragma once
/// @file sharp.hpp
/// ♯ of primal and dual 1-cochains: a vector per top simplex or per vertex
/// (DEC paper §7 and Hirani 2003 §5 define several ♯ operators; whitney.hpp
/// has the Whitney interpolant's, `whitney_sharp`). The primal one needs
/// no metric beyond the positions and tolerates edges whose values are
/// unknown.

#include <dec/complex.hpp>
#include <dec/flat.hpp>
#include <dec/geometry.hpp>

#include <Eigen/Core>

#include <vector>

namespace dec {

/// Per top simplex t, the constant vector X_t (ambient coordinates,
/// #T × N) whose line integrals X_t · (x_b − x_a) best fit, in least
/// squares, the values α_e of t's edges e = [a, b] (a < b, the reference
/// orientation) that are known. Exact for constant fields: if α is the de
/// Rham image of a constant X on a flat n-simplex in R^n, X_t = X (for
/// n < N the minimum-norm fit, X's tangential part). With every edge
/// known on a flat simplex it is the same vector as whitney_sharp.
/// @param[in] complex    a complex with positions, n ≥ 1
/// @param[in] alpha      #edges values
/// @param[in] left_out   edge ids whose values are unknown (any order):
///                       fitted without; a top simplex with fewer than n
///                       known edges gets X_t = 0
/// @throws InputError without positions, for n = 0, a wrongly sized α,
///         or an edge id out of range.
Eigen::MatrixXd least_squares_sharp(const SimplicialComplex& complex, const Eigen::VectorXd& alpha,
                                    const Eigen::VectorXi& left_out = {});
/// The same for m 1-cochains at once (the columns of `alphas`, #edges × m),
/// each top simplex's fit factored once: one #T × N matrix per column.
std::vector<Eigen::MatrixXd> least_squares_sharp_columns(const SimplicialComplex& complex, const Eigen::MatrixXd& alphas,
                                                 const Eigen::VectorXi& left_out = {});

/// ♯ to a primal vector field (one vector per vertex, #V × N): each top
/// simplex's least-squares vector (above; Whitney's on a full simplex)
/// averaged over the simplices around the vertex with the shares of its
/// dual cell, w_t(v) = |⋆v ∩ t| / |⋆v| (DualShares::circumcentric: the
/// weights of DEC Definition 7.4, whose per-edge normals n̂ are not defined
/// beyond n = 2 — the simplex's vector is used instead) or |t| / Σ|t'|
/// (barycentric, convex on every mesh). Exact for constant fields on flat
/// meshes with either shares (each simplex is, and the shares sum to 1);
/// on a surface each simplex contributes its tangential part.
/// Where a vertex's dual cell has zero volume the barycentric shares are
/// used for it (as dual_shares).
/// @throws InputError as least_squares_sharp.
Eigen::MatrixXd vertex_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha,
                             DualShares shares = DualShares::barycentric);

/// ♯ of a dual 1-cochain (values on the dual edges ⋆σ^{n−1}, Hirani 2003's
/// ♯ of dual 1-forms): a vector per top simplex (#T × N), the metric dual
/// of the constant 1-form a_t = ⋆_o q fitted to the dual edges through
/// t's circumcentre (star(σ) q(E_σ) ≈ α̂(⋆σ), least squares; top simplices
/// joined by zero dual edges share their circumcentre and one fit — the
/// Kuhn tetrahedra of a cube). Exact for constant fields on flat meshes:
/// dual_sharp(dual_flat_of_dual_field(X)) = X; on a surface, the fit in
/// each simplex's plane.
/// @throws InputError without positions, for a non-orientable complex, a
///         wrongly sized α̂, or dual edges that do not determine a vector
///         near some top simplex (naming it).
Eigen::MatrixXd dual_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha);

/// The same to the vertices: each top simplex's vector averaged with the
/// shares of the vertices' dual cells (as vertex_sharp).
/// @throws as dual_sharp.
Eigen::MatrixXd dual_vertex_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha,
                                  DualShares shares = DualShares::barycentric);

}  // namespace dec
