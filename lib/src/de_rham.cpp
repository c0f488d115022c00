#include <dec/de_rham.hpp>

#include "local_faces.hpp"
#include <dec/error.hpp>

#include <Eigen/LU>

#include <cmath>
#include <sstream>
#include <vector>

namespace dec {
namespace {

using detail::factorial;

// All β ∈ N^parts with Σβ = total, in lexicographic order.
void compositions(int total, int parts, std::vector<int>& beta, int at, std::vector<std::vector<int>>& out) {
  if (at == parts - 1) {
    beta[at] = total;
    out.push_back(beta);
    return;
  }
  for (int b = total; b >= 0; --b) {
    beta[at] = b;
    compositions(total - b, parts, beta, at + 1, out);
  }
}

// Multi-indices i1 < … < ik of {0..N−1} in lexicographic order.
std::vector<std::vector<int>> multi_indices(int N, int k) {
  std::vector<std::vector<int>> out;
  std::vector<int> s(k);
  for (int i = 0; i < k; ++i) s[i] = i;
  while (true) {
    out.push_back(s);
    int i = k - 1;
    while (i >= 0 && s[i] == N - k + i) --i;
    if (i < 0) break;
    ++s[i];
    for (int j = i + 1; j < k; ++j) s[j] = s[j - 1] + 1;
  }
  return out;
}

}  // namespace

int form_components(int N, int k) {
  if (k < 0 || k > N) return 0;
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (N - k + i) / i;
  return static_cast<int>(std::lround(c));
}

SimplexQuadrature grundmann_moller(int n, int exact_degree) {
  // Index s gives degree d = 2s + 1 (Grundmann–Möller 1978, Theorem 4):
  //   ∫_{T_n} f ≈ Σ_{i=0}^{s} (−1)^i 2^{−2s} (d+n−2i)^d / (i! (d+n−i)!)
  //              Σ_{|β| = s−i} f(λ_β),  λ_β,j = (2β_j + 1)/(d + n − 2i).
  const int s = std::max(0, exact_degree / 2);  // smallest s with 2s + 1 ≥ exact_degree
  const int d = 2 * s + 1;
  std::vector<std::vector<double>> points;
  std::vector<double> weights;
  for (int i = 0; i <= s; ++i) {
    const double denominator = d + n - 2 * i;
    const double w = (i % 2 ? -1.0 : 1.0) * std::ldexp(1.0, -2 * s) * std::pow(denominator, d) /
                     (factorial(i) * factorial(d + n - i));
    std::vector<std::vector<int>> betas;
    std::vector<int> beta(n + 1);
    compositions(s - i, n + 1, beta, 0, betas);
    for (const auto& b : betas) {
      std::vector<double> lambda(n + 1);
      for (int j = 0; j <= n; ++j) lambda[j] = (2 * b[j] + 1) / denominator;
      points.push_back(lambda);
      weights.push_back(w);
    }
  }
  SimplexQuadrature q;
  q.barycentric.resize(static_cast<Index>(points.size()), n + 1);
  q.weights.resize(static_cast<Index>(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (int j = 0; j <= n; ++j) q.barycentric(static_cast<Index>(p), j) = points[p][j];
    q.weights[static_cast<Index>(p)] = weights[p];
  }
  return q;
}

Cochain de_rham(const SimplicialComplex& K, int k, const FormField& form, int exact_degree) {
  const int N = K.ambient_dimension(), n = K.dimension();
  if (!K.has_positions()) throw InputError("de_rham: the complex has no vertex positions");
  if (k < 0 || k > std::min(n, N)) {
    std::ostringstream msg;
    msg << "de_rham: degree " << k << " is outside 0.." << std::min(n, N) << " for a " << n
        << "-dimensional complex in R^" << N;
    throw InputError(msg.str());
  }
  const IndexMatrixView simplices = K.simplices(k);
  const PositionMatrix& X = K.positions();
  const int C = form_components(N, k);
  const auto I = multi_indices(N, k);
  // k = 0: ∫ over a point is the value there; no quadrature rule (the
  // Grundmann–Möller rule on T_0 sums several weights to 1, inexactly).
  const SimplexQuadrature q = k == 0 ? SimplexQuadrature{Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Ones(1)}
                                     : grundmann_moller(k, exact_degree);
  Eigen::VectorXd values(simplices.rows());
  Eigen::VectorXd x(N), omega(C), minors(C);
  Eigen::MatrixXd J(N, k), minor(k, k);
  for (Index s = 0; s < simplices.rows(); ++s) {
    // det J_I for every I: the pull-back of dx^I to T_k.
    for (int c = 0; c < k; ++c) J.col(c) = (X.row(simplices(s, c + 1)) - X.row(simplices(s, 0))).transpose();
    for (int m = 0; m < C; ++m) {
      for (int r = 0; r < k; ++r) minor.row(r) = J.row(I[m][r]);
      minors[m] = k == 0 ? 1.0 : minor.determinant();
    }
    double sum = 0;
    for (Index p = 0; p < q.weights.size(); ++p) {
      x.setZero();
      for (int j = 0; j <= k; ++j) x += q.barycentric(p, j) * X.row(simplices(s, j)).transpose();
      form(x.data(), omega.data());
      sum += q.weights[p] * omega.dot(minors);
    }
    // k = 0: T_0 is a point with unit measure (the rule's single weight is 1).
    values[s] = sum;
  }
  return Cochain(K, k, std::move(values));
}

Cochain de_rham(const SimplicialComplex& K, int k, const std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>& form,
                int exact_degree) {
  const int N = K.ambient_dimension(), C = form_components(N, k);
  return de_rham(
      K, k,
      [&](const double* x, double* out) {
        const Eigen::VectorXd value = form(Eigen::Map<const Eigen::VectorXd>(x, N));
        if (value.size() != C) {
          std::ostringstream msg;
          msg << "de_rham: the form returned " << value.size() << " components; a " << k << "-form on R^" << N
              << " has " << C;
          throw InputError(msg.str());
        }
        Eigen::Map<Eigen::VectorXd>(out, C) = value;
      },
      exact_degree);
}

}  // namespace dec
