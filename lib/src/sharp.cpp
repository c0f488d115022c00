// ♯ of 1-cochains by least squares (sharp.hpp).

#include <dec/sharp.hpp>

#include <dec/error.hpp>

#include <Eigen/QR>

#include <sstream>
#include <vector>

namespace dec {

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
  for (Index t = 0; t < complex.num_top_simplices(); ++t) {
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

}  // namespace dec
