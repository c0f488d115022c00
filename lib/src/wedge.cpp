// Products of primal cochains (wedge.hpp; DEC paper §8).

#include <dec/wedge.hpp>

#include <dec/error.hpp>

#include <dec/flat.hpp>

#include "constant_forms.hpp"
#include "face_tables.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <vector>

namespace dec {
namespace {

using detail::face_id;
using detail::facet_tables;
using detail::opposite_facets;


// One group of Definition 8.1's terms: faces A ∋ m and B ∋ m (local vertex
// masks), the shared vertex m, and the summed signs of the permutations
// that give them (each ordered face read in ascending order carries its
// sorting sign).
struct Term {
  unsigned a, b;
  int m;
  double coefficient;
};

int permutation_sign(const std::vector<int>& p) {
  int sign = 1;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (p[i] > p[j]) sign = -sign;
  return sign;
}

std::vector<Term> wedge_terms(int k, int l) {
  const int p = k + l;
  std::vector<int> tau(static_cast<std::size_t>(p + 1));
  std::iota(tau.begin(), tau.end(), 0);
  std::map<std::tuple<unsigned, unsigned, int>, double> sums;
  do {
    const std::vector<int> A(tau.begin(), tau.begin() + k + 1), B(tau.begin() + k, tau.end());
    unsigned a = 0, b = 0;
    for (int v : A) a |= 1u << v;
    for (int v : B) b |= 1u << v;
    sums[{a, b, tau[static_cast<std::size_t>(k)]}] +=
        permutation_sign(tau) * permutation_sign(A) * permutation_sign(B);
  } while (std::next_permutation(tau.begin(), tau.end()));
  std::vector<Term> terms;
  for (const auto& [key, c] : sums)
    if (c != 0) terms.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), c});
  return terms;
}

void check_degrees(const SimplicialComplex& K, int k, const Eigen::VectorXd& alpha, int l, const Eigen::VectorXd& beta,
                   const char* who) {
  const int n = K.dimension();
  std::ostringstream message;
  if (k < 0 || l < 0 || k + l > n) {
    message << who << ": degrees " << k << " and " << l << " need k, l >= 0 and k + l <= n = " << n;
    throw InputError(message.str());
  }
  for (const auto& [degree, values, name] : {std::tuple{k, &alpha, "alpha"}, std::tuple{l, &beta, "beta"}})
    if (values->size() != K.num_simplices(degree)) {
      message << who << ": the " << degree << "-cochain " << name << " has " << values->size() << " values, the complex "
              << K.num_simplices(degree) << " " << degree << "-simplices";
      throw InputError(message.str());
    }
}

// Degrees k, l of two cochains on the given sides (dual: #F_{n−k} values).
void check_sides(const SimplicialComplex& K, int k, const Eigen::VectorXd& alpha, bool alpha_dual, int l,
                 const Eigen::VectorXd& beta, const char* who) {
  const int n = K.dimension();
  std::ostringstream message;
  if (k < 0 || l < 0 || k + l > n) {
    message << who << ": degrees " << k << " and " << l << " need k, l >= 0 and k + l <= n = " << n;
    throw InputError(message.str());
  }
  for (const auto& [degree, values, name, dual] :
       {std::tuple{k, &alpha, "alpha", alpha_dual}, std::tuple{l, &beta, "beta", true}}) {
    const int cells = dual ? n - degree : degree;
    if (values->size() != K.num_simplices(cells)) {
      message << who << ": the " << (dual ? "dual " : "primal ") << degree << "-cochain " << name << " has "
              << values->size() << " values, the complex has " << K.num_simplices(cells) << " "
              << (dual ? "dual " + std::to_string(degree) + "-cells" : std::to_string(degree) + "-simplices");
      throw InputError(message.str());
    }
  }
}

// f̄(ρ) β̂(⋆ρ): a function on the top simplices averaged onto the dual
// l-cells with the circumcentric shares |⋆ρ ∩ t| / |⋆ρ|, times β̂.
Eigen::VectorXd scaled_by_function(const Geometry& G, const Eigen::MatrixXd& f, int l, const Eigen::VectorXd& beta) {
  const SimplicialComplex& K = G.complex();
  const int r = K.dimension() - l;
  const Eigen::MatrixXd share = dual_shares(G, r, DualShares::circumcentric);
  const IndexMatrixView ids = K.top_simplex_faces(r);
  Eigen::VectorXd average = Eigen::VectorXd::Zero(K.num_simplices(r));
  for (Index t = 0; t < ids.rows(); ++t)
    for (Index j = 0; j < ids.cols(); ++j) average[ids(t, j)] += share(t, j) * f(t, 0);
  return average.cwiseProduct(beta);
}

long long factorial(int n) { return n <= 1 ? 1 : n * factorial(n - 1); }

// Σ over the terms of Definition 8.1 with `shares` (#F_p × (p+1)).
Eigen::VectorXd weighted_product(const SimplicialComplex& K, int k, const Eigen::VectorXd& alpha, int l,
                                 const Eigen::VectorXd& beta, const Eigen::MatrixXd& shares) {
  const int p = k + l;
  const std::vector<Eigen::MatrixXi> tables = facet_tables(K, p);
  const std::vector<Term> terms = wedge_terms(k, l);
  const double scale = 1.0 / static_cast<double>(factorial(p));
  Eigen::VectorXd result(K.num_simplices(p));
  for (Index s = 0; s < result.size(); ++s) {
    double sum = 0;
    for (const Term& t : terms)
      sum += t.coefficient * shares(s, t.m) * alpha[face_id(tables, s, p, t.a)] * beta[face_id(tables, s, p, t.b)];
    result[s] = scale * sum;
  }
  return result;
}

}  // namespace

Eigen::VectorXd cup_product(const SimplicialComplex& K, int k, const Eigen::VectorXd& alpha, int l,
                            const Eigen::VectorXd& beta) {
  check_degrees(K, k, alpha, l, beta, "cup_product");
  const int p = k + l;
  const std::vector<Eigen::MatrixXi> tables = facet_tables(K, p);
  const unsigned a = (1u << (k + 1)) - 1u, b = ((1u << (l + 1)) - 1u) << k;  // [v_0 … v_k], [v_k … v_p]
  Eigen::VectorXd result(K.num_simplices(p));
  for (Index s = 0; s < result.size(); ++s) result[s] = alpha[face_id(tables, s, p, a)] * beta[face_id(tables, s, p, b)];
  return result;
}

Eigen::MatrixXd vertex_shares(const Geometry& geometry, int p) {
  const SimplicialComplex& K = geometry.complex();
  if (p < 0 || p > K.dimension()) throw InputError("vertex_shares: degree " + std::to_string(p) + " is outside 0.." + std::to_string(K.dimension()));
  // w for degree q from degree q − 1: w_σ(v_j) = Σ_{i ≠ j} λ_i(c(σ)) w_{σ∖v_i}(v_j),
  // where v_j is vertex j − (j > i) of the facet opposite v_i.
  Eigen::MatrixXd shares = Eigen::MatrixXd::Ones(K.num_simplices(0), 1);
  for (int q = 1; q <= p; ++q) {
    const Eigen::MatrixXi opposite = opposite_facets(K, q);
    const BarycentricMatrix& lambda = geometry.circumcenter_barycentric(q);
    Eigen::MatrixXd next = Eigen::MatrixXd::Zero(K.num_simplices(q), q + 1);
    for (Index s = 0; s < next.rows(); ++s)
      for (int i = 0; i <= q; ++i) {
        const Index facet = opposite(s, i);
        for (int j = 0; j <= q; ++j)
          if (j != i) next(s, j) += lambda(s, i) * shares(facet, j - (j > i));
      }
    shares = std::move(next);
  }
  return shares;
}

Eigen::VectorXd wedge_product(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                              const Eigen::VectorXd& beta) {
  const SimplicialComplex& K = geometry.complex();
  check_degrees(K, k, alpha, l, beta, "wedge_product");
  return weighted_product(K, k, alpha, l, beta, vertex_shares(geometry, k + l));
}

Eigen::VectorXd wedge_product(const SimplicialComplex& K, int k, const Eigen::VectorXd& alpha, int l,
                              const Eigen::VectorXd& beta) {
  check_degrees(K, k, alpha, l, beta, "wedge_product");
  const int p = k + l;
  return weighted_product(K, k, alpha, l, beta, Eigen::MatrixXd::Constant(K.num_simplices(p), p + 1, 1.0 / (p + 1)));
}

Eigen::VectorXd primal_dual_wedge(const SimplicialComplex& complex, int k, const Eigen::VectorXd& alpha,
                                  const Eigen::VectorXd& beta_dual) {
  const int n = complex.dimension();
  if (k < 0 || k > n) {
    std::ostringstream message;
    message << "primal_dual_wedge: degree " << k << " is outside 0.." << n;
    throw InputError(message.str());
  }
  if (alpha.size() != complex.num_simplices(k) || beta_dual.size() != complex.num_simplices(k)) {
    std::ostringstream message;
    message << "primal_dual_wedge: a primal " << k << "-cochain and a dual " << n - k << "-cochain have one value per "
            << k << "-simplex (" << complex.num_simplices(k) << "); " << alpha.size() << " and " << beta_dual.size()
            << " given";
    throw InputError(message.str());
  }
  return alpha.cwiseProduct(beta_dual);
}

Eigen::VectorXd dual_dual_wedge(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                                const Eigen::VectorXd& beta) {
  check_sides(geometry.complex(), k, alpha, true, l, beta, "dual_dual_wedge");
  const detail::ConstantForms forms(geometry, "dual_dual_wedge");
  if (k == 0 && l == 0)  // symmetrised, so that the factors commute bit for bit
    return 0.5 * (scaled_by_function(geometry, forms.from_dual(0, alpha), 0, beta) +
                  scaled_by_function(geometry, forms.from_dual(0, beta), 0, alpha));
  if (k == 0) return scaled_by_function(geometry, forms.from_dual(0, alpha), l, beta);
  if (l == 0) return scaled_by_function(geometry, forms.from_dual(0, beta), k, alpha);
  return forms.to_dual(k + l, forms.wedge(k, forms.from_dual(k, alpha), l, forms.from_dual(l, beta)));
}

Eigen::VectorXd primal_dual_wedge(const Geometry& geometry, int k, const Eigen::VectorXd& alpha, int l,
                                  const Eigen::VectorXd& beta) {
  check_sides(geometry.complex(), k, alpha, false, l, beta, "primal_dual_wedge");
  const detail::ConstantForms forms(geometry, "primal_dual_wedge");
  if (k == 0) return scaled_by_function(geometry, forms.from_primal(0, alpha), l, beta);
  if (l == 0) {
    const Eigen::MatrixXd f = forms.from_dual(0, beta), a = forms.from_primal(k, alpha);
    return forms.to_dual(k, f.col(0).asDiagonal() * a);
  }
  return forms.to_dual(k + l, forms.wedge(k, forms.from_primal(k, alpha), l, forms.from_dual(l, beta)));
}

}  // namespace dec
