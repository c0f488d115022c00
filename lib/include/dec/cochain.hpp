#pragma once
/// @file cochain.hpp
/// Chains and cochains that know their degree and whether they live on
/// the primal complex or on its dual.
///
/// A primal k-(co)chain has one coefficient per k-simplex; a dual
/// k-(co)chain one per dual k-cell, i.e. per primal (n−k)-simplex, in
/// that simplex's numbering. ⟨α, c⟩ = Σ α_i c_i pairs a k-cochain with a
/// k-chain of the same side (DEC paper §3; Poincaré paper §2).

#include <dec/complex.hpp>
#include <dec/types.hpp>

namespace dec {

enum class Side { primal, dual };

const char* to_string(Side side);

/// Number of coefficients of a degree-k (co)chain on `side` of `complex`.
Index cell_count(const SimplicialComplex& complex, int degree, Side side);

namespace detail {
template <class Tag>
class Graded {
 public:
  /// @throws InputError if the degree is outside 0..n or `values` has the
  ///         wrong length for (complex, degree, side).
  Graded(const SimplicialComplex& complex, int degree, Eigen::VectorXd values,
         Side side = Side::primal);
  /// All zeros.
  Graded(const SimplicialComplex& complex, int degree, Side side = Side::primal);

  int degree() const { return degree_; }
  Side side() const { return side_; }
  Index size() const { return static_cast<Index>(values_.size()); }
  const Eigen::VectorXd& values() const { return values_; }
  Eigen::VectorXd& values() { return values_; }
  double operator[](Index i) const { return values_[i]; }
  double& operator[](Index i) { return values_[i]; }

 private:
  int degree_;
  Side side_;
  Eigen::VectorXd values_;
};
struct ChainTag {};
struct CochainTag {};
}  // namespace detail

/// Formal sum of k-simplices (or dual k-cells) with real coefficients.
using Chain = detail::Graded<detail::ChainTag>;
/// Discrete k-form: a real value per k-simplex (or dual k-cell).
using Cochain = detail::Graded<detail::CochainTag>;

/// ⟨α, c⟩. @throws InputError unless degree, side and size agree.
double pairing(const Cochain& alpha, const Chain& c);

/// Exterior derivative. Primal k-cochain → primal (k+1)-cochain: d_k α,
/// 0 ≤ k < n. Dual j-cochain → dual (j+1)-cochain: d̃ = (−1)^k ∂_k with
/// k = n − j, 0 ≤ j < n (Hirani's convention, docs/conventions.md), with no
/// boundary terms: dual cells of boundary simplices are not closed off.
/// @throws InputError on a degree with no derivative, or a size mismatch.
Cochain exterior_derivative(const SimplicialComplex& complex, const Cochain& alpha);

/// The dual exterior derivative as a matrix, on dual j-cochains (0 ≤ j < n):
/// d̃ = (−1)^k ∂_k with k = n − j, #F_{k−1} × #F_k. Purely combinatorial.
/// @throws InputError for j outside 0..n−1.
SparseMatrix dual_coboundary(const SimplicialComplex& complex, int j);

/// Boundary of a primal k-chain, 1 ≤ k ≤ n: ∂_k c.
/// @throws InputError for dual chains, k = 0, or a size mismatch.
Chain boundary(const SimplicialComplex& complex, const Chain& c);

}  // namespace dec
