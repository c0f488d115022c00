#include <dec/cochain.hpp>
#include <dec/error.hpp>

#include <sstream>

namespace dec {

const char* to_string(Side side) { return side == Side::primal ? "primal" : "dual"; }

Index cell_count(const SimplicialComplex& complex, int degree, Side side) {
  const int n = complex.dimension();
  if (degree < 0 || degree > n) {
    std::ostringstream msg;
    msg << "degree " << degree << " is outside 0.." << n << " on a " << n << "-dimensional complex";
    throw InputError(msg.str());
  }
  return complex.num_simplices(side == Side::primal ? degree : n - degree);
}

namespace detail {

template <class Tag>
Graded<Tag>::Graded(const SimplicialComplex& complex, int degree, Eigen::VectorXd values, Side side)
    : degree_(degree), side_(side), values_(std::move(values)) {
  const Index expected = cell_count(complex, degree, side);
  if (values_.size() != expected) {
    std::ostringstream msg;
    msg << (std::is_same<Tag, ChainTag>::value ? "chain" : "cochain") << " of " << to_string(side) << " degree "
        << degree << ": " << values_.size() << " values for " << expected << " cells";
    throw InputError(msg.str());
  }
}

template <class Tag>
Graded<Tag>::Graded(const SimplicialComplex& complex, int degree, Side side)
    : degree_(degree), side_(side), values_(Eigen::VectorXd::Zero(cell_count(complex, degree, side))) {}

template class Graded<ChainTag>;
template class Graded<CochainTag>;

}  // namespace detail

double pairing(const Cochain& alpha, const Chain& c) {
  if (alpha.degree() != c.degree() || alpha.side() != c.side() || alpha.size() != c.size()) {
    std::ostringstream msg;
    msg << "pairing: a " << to_string(alpha.side()) << " " << alpha.degree() << "-cochain (" << alpha.size()
        << " values) cannot be paired with a " << to_string(c.side()) << " " << c.degree() << "-chain (" << c.size()
        << " values)";
    throw InputError(msg.str());
  }
  return alpha.values().dot(c.values());
}

namespace {
void check_size(const SimplicialComplex& complex, int degree, Side side, Index size, const char* what) {
  if (cell_count(complex, degree, side) != size) {
    std::ostringstream msg;
    msg << what << ": the " << to_string(side) << " " << degree << "-(co)chain has " << size
        << " values, this complex has " << cell_count(complex, degree, side) << " such cells";
    throw InputError(msg.str());
  }
}
}  // namespace

SparseMatrix dual_coboundary(const SimplicialComplex& complex, int j) {
  const int n = complex.dimension(), k = n - j;
  if (k < 1 || k > n) throw InputError("dual_coboundary: dual degree must be in 0..n−1");
  // Dual j-cells are the duals of primal k-simplices; Hirani's sign
  // (docs/conventions.md) makes δ = ⋆⁻¹ dᵀ ⋆ exact.
  return (k % 2 ? -1.0 : 1.0) * complex.boundary(k);
}

Cochain exterior_derivative(const SimplicialComplex& complex, const Cochain& alpha) {
  const int n = complex.dimension(), j = alpha.degree();
  if (j >= n) {
    std::ostringstream msg;
    msg << "exterior_derivative: a " << to_string(alpha.side()) << " " << j << "-cochain on a " << n
        << "-dimensional complex has no derivative (degree must be below " << n << ")";
    throw InputError(msg.str());
  }
  check_size(complex, j, alpha.side(), alpha.size(), "exterior_derivative");
  if (alpha.side() == Side::primal)
    return Cochain(complex, j + 1, complex.coboundary(j) * alpha.values(), Side::primal);
  return Cochain(complex, j + 1, dual_coboundary(complex, j) * alpha.values(), Side::dual);
}

Chain boundary(const SimplicialComplex& complex, const Chain& c) {
  if (c.side() != Side::primal)
    throw InputError("boundary: only primal chains have a boundary operator here (dual chains: see geometry)");
  if (c.degree() < 1) throw InputError("boundary: a 0-chain has no boundary (∂_0 = 0 is not represented)");
  check_size(complex, c.degree(), c.side(), c.size(), "boundary");
  return Chain(complex, c.degree() - 1, complex.boundary(c.degree()) * c.values(), Side::primal);
}

}  // namespace dec
