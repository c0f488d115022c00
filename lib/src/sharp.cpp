// ♯ of 1-cochains by least squares (sharp.hpp).

#include <dec/sharp.hpp>

#include <dec/error.hpp>

#include "constant_forms.hpp"
#include "local_faces.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include <sstream>
#include <vector>

namespace dec {
namespace {

// A top simplex with every edge known: the minimum-norm least-squares fit
// is Whitney's, Σ_e α_e (∇λ_b − ∇λ_a)/(n+1). (The normal equations' matrix
// Σ_e e⃗ e⃗ᵀ is (n+1) Σ_i (x_i − c)(x_i − c)ᵀ = (n+1) S, and ∇λ_i = S⁺(x_i − c),
// so S⁺ Σ_e α_e e⃗ /(n+1) is both.) Fixed sizes, closed-form inverse: the
// common case of ♯ without a per-simplex factorisation. False for a
// degenerate simplex (left to the general fit).
template <int n, int N>
bool whitney_fit(const SimplicialComplex& K, Index t, const detail::LocalFaces& local, const Eigen::MatrixXd& alphas,
                 std::vector<Eigen::MatrixXd>& fields) {
  const IndexMatrixView top = K.simplices(n), faces = K.top_simplex_faces(1);
  const PositionMatrix& x = K.positions();
  Eigen::Matrix<double, N, n> E;
  for (int j = 1; j <= n; ++j)
    for (int c = 0; c < N; ++c) E(c, j - 1) = x(top(t, j), c) - x(top(t, 0), c);
  const Eigen::Matrix<double, n, n> gram = E.transpose() * E;
  const double det = gram.determinant();
  if (!(det > 1e-300)) return false;
  Eigen::Matrix<double, N, n + 1> gradient;
  gradient.template rightCols<n>() = E * gram.inverse();
  gradient.col(0) = -gradient.template rightCols<n>().rowwise().sum();
  for (std::size_t c = 0; c < fields.size(); ++c) {
    Eigen::Matrix<double, N, 1> X = Eigen::Matrix<double, N, 1>::Zero();
    for (int j = 0; j < local.count(1); ++j) {
      const int* ab = local.positions(1, j);
      X += alphas(faces(t, j), static_cast<Index>(c)) * (gradient.col(ab[1]) - gradient.col(ab[0]));
    }
    fields[c].row(t) = X.transpose() / (n + 1);
  }
  return true;
}

}  // namespace

Eigen::MatrixXd least_squares_sharp(const SimplicialComplex& complex, const Eigen::VectorXd& alpha,
                                    const Eigen::VectorXi& left_out) {
  return least_squares_sharp_columns(complex, alpha, left_out).front();
}

std::vector<Eigen::MatrixXd> least_squares_sharp_columns(const SimplicialComplex& complex, const Eigen::MatrixXd& alphas,
                                                 const Eigen::VectorXi& left_out) {
  const int n = complex.dimension();
  if (!complex.has_positions()) throw InputError("least_squares_sharp: the complex has no positions");
  if (n < 1) throw InputError("least_squares_sharp: a complex of dimension 0 has no edges");
  const Index E = complex.num_simplices(1);
  if (alphas.rows() != E) {
    std::ostringstream message;
    message << "least_squares_sharp: the 1-cochain has " << alphas.rows() << " values, the complex " << E << " edges";
    throw InputError(message.str());
  }
  std::vector<char> known(static_cast<std::size_t>(E), 1);
  for (Index i = 0; i < left_out.size(); ++i) {
    if (left_out[i] < 0 || left_out[i] >= E) {
      std::ostringstream message;
      message << "least_squares_sharp: left-out edge " << left_out[i] << " is not in 0.." << E - 1;
      throw InputError(message.str());
    }
    known[static_cast<std::size_t>(left_out[i])] = 0;
  }
  const PositionMatrix& x = complex.positions();
  const Index N = x.cols();
  const IndexMatrixView faces = complex.top_simplex_faces(1), edges = complex.simplices(1);
  const Index m = alphas.cols();
  std::vector<Eigen::MatrixXd> fields(static_cast<std::size_t>(m), Eigen::MatrixXd::Zero(complex.num_top_simplices(), N));
  Eigen::MatrixXd A(faces.cols(), N), B(faces.cols(), m);
  const detail::LocalFaces local(n);
  for (Index t = 0; t < complex.num_top_simplices(); ++t) {
    bool all_known = true;
    for (Index j = 0; j < faces.cols(); ++j) all_known = all_known && known[static_cast<std::size_t>(faces(t, j))];
    if (all_known && ((n == 3 && N == 3 && whitney_fit<3, 3>(complex, t, local, alphas, fields)) ||
                      (n == 2 && N == 3 && whitney_fit<2, 3>(complex, t, local, alphas, fields)) ||
                      (n == 2 && N == 2 && whitney_fit<2, 2>(complex, t, local, alphas, fields))))
      continue;
    Index rows = 0;
    for (Index j = 0; j < faces.cols(); ++j) {
      const Index e = faces(t, j);
      if (!known[static_cast<std::size_t>(e)]) continue;
      A.row(rows) = x.row(edges(e, 1)) - x.row(edges(e, 0));
      B.row(rows++) = alphas.row(e);
    }
    if (rows < n) continue;  // not determined: zero
    // The minimum-norm least-squares solution (tangent to the simplex when
    // it spans fewer than N dimensions), one factorisation for every column.
    const Eigen::MatrixXd fit = A.topRows(rows).completeOrthogonalDecomposition().solve(B.topRows(rows));
    for (Index c = 0; c < m; ++c) fields[static_cast<std::size_t>(c)].row(t) = fit.col(c).transpose();
  }
  return fields;
}

Eigen::MatrixXd vertex_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha, DualShares shares) {
  const SimplicialComplex& K = geometry.complex();
  const Eigen::MatrixXd per_simplex = least_squares_sharp(K, alpha);
  const Eigen::MatrixXd share = dual_shares(geometry, 0, shares);  // #T × (n+1), the vertices in row order
  const IndexMatrixView top = K.simplices(K.dimension());
  Eigen::MatrixXd field = Eigen::MatrixXd::Zero(K.num_vertices(), per_simplex.cols());
  for (Index t = 0; t < top.rows(); ++t)
    for (Index j = 0; j < top.cols(); ++j) field.row(top(t, j)) += share(t, j) * per_simplex.row(t);
  return field;
}

Eigen::MatrixXd dual_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha) {
  const SimplicialComplex& K = geometry.complex();
  const int n = K.dimension();
  if (n >= 1 && alpha.size() != K.num_simplices(n - 1)) {
    std::ostringstream message;
    message << "dual_sharp: the dual 1-cochain has " << alpha.size() << " values, the complex has "
            << K.num_simplices(n - 1) << " dual edges (one per " << n - 1 << "-simplex)";
    throw InputError(message.str());
  }
  const detail::ConstantForms forms(geometry, "dual_sharp");
  return forms.vectors(forms.from_dual(1, alpha));
}

Eigen::MatrixXd dual_vertex_sharp(const Geometry& geometry, const Eigen::VectorXd& alpha, DualShares shares) {
  const SimplicialComplex& K = geometry.complex();
  const Eigen::MatrixXd per_simplex = dual_sharp(geometry, alpha);
  const Eigen::MatrixXd share = dual_shares(geometry, 0, shares);
  const IndexMatrixView top = K.simplices(K.dimension());
  Eigen::MatrixXd field = Eigen::MatrixXd::Zero(K.num_vertices(), per_simplex.cols());
  for (Index t = 0; t < top.rows(); ++t)
    for (Index j = 0; j < top.cols(); ++j) field.row(top(t, j)) += share(t, j) * per_simplex.row(t);
  return field;
}

}  // namespace dec
