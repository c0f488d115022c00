#pragma once
// Piecewise-constant forms (internal): one constant m-form per top simplex,
// and the transfers between them and primal or dual cochains behind the
// dual–dual and primal–dual wedges (wedge.hpp) and the ♭/♯ of dual
// 1-cochains (flat.hpp, sharp.hpp). docs/calculus.md derives them.
//
// Each top simplex t has an orthonormal frame of its tangent space: R^n's
// own axes when n = N, else the Q of a QR of t's edge vectors. A constant
// m-form is its C(n, m) coordinates a_I = a(e_I) on the frame's basis
// m-vectors (I ⊂ {0..n−1} ascending, as bit masks in increasing order);
// an m-simplex with frame coordinates p_0..p_m has the m-vector
// E_I = det(rows I of [p_1−p_0 … p_m−p_0]) / m!, so that a(E) = Σ_I a_I E_I
// is the integral of a over it.
//
// A dual k-cochain α̂ = ⋆_{n−k} R(q) (R the de Rham map) carries the
// constant (n−k)-form q, whose dual is the k-form a = ⋆_o q with o the
// complex's orientation: dual cells are oriented so that (σ, ⋆σ) is
// positive, which on their own need no global orientation, but the wedge
// of two dual (twisted) forms does. Hence the complex must be orientable;
// o is its consistent orientation (SimplicialComplex::orientation()).
//
// Where circumcentres coincide (zero dual edges: the Kuhn tetrahedra of a
// cube share the cube's centre) the dual cells through one top simplex do
// not span its forms; the top simplices joined by zero dual edges
// (Geometry::zero_star_entries(n−1)) form a cluster — one vertex of the
// dual complex — that shares one frame and one fitted form.

#include <dec/geometry.hpp>

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace dec::detail {

class ConstantForms {
 public:
  // `who` prefixes the errors (the public function's name).
  ConstantForms(const Geometry& geometry, std::string who);

  int dimension() const { return n_; }
  // C(n, m): the coordinates of a constant m-form.
  int size(int m) const { return static_cast<int>(masks_[static_cast<std::size_t>(m)].size()); }

  // Whitney's constant part of a primal k-cochain on each top simplex: the
  // least-squares fit a_t(E_f) ≈ α(f) over t's k-faces (exact when α is
  // the de Rham image of a constant form). #T × C(n, k).
  Eigen::MatrixXd from_primal(int k, const Eigen::VectorXd& alpha) const;
  // The k-form a = ⋆_o q of a dual k-cochain, q fitted per cluster from
  // star(ρ) q(E_ρ) ≈ α̂(⋆ρ) over the (n−k)-faces ρ of the cluster's top
  // simplices whose ⋆ is not zero. #T × C(n, k).
  // @throws InputError where a cluster's dual cells do not determine q.
  Eigen::MatrixXd from_dual(int k, const Eigen::VectorXd& alpha) const;
  // a ∧ b per top simplex, symmetrised so that swapping the factors gives
  // (−1)^{kl} times the same bits.
  Eigen::MatrixXd wedge(int k, const Eigen::MatrixXd& a, int l, const Eigen::MatrixXd& b) const;
  // The dual m-cochain of a piecewise-constant m-form c:
  //   ⟨ĉ, ⋆ρ⟩ = Σ_{t ⊃ ρ} |⋆ρ ∩ t| / |ρ| · (⋆_o⁻¹ c_t)(E_ρ),
  // ⋆_{n−m} R(⋆_o⁻¹ c) exactly when c is one constant form.
  Eigen::VectorXd to_dual(int m, const Eigen::MatrixXd& c) const;
  // 1-forms ↔ vectors (ambient coordinates, #T × N) through each frame.
  Eigen::MatrixXd vectors(const Eigen::MatrixXd& a) const;
  Eigen::MatrixXd covectors(const Eigen::MatrixXd& field) const;

 private:
  // Frame coordinates of the vertices of top simplex t relative to its
  // vertex 0: (n+1) × n, row-major, into P.
  void coordinates(Index t, double* P) const;
  // E_I of the local face `mask` (vertex bits) from the coordinates P,
  // into e (C(n, m) values); `scratch` holds m² doubles.
  void multivector(const double* P, unsigned mask, double* e, double* scratch) const;
  // ⋆ in an oriented orthonormal frame: Λ^m → Λ^{n−m}, ⋆e^I = sign(I, I^c) e^{I^c}.
  void hodge(int m, const double* a, double* out) const;

  const Geometry& geometry_;
  const SimplicialComplex& complex_;
  std::string who_;
  int n_, N_;
  std::vector<std::vector<unsigned>> masks_;  // [m]: the subsets of size m, increasing
  std::vector<int> index_;                    // mask → position among its size's masks
  std::vector<std::vector<int>> vertices_;    // local face mask (over n+1 vertices) → its vertices
  std::vector<int> hodge_to_, hodge_sign_;    // per mask: ⋆e^I = sign e^{I^c}, as position and sign
  Eigen::VectorXi root_;                      // the cluster (its first top simplex) of each top simplex
  Eigen::VectorXd orientation_;               // ±1: o against t's frame
  std::vector<Eigen::MatrixXd> frame_;        // N > n: the frame (N × n) of each cluster root, by root
  std::vector<Index> frame_of_;               // top simplex → index into frame_ (N > n)
};

// The lexicographic local faces of an n-simplex with k+1 vertices, as bit
// masks over its sorted vertices (the order of top_simplex_faces(k)).
std::vector<unsigned> lexicographic_faces(int n, int k);

}  // namespace dec::detail
