#pragma once
/// @file flows.hpp
/// Cochains under simplicial maps (DEC paper §13, discrete flows: the
/// simplicial case) and under piecewise-linear maps into a flat complex
/// (PiecewiseLinearMap, below; docs/calculus.md).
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

#include <memory>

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

/// A piecewise-linear map f: K → |L| (DEC paper §13, discrete flows, off
/// the vertices of L): the image of every vertex of `from` is a point of
/// the flat complex `to` (n = N = 2 or 3), and f is linear on each simplex.
/// Cochains of L are pulled back through L's Whitney interpolant W:
///     (f*α)(v) = (Wα)(f(v)),   (f*α)(σ) = ∫_{f(σ)} Wα   (k = 1 … min(dim K, n)),
/// f(σ) the flat image simplex with the orientation of σ's reference
/// (ascending) vertex order pushed forward, so that an image reversed
/// against L's ambient orientation counts negatively and a degenerate one
/// (zero k-volume) gives 0. Every integral is exact: the segment f(e) is
/// walked through L's simplices, each piece by the midpoint rule (W of a
/// 1-cochain is affine on a simplex); a triangle or tetrahedron image is
/// clipped against each top simplex of L it meets (found through the
/// bucket grid), as a convex polygon or polyhedron in σ's parameters, and
/// each piece integrated exactly (a Whitney top form is constant, a
/// Whitney 2-form in 3D affine: area and first moment). A piece lying in a
/// facet of L (a triangle of a 3D map in a face) is counted once, for the
/// simplex on a fixed generic side.
/// Hence f* d = d f* exactly (W d = d W, and Stokes on each image: Whitney
/// forms have continuous traces), to round-off; the identity map gives α
/// back; pulling back the de Rham map of an affine function or a constant
/// form is exact, and Σ f*ρ over an orientation-preserving bijection onto
/// |L| is Σ ρ. A semi-Lagrangian step is f* with f(x) = x − X Δt.
class PiecewiseLinearMap {
 public:
  /// @param[in] from    the complex mapped (its simplices; positions unused)
  /// @param[in] to      a flat complex with positions, n = N ∈ {2, 3}
  /// @param[in] images  #V_from × N: f at each vertex of `from`
  /// @throws InputError for a wrong shape, a non-flat or unpositioned `to`,
  ///         or an image outside |to| (naming the vertex and the point).
  PiecewiseLinearMap(const SimplicialComplex& from, const SimplicialComplex& to, Eigen::MatrixXd images);
  PiecewiseLinearMap(SimplicialComplex&&, const SimplicialComplex&, Eigen::MatrixXd) = delete;
  PiecewiseLinearMap(const SimplicialComplex&, SimplicialComplex&&, Eigen::MatrixXd) = delete;
  ~PiecewiseLinearMap();

  /// f*α for a k-cochain of `to`: a k-cochain of `from`. Cost per simplex:
  /// k = 0 a barycentric evaluation; k = 1 one step per target simplex the
  /// segment crosses; k ≥ 2 one clip per target top simplex listed in the
  /// buckets the image's bounding box meets (a cheap test rejects most).
  /// @throws InputError for k outside 0..min(dim from, dim to), a wrong
  ///         size, or a simplex whose image leaves |to| (naming it).
  Eigen::VectorXd pull_back(int k, const Eigen::VectorXd& alpha) const;

 private:
  struct Locator;
  const SimplicialComplex* from_;
  const SimplicialComplex* to_;
  Eigen::MatrixXd images_;
  std::unique_ptr<Locator> locator_;
  Eigen::VectorXi located_;  // the simplex of `to` holding each image
};

}  // namespace dec
