#pragma once
/// @file de_rham.hpp
/// The de Rham map: the cochain of a smooth k-form, R(ω)(σ) = ∫_σ ω
/// (DEC paper §3, "discrete forms"; DPL §1).
///
/// A k-form on R^N is given by its C(N, k) components ω_I in the basis
/// dx^I = dx^{i1} ∧ … ∧ dx^{ik}, i1 < … < ik, multi-indices I in
/// lexicographic order (for N = 3, k = 1: dx, dy, dz; k = 2: dx∧dy,
/// dx∧dz, dy∧dz — note dx∧dz, not dz∧dx). Each k-simplex is integrated in
/// its reference orientation (sorted vertex order, docs/conventions.md):
///   ∫_σ ω = ∫_{T_k} Σ_I ω_I(x(ξ)) det J_I dξ,  J = [v1 − v0 | … | vk − v0],
/// J_I the k×k minor of rows I, T_k the unit reference simplex. The
/// quadrature is the Grundmann–Möller rule of index s on T_k (A.
/// Grundmann, H. M. Möller, SIAM J. Numer. Anal. 15 (1978) 282–290),
/// exact for polynomial components of degree ≤ 2s + 1 on flat simplices.

#include <dec/cochain.hpp>

#include <functional>

namespace dec {

/// A k-form field: writes the C(N, k) components at x (N coordinates).
using FormField = std::function<void(const double* x, double* components)>;

/// C(N, k): number of components of a k-form on R^N.
int form_components(int ambient_dimension, int degree);

/// R(ω): the primal k-cochain of ∫_σ ω over every k-simplex σ, with a
/// quadrature exact for polynomial components of degree ≤ `exact_degree`
/// (k = 0: point values, no quadrature).
/// @throws InputError if the complex has no positions, or k is outside
///         0..min(n, N).
Cochain de_rham(const SimplicialComplex& complex, int degree, const FormField& form, int exact_degree = 4);

/// Convenience: the form as a function returning its components.
Cochain de_rham(const SimplicialComplex& complex, int degree,
                const std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>& form, int exact_degree = 4);

/// The Grundmann–Möller rule exact to `exact_degree` on the reference
/// k-simplex: barycentric points (#Q × (k+1)) and weights (#Q, summing to
/// 1/k!, the volume of T_k; some weights are negative for higher degrees).
struct SimplexQuadrature {
  Eigen::MatrixXd barycentric;
  Eigen::VectorXd weights;
};
SimplexQuadrature grundmann_moller(int dimension, int exact_degree);

}  // namespace dec
