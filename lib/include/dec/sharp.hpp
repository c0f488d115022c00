#pragma once
/// @file sharp.hpp
/// ♯ of primal 1-cochains: a vector per top simplex (DEC paper §7 defines
/// several ♯ operators; whitney.hpp has the Whitney interpolant's,
/// `whitney_sharp`). This one needs no metric beyond the positions and
/// tolerates edges whose values are unknown.

#include <dec/complex.hpp>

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

}  // namespace dec
