#pragma once
/// @file flows.hpp
/// Cochains under simplicial maps (DEC paper §13, discrete flows: the
/// simplicial case; docs/calculus.md).
///
/// A simplicial map f: K → L sends vertices to vertices so that every
/// simplex of K goes onto a simplex of L (possibly of lower dimension:
/// degenerate). Pull-back and push-forward are then combinatorial and
/// exact: (f*α)(σ) = α(f(σ)) with the orientation sign of f(σ)'s vertex
/// order against L's reference order, and 0 where f(σ) is degenerate;
/// f_* is its transpose on chains, so ⟨f*α, c⟩ = ⟨α, f_* c⟩, and
/// d ∘ f* = f* ∘ d holds exactly (integers stay integers).

#include <dec/complex.hpp>

#include <Eigen/Core>

namespace dec {

class SimplicialMap {
 public:
  /// @param[in] from, to  the complexes (referred to: they must outlive the map)
  /// @param[in] vertex    #V_from entries: the vertex of `to` each vertex goes to (complex numbering)
  /// @throws InputError for a wrong size, a vertex out of range, or a top
  ///         simplex of `from` whose image is no simplex of `to` (naming both).
  SimplicialMap(const SimplicialComplex& from, const SimplicialComplex& to, Eigen::VectorXi vertex);
  SimplicialMap(SimplicialComplex&&, const SimplicialComplex&, Eigen::VectorXi) = delete;
  SimplicialMap(const SimplicialComplex&, SimplicialComplex&&, Eigen::VectorXi) = delete;

  /// f as a matrix on k-cochains: #F_k(from) × #F_k(to), entries ±1 (one
  /// per non-degenerate k-simplex of `from`), so f*α = P α and f_* c = Pᵀ c.
  /// @throws InputError for k outside 0..min(dim from, dim to).
  SparseMatrix pull_back_matrix(int k) const;
  Eigen::VectorXd pull_back(int k, const Eigen::VectorXd& alpha) const;
  Eigen::VectorXd push_forward(int k, const Eigen::VectorXd& chain) const;

 private:
  const SimplicialComplex* from_;
  const SimplicialComplex* to_;
  Eigen::VectorXi vertex_;
};

}  // namespace dec
