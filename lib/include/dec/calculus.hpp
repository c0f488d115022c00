#pragma once
/// @file calculus.hpp
/// The operators on `Cochain`s and vector fields that read like the
/// mathematics (docs/calculus.md): `d(K, a)`, `star(G, a)`, `wedge(G, a,
/// b)`, `cup(K, a, b)`, `flat(G, X)`, `sharp(K, a)`. Each checks degree
/// and side and says what was wrong; the sizes are checked against the
/// complex given.

#include <dec/cochain.hpp>
#include <dec/contraction.hpp>
#include <dec/flat.hpp>
#include <dec/geometry.hpp>
#include <dec/vector_field.hpp>

#include <Eigen/Core>

namespace dec {

/// d: the exterior derivative of a primal or dual cochain (exterior_derivative).
Cochain d(const SimplicialComplex& complex, const Cochain& a);
/// ⋆: a primal k-cochain to the dual (n−k)-cochain ⋆_k a, and a dual
/// (n−k)-cochain back to the primal k-cochain (−1)^{k(n−k)} ⋆_k⁻¹ a, so
/// that star(star(a)) = (−1)^{k(n−k)} a (DEC §4).
/// @throws InputError for a zero entry of ⋆_k on the way back (naming it).
Cochain star(const Geometry& geometry, const Cochain& a);
/// a ∧ b (wedge.hpp): primal ∧ primal by DEC Definition 8.1
/// (circumcentric), a primal cochain; dual ∧ dual by dual_dual_wedge and
/// primal ∧ dual by primal_dual_wedge (dual ∧ primal = (−1)^{kl} primal ∧
/// dual), dual cochains.
/// @throws InputError for k + l > n, or as those functions.
Cochain wedge(const Geometry& geometry, const Cochain& a, const Cochain& b);
/// The cup product of two primal cochains (wedge.hpp).
Cochain cup(const SimplicialComplex& complex, const Cochain& a, const Cochain& b);
/// ♭: a primal field by the trapezoid rule, a dual field by Definition 7.3
/// with `shares` (flat.hpp).
Cochain flat(const Geometry& geometry, const VectorField& field, DualShares shares = DualShares::circumcentric);
/// ♭ to the side asked for: primal as above; dual, a dual 1-cochain by
/// dual_flat_of_dual_field / dual_flat_of_primal_field (flat.hpp).
Cochain flat(const Geometry& geometry, const VectorField& field, Side side,
             DualShares shares = DualShares::circumcentric);
/// ♯ of a primal 1-cochain: a dual field, the least-squares vector of each
/// top simplex (sharp.hpp).
/// @throws InputError for any other degree or side.
VectorField sharp(const SimplicialComplex& complex, const Cochain& a);
/// ♯ to the side asked for, of a primal or dual 1-cochain: a dual field by
/// least_squares_sharp / dual_sharp, a primal one by vertex_sharp /
/// dual_vertex_sharp with `shares` (sharp.hpp).
/// @throws InputError for any other degree of `a`.
VectorField sharp(const Geometry& geometry, const Cochain& a, Side side, DualShares shares = DualShares::barycentric);

/// i_X a (DEC §10, contraction.hpp): a primal p-cochain by the extrusion
/// or algebraic rule of `options`; a dual q-cochain by Lemma 10.2,
/// (−1)^{q(n−q)} ⋆(⋆a ∧ X♭), with the wedge and the dual flat weighted by
/// `options.shares` (the primal field's flat is the trapezoid rule).
/// @throws InputError for a 0-cochain (nothing to contract), a cochain
///         or field not of this complex.
Cochain contract(const Geometry& geometry, const VectorField& field, const Cochain& a,
                 const ContractionOptions& options = {});
/// L_X a: primal by `options.rule` (contraction.hpp), dual by Cartan's
/// formula i_X d̃a + d̃ i_X a with the dual contraction above.
Cochain lie(const Geometry& geometry, const VectorField& field, const Cochain& a, const LieOptions& options = {});

}  // namespace dec
