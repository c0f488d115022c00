// Operators on Cochains (calculus.hpp).

#include <dec/calculus.hpp>

#include <dec/error.hpp>
#include <dec/sharp.hpp>
#include <dec/wedge.hpp>

#include <sstream>
#include <string>

namespace dec {
namespace {

std::string describe(const Cochain& a) {
  return std::string(to_string(a.side())) + " " + std::to_string(a.degree()) + "-cochain";
}

// The cochain's size against the complex it is applied on.
void check_on(const SimplicialComplex& K, const Cochain& a, const char* who) {
  if (a.degree() < 0 || a.degree() > K.dimension() || a.size() != cell_count(K, a.degree(), a.side())) {
    std::ostringstream message;
    message << who << ": a " << describe(a) << " of " << a.size() << " values does not belong to this "
            << K.dimension() << "-complex";
    throw InputError(message.str());
  }
}

void require_primal(const Cochain& a, const char* who, const char* what) {
  if (a.side() != Side::primal)
    throw InputError(std::string(who) + ": a " + describe(a) + " given; " + what);
}

}  // namespace

Cochain d(const SimplicialComplex& K, const Cochain& a) {
  check_on(K, a, "d");
  return exterior_derivative(K, a);
}

Cochain star(const Geometry& G, const Cochain& a) {
  const SimplicialComplex& K = G.complex();
  check_on(K, a, "star");
  const int n = K.dimension();
  if (a.side() == Side::primal)
    return Cochain(K, n - a.degree(), G.hodge_star(a.degree()).cwiseProduct(a.values()), Side::dual);
  const int k = n - a.degree();  // the dual (n−k)-cochain lives on the primal k-simplices
  return Cochain(K, k, G.dual_hodge_star(k) * a.values(), Side::primal);
}

Cochain wedge(const Geometry& G, const Cochain& a, const Cochain& b) {
  const SimplicialComplex& K = G.complex();
  check_on(K, a, "wedge");
  check_on(K, b, "wedge");
  const int k = a.degree(), l = b.degree();
  if (k + l > K.dimension())
    throw InputError("wedge: a " + describe(a) + " and a " + describe(b) + " make a " + std::to_string(k + l) +
                     "-form, beyond the dimension " + std::to_string(K.dimension()));
  if (a.side() == Side::primal && b.side() == Side::primal)
    return Cochain(K, k + l, wedge_product(G, k, a.values(), l, b.values()));
  if (a.side() == Side::dual && b.side() == Side::dual)
    return Cochain(K, k + l, dual_dual_wedge(G, k, a.values(), l, b.values()), Side::dual);
  if (a.side() == Side::primal) return Cochain(K, k + l, primal_dual_wedge(G, k, a.values(), l, b.values()), Side::dual);
  Eigen::VectorXd product = primal_dual_wedge(G, l, b.values(), k, a.values());
  if ((k * l) % 2 != 0) product = -product;
  return Cochain(K, k + l, std::move(product), Side::dual);
}

Cochain cup(const SimplicialComplex& K, const Cochain& a, const Cochain& b) {
  check_on(K, a, "cup");
  check_on(K, b, "cup");
  require_primal(a, "cup", "the cup product is of primal cochains");
  require_primal(b, "cup", "the cup product is of primal cochains");
  return Cochain(K, a.degree() + b.degree(), cup_product(K, a.degree(), a.values(), b.degree(), b.values()));
}

Cochain flat(const Geometry& G, const VectorField& field, DualShares shares) {
  const SimplicialComplex& K = G.complex();
  return Cochain(K, 1,
                 field.side == Side::primal ? flat_of_primal_field(K, field.values)
                                            : flat_of_dual_field(G, field.values, shares));
}

Cochain flat(const Geometry& G, const VectorField& field, Side side, DualShares shares) {
  if (side == Side::primal) return flat(G, field, shares);
  const SimplicialComplex& K = G.complex();
  return Cochain(K, 1,
                 field.side == Side::primal ? dual_flat_of_primal_field(G, field.values)
                                            : dual_flat_of_dual_field(G, field.values),
                 Side::dual);
}

VectorField sharp(const SimplicialComplex& K, const Cochain& a) {
  check_on(K, a, "sharp");
  if (a.side() != Side::primal || a.degree() != 1)
    throw InputError("sharp: a " + describe(a) + " given; ♯ of the complex alone takes a primal 1-cochain (a dual one"
                     " needs the geometry: sharp(geometry, a, side))");
  return {least_squares_sharp(K, a.values()), Side::dual};
}

VectorField sharp(const Geometry& G, const Cochain& a, Side side, DualShares shares) {
  check_on(G.complex(), a, "sharp");
  if (a.degree() != 1) throw InputError("sharp: a " + describe(a) + " given; ♯ takes a 1-cochain");
  if (a.side() == Side::dual)
    return side == Side::dual ? VectorField{dual_sharp(G, a.values()), Side::dual}
                              : VectorField{dual_vertex_sharp(G, a.values(), shares), Side::primal};
  if (side == Side::dual) return sharp(G.complex(), a);
  return {vertex_sharp(G, a.values(), shares), Side::primal};
}

Cochain contract(const Geometry& G, const VectorField& X, const Cochain& a, const ContractionOptions& options) {
  const SimplicialComplex& K = G.complex();
  check_on(K, a, "contract");
  if (a.degree() == 0) throw InputError("contract: a " + describe(a) + " given; i_X of a 0-form is zero");
  if (a.side() == Side::primal)
    return Cochain(K, a.degree() - 1, contraction(G, X, a.degree(), a.values(), options));
  // Lemma 10.2 on a dual q-cochain: ⋆a is a primal (n−q)-cochain, so the
  // wedge with X♭ is the primal–primal one.
  const int n = K.dimension(), q = a.degree();
  const Cochain primal = star(G, a);
  const Cochain flat_field = flat(G, X, options.shares);
  const Eigen::VectorXd product =
      options.shares == DualShares::barycentric
          ? wedge_product(K, primal.degree(), primal.values(), 1, flat_field.values())
          : wedge_product(G, primal.degree(), primal.values(), 1, flat_field.values());
  Cochain result = star(G, Cochain(K, primal.degree() + 1, product));
  if ((q * (n - q)) % 2 != 0) result.values() = -result.values();
  return result;
}

Cochain lie(const Geometry& G, const VectorField& X, const Cochain& a, const LieOptions& options) {
  const SimplicialComplex& K = G.complex();
  check_on(K, a, "lie");
  if (a.side() == Side::primal)
    return Cochain(K, a.degree(), lie_derivative(G, X, a.degree(), a.values(), options));
  // Cartan's formula with the dual d̃ (no boundary terms).
  const int n = K.dimension(), q = a.degree();
  Cochain result(K, q, Side::dual);
  if (q < n) result.values() += contract(G, X, d(K, a), options.contraction).values();
  if (q > 0) result.values() += d(K, contract(G, X, a, options.contraction)).values();
  return result;
}

}  // namespace dec
