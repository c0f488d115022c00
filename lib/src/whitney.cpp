#include <dec/error.hpp>
#include <dec/whitney.hpp>

#include "local_faces.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "small_determinant.hpp"

namespace dec {

namespace {

using detail::factorial;

// The local Whitney k-form mass matrices ∫_t ⟨W_a, W_b⟩ (Whitney, Geometric
// Integration Theory, 1957; the element matrices of lowest-order Nédélec
// and Raviart–Thomas elements), C × C row-major for the C local k-faces
// in the order of top_simplex_faces(k), for a given |t| (times a weight).
// Entries for a ≤ b are computed and mirrored, so each is exactly symmetric.
class ElementMass {
 public:
  ElementMass(const Geometry& geometry, int k)
      : geometry_(geometry), k_(k), n_(geometry.complex().dimension()), local_(n_) {
    C_ = local_.count(k);
    if (k > 0) {
      Cm_ = local_.count(k - 1);
      D_.resize(static_cast<std::size_t>(Cm_) * Cm_);
      buffer_.resize(static_cast<std::size_t>(k) * k);
    }
  }

  void operator()(Index t, double volume, double* out) const {
    const int n = n_, k = k_, C = C_, Cm = Cm_;
    const double mass_scale = 1.0 / ((n + 1.0) * (n + 2.0));  // ∫_T λ_a λ_b = |T|(1+δ_ab)·this
    if (k == 0) {
      const double w = volume * mass_scale;
      for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= n; ++b) out[a * C + b] = a == b ? 2 * w : w;
      return;
    }
    // Gram determinants D[p][q] = det[⟨∇λ_a, ∇λ_b⟩], a ∈ S_p, b ∈ S_q, for
    // the local (k−1)-faces S_p, S_q (k vertices each): the inner products
    // of the k-covectors dλ_{S_p} = dλ_{p_1} ∧ … ∧ dλ_{p_k}.
    const Eigen::MatrixXd G = geometry_.gradient_inner_products(t);
    for (int p = 0; p < Cm; ++p) {
      const int* sp = local_.positions(k - 1, p);
      for (int q = p; q < Cm; ++q) {
        const int* sq = local_.positions(k - 1, q);
        for (int i = 0; i < k; ++i)
          for (int j = 0; j < k; ++j) buffer_[i * k + j] = G(sp[i], sq[j]);
        D_[p * Cm + q] = D_[q * Cm + p] = detail::determinant(buffer_.data(), k);
      }
    }
    // ∫_T ⟨W_a, W_b⟩ = (k!)² Σ_{i,j} (−1)^{i+j} ∫_T λ_{a_i} λ_{b_j} · D[a∖a_i][b∖b_j].
    const double w = volume * mass_scale * (factorial(k) * factorial(k));
    for (int a = 0; a < C; ++a) {
      const int* pa = local_.positions(k, a);
      for (int b = a; b < C; ++b) {
        const int* pb = local_.positions(k, b);
        double sum = 0;
        for (int i = 0; i <= k; ++i) {
          const int da = local_.drop(k, a, i);
          for (int j = 0; j <= k; ++j) {
            const double m = pa[i] == pb[j] ? 2.0 : 1.0;
            const double term = m * D_[da * Cm + local_.drop(k, b, j)];
            sum += (i + j) % 2 ? -term : term;
          }
        }
        out[a * C + b] = out[b * C + a] = w * sum;
      }
    }
  }

 private:
  const Geometry& geometry_;
  int k_, n_;
  detail::LocalFaces local_;
  int C_ = 0, Cm_ = 0;
  mutable std::vector<double> D_, buffer_;
};

void check_degree(const SimplicialComplex& K, int k, const char* who) {
  if (k < 0 || k > K.dimension()) {
    std::ostringstream msg;
    msg << who << ": degree " << k << " is outside 0.." << K.dimension();
    throw InputError(msg.str());
  }
}

}  // namespace

Eigen::MatrixXd whitney_mass_element(const Geometry& geometry, int k, Index t) {
  const SimplicialComplex& K = geometry.complex();
  check_degree(K, k, "whitney_mass_element");
  if (t < 0 || t >= K.num_top_simplices())
    throw InputError("whitney_mass_element: top simplex " + std::to_string(t) + " is outside 0.." +
                     std::to_string(K.num_top_simplices() - 1));
  const double volume = geometry.volume(K.dimension())[t];
  const ElementMass element(geometry, k);
  const Index C = K.top_simplex_faces(k).cols();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> local(C, C);
  element(t, volume, local.data());
  return local;
}

SparseMatrix whitney_mass_matrix(const Geometry& geometry, int k) {
  return whitney_mass_matrix(geometry, k, Eigen::VectorXd::Ones(geometry.complex().num_top_simplices()));
}

SparseMatrix whitney_mass_matrix(const Geometry& geometry, int k, const Eigen::VectorXd& top_weights) {
  const SimplicialComplex& K = geometry.complex();
  const int n = K.dimension();
  check_degree(K, k, "whitney_mass_matrix");
  if (top_weights.size() != K.num_top_simplices())
    throw InputError("whitney_mass_matrix: " + std::to_string(top_weights.size()) + " weights for " +
                     std::to_string(K.num_top_simplices()) + " top simplices");
  for (Index t = 0; t < top_weights.size(); ++t)
    if (!(top_weights[t] > 0) || !std::isfinite(top_weights[t])) {
      std::ostringstream msg;
      msg << "whitney_mass_matrix: the weight of " << K.describe(n, t) << " is " << top_weights[t]
          << " (weights must be positive and finite)";
      throw InputError(msg.str());
    }
  // ∫_K w⟨W_σ, W_τ⟩ with w constant on each top simplex: each local matrix
  // scaled by its simplex's weight.
  const Eigen::VectorXd volume = geometry.volume(n).cwiseProduct(top_weights);  // throws on a degenerate top simplex
  const Index F = K.num_simplices(k);
  const IndexMatrixView faces = K.top_simplex_faces(k);
  const Index T = K.num_top_simplices();
  const int C = static_cast<int>(faces.cols());  // C(n+1, k+1) local k-faces
  const ElementMass element(geometry, k);
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(static_cast<std::size_t>(T) * C * C);
  std::vector<double> local_matrix(static_cast<std::size_t>(C) * C);
  for (Index t = 0; t < T; ++t) {
    element(t, volume[t], local_matrix.data());
    for (int a = 0; a < C; ++a)
      for (int b = 0; b < C; ++b) triplets.emplace_back(faces(t, a), faces(t, b), local_matrix[a * C + b]);
  }
  // setFromTriplets sums duplicates in insertion order, the same for
  // (σ, τ) and (τ, σ): the result is exactly symmetric.
  SparseMatrix M(F, F);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

SparseMatrix p1_stiffness(const Geometry& geometry) {
  const SimplicialComplex& K = geometry.complex();
  const int n = K.dimension();
  if (n < 1) throw InputError("p1_stiffness: needs a complex of dimension ≥ 1");
  const Eigen::VectorXd& volume = geometry.volume(n);
  const IndexMatrixView verts = K.top_simplex_faces(0);
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(static_cast<std::size_t>(K.num_top_simplices()) * (n + 1) * (n + 1));
  for (Index t = 0; t < K.num_top_simplices(); ++t) {
    const Eigen::MatrixXd G = geometry.gradient_inner_products(t);
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) {
        // G is symmetric by construction except for round-off in its
        // first row/column: use the upper triangle for both entries.
        const double g = a <= b ? G(a, b) : G(b, a);
        triplets.emplace_back(verts(t, a), verts(t, b), volume[t] * g);
      }
  }
  SparseMatrix L(K.num_vertices(), K.num_vertices());
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

Eigen::MatrixXd whitney_sharp(const SimplicialComplex& complex, const Eigen::VectorXd& alpha) {
  const int n = complex.dimension();
  if (!complex.has_positions()) throw InputError("whitney_sharp: the complex has no positions");
  if (n < 1) throw InputError("whitney_sharp: a complex of dimension 0 has no edges");
  if (alpha.size() != complex.num_simplices(1)) {
    std::ostringstream message;
    message << "whitney_sharp: the 1-cochain has " << alpha.size() << " values, the complex "
            << complex.num_simplices(1) << " edges";
    throw InputError(message.str());
  }
  const PositionMatrix& x = complex.positions();
  const Index N = x.cols(), T = complex.num_top_simplices();
  const IndexMatrixView top = complex.simplices(n), edges_of = complex.top_simplex_faces(1);
  const IndexMatrixView edges = complex.simplices(1);
  Eigen::MatrixXd result(T, N);
  Eigen::MatrixXd E(N, n), gradients(N, n + 1);
  for (Index t = 0; t < T; ++t) {
    for (int j = 1; j <= n; ++j) E.col(j - 1) = (x.row(top(t, j)) - x.row(top(t, 0))).transpose();
    // ∇λ_j = the columns of E (EᵀE)⁻¹ (j ≥ 1), ∇λ_0 = −Σ_j ∇λ_j.
    const Eigen::MatrixXd gram = E.transpose() * E;
    gradients.rightCols(n) = E * gram.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
    gradients.col(0) = -gradients.rightCols(n).rowwise().sum();
    Eigen::VectorXd X = Eigen::VectorXd::Zero(N);
    for (Index j = 0; j < edges_of.cols(); ++j) {
      const Index e = edges_of(t, j);
      int a = -1, b = -1;  // positions of the edge's vertices in the top simplex
      for (int i = 0; i <= n; ++i) {
        if (top(t, i) == edges(e, 0)) a = i;
        if (top(t, i) == edges(e, 1)) b = i;
      }
      X += alpha[e] * (gradients.col(b) - gradients.col(a));
    }
    result.row(t) = X.transpose() / (n + 1);
  }
  return result;
}

}  // namespace dec
