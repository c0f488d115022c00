// ♭ of vector fields (flat.hpp; DEC paper §7).

#include <dec/flat.hpp>

#include <dec/error.hpp>

#include "constant_forms.hpp"
#include "face_tables.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

namespace dec {
namespace {

void check_field(const SimplicialComplex& K, const Eigen::MatrixXd& field, Index rows, const char* who,
                 const char* per) {
  if (!K.has_positions()) throw InputError(std::string(who) + ": the complex has no positions");
  if (K.dimension() < 1) throw InputError(std::string(who) + ": a complex of dimension 0 has no edges");
  if (field.rows() != rows || field.cols() != K.ambient_dimension()) {
    std::ostringstream message;
    message << who << ": the field is " << field.rows() << " x " << field.cols() << ", not " << rows << " x "
            << K.ambient_dimension() << " (one vector per " << per << ")";
    throw InputError(message.str());
  }
}

}  // namespace

Eigen::MatrixXd dual_pieces(const Geometry& geometry, int k) { return dual_pieces(geometry, k, {}); }

Eigen::MatrixXd dual_pieces(const Geometry& geometry, int k, const std::vector<Index>& top_simplices) {
  const SimplicialComplex& K = geometry.complex();
  const bool all = top_simplices.empty();
  for (Index t : top_simplices)
    if (t < 0 || t >= K.num_top_simplices())
      throw InputError("dual_pieces: top simplex " + std::to_string(t) + " is outside 0.." +
                       std::to_string(K.num_top_simplices() - 1));
  const int n = K.dimension();
  if (k < 0 || k > n) throw InputError("dual_pieces: degree " + std::to_string(k) + " is outside 0.." + std::to_string(n));
  const std::vector<Eigen::MatrixXi> tables = detail::facet_tables(K, n);
  std::vector<const BarycentricMatrix*> lambda(static_cast<std::size_t>(n + 1));
  std::vector<const Eigen::VectorXd*> volume(static_cast<std::size_t>(n + 1));
  for (int m = 0; m <= n; ++m) {
    lambda[static_cast<std::size_t>(m)] = &geometry.circumcenter_barycentric(m);
    volume[static_cast<std::size_t>(m)] = &geometry.volume(m);
  }
  // The k-faces of a top simplex as masks, in lexicographic order (the
  // order of top_simplex_faces(k)).
  std::vector<unsigned> faces;
  for (unsigned mask = 0; mask < (1u << (n + 1)); ++mask)
    if (detail::popcount(mask) == k + 1) faces.push_back(mask);
  std::sort(faces.begin(), faces.end(), [](unsigned a, unsigned b) {
    for (unsigned i = 0; i < 32; ++i) {  // lexicographic in the local vertex lists
      const bool x = a >> i & 1u, y = b >> i & 1u;
      if (x != y) return x;
    }
    return false;
  });
  const Index rows = all ? K.num_top_simplices() : static_cast<Index>(top_simplices.size());
  Eigen::MatrixXd pieces(rows, static_cast<Index>(faces.size()));
  // Per top simplex, once: the height h(ρ, u) = λ_u(c(ρ)) m |ρ| / |ρ∖u| of
  // every local face ρ (dimension m ≥ 1) over each of its facets ρ∖u.
  const unsigned masks = 1u << (n + 1);
  std::vector<int> dimension(masks);
  for (unsigned mask = 0; mask < masks; ++mask) dimension[mask] = detail::popcount(mask) - 1;
  std::vector<double> height(static_cast<std::size_t>(masks) * static_cast<std::size_t>(n + 1));
  std::vector<Index> id(masks);
  std::vector<double> piece(masks);
  std::vector<char> known(masks);
  for (Index row = 0; row < rows; ++row) {
    const Index t = all ? row : top_simplices[static_cast<std::size_t>(row)];
    for (unsigned rho = 1; rho < masks; ++rho) id[rho] = detail::face_id(tables, t, n, rho);
    for (unsigned rho = 1; rho < masks; ++rho) {
      const int m = dimension[rho];
      if (m < 1) continue;
      int local = 0;  // u's index among ρ's vertices (ascending)
      for (int u = 0; u <= n; ++u) {
        if (!(rho >> u & 1u)) continue;
        height[static_cast<std::size_t>(rho) * static_cast<std::size_t>(n + 1) + static_cast<std::size_t>(u)] =
            (*lambda[static_cast<std::size_t>(m)])(id[rho], local) * m * (*volume[static_cast<std::size_t>(m)])[id[rho]] /
            (*volume[static_cast<std::size_t>(m - 1)])[id[rho & ~(1u << u)]];
        ++local;
      }
    }
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const unsigned sigma = faces[f];
      std::fill(known.begin(), known.end(), 0);
      // P(ρ): the piece in face ρ (local mask, ρ ⊇ σ) of σ's dual within ρ.
      const auto P = [&](auto&& self, unsigned rho) -> double {
        if (known[rho]) return piece[rho];
        double value = 1;  // ρ = σ: the dual of σ within σ is the point c(σ)
        if (rho != sigma) {
          const int m = dimension[rho];
          value = 0;
          for (int u = 0; u <= n; ++u)
            if ((rho >> u & 1u) && !(sigma >> u & 1u))
              value += height[static_cast<std::size_t>(rho) * static_cast<std::size_t>(n + 1) + static_cast<std::size_t>(u)] /
                       (m - k) * self(self, rho & ~(1u << u));
        }
        known[rho] = 1;
        return piece[rho] = value;
      };
      pieces(row, static_cast<Index>(f)) = P(P, masks - 1u);
    }
  }
  return pieces;
}

Eigen::MatrixXd dual_shares(const Geometry& geometry, int k, DualShares shares) {
  const SimplicialComplex& K = geometry.complex();
  const int n = K.dimension();
  if (k < 0 || k > n) throw InputError("dual_shares: degree " + std::to_string(k) + " is outside 0.." + std::to_string(n));
  const Eigen::VectorXd& volume = geometry.volume(n);
  const IndexMatrixView faces_of = K.top_simplex_faces(k);
  const Index F = K.num_simplices(k);
  Eigen::VectorXd volumes = Eigen::VectorXd::Zero(F);  // Σ_{t ≻ σ} |t|
  for (Index t = 0; t < faces_of.rows(); ++t)
    for (Index j = 0; j < faces_of.cols(); ++j) volumes[faces_of(t, j)] += volume[t];
  Eigen::MatrixXd share(faces_of.rows(), faces_of.cols());
  for (Index t = 0; t < faces_of.rows(); ++t)
    for (Index j = 0; j < faces_of.cols(); ++j) share(t, j) = volume[t] / volumes[faces_of(t, j)];
  if (shares == DualShares::barycentric) return share;
  // Circumcentric, except where the dual cell has zero volume (0/0).
  std::vector<char> zero(static_cast<std::size_t>(F), 0);
  const Eigen::VectorXi z = geometry.zero_star_entries(k);
  for (Index i = 0; i < z.size(); ++i) zero[static_cast<std::size_t>(z[i])] = 1;
  // Over the sum of the pieces (|⋆σ| to round-off), so that the shares of
  // each face sum to 1 to round-off and a constant stays a constant.
  const Eigen::MatrixXd pieces = dual_pieces(geometry, k);
  Eigen::VectorXd dual = Eigen::VectorXd::Zero(F);
  for (Index t = 0; t < faces_of.rows(); ++t)
    for (Index j = 0; j < faces_of.cols(); ++j) dual[faces_of(t, j)] += pieces(t, j);
  for (Index t = 0; t < faces_of.rows(); ++t)
    for (Index j = 0; j < faces_of.cols(); ++j) {
      const Index s = faces_of(t, j);
      if (!zero[static_cast<std::size_t>(s)]) share(t, j) = pieces(t, j) / dual[s];
    }
  return share;
}

Eigen::VectorXd flat_of_dual_field(const Geometry& geometry, const Eigen::MatrixXd& field, DualShares shares) {
  const SimplicialComplex& K = geometry.complex();
  check_field(K, field, K.num_top_simplices(), "flat_of_dual_field", "top simplex");
  const Eigen::MatrixXd share = dual_shares(geometry, 1, shares);
  const IndexMatrixView edges_of = K.top_simplex_faces(1), edges = K.simplices(1);
  Eigen::VectorXd flat = Eigen::VectorXd::Zero(K.num_simplices(1));
  for (Index t = 0; t < edges_of.rows(); ++t)
    for (Index j = 0; j < edges_of.cols(); ++j) {
      const Index e = edges_of(t, j);
      flat[e] += share(t, j) * field.row(t).dot(K.positions().row(edges(e, 1)) - K.positions().row(edges(e, 0)));
    }
  return flat;
}

Eigen::VectorXd flat_of_primal_field(const SimplicialComplex& K, const Eigen::MatrixXd& field) {
  check_field(K, field, K.num_vertices(), "flat_of_primal_field", "vertex");
  const IndexMatrixView edges = K.simplices(1);
  Eigen::VectorXd flat(edges.rows());
  for (Index e = 0; e < edges.rows(); ++e)
    flat[e] = 0.5 * (field.row(edges(e, 0)) + field.row(edges(e, 1))).dot(K.positions().row(edges(e, 1)) -
                                                                          K.positions().row(edges(e, 0)));
  return flat;
}

Eigen::VectorXd dual_flat_of_dual_field(const Geometry& geometry, const Eigen::MatrixXd& field) {
  const SimplicialComplex& K = geometry.complex();
  check_field(K, field, K.num_top_simplices(), "dual_flat_of_dual_field", "top simplex");
  const detail::ConstantForms forms(geometry, "dual_flat_of_dual_field");
  return forms.to_dual(1, forms.covectors(field));
}

Eigen::VectorXd dual_flat_of_primal_field(const Geometry& geometry, const Eigen::MatrixXd& field) {
  const SimplicialComplex& K = geometry.complex();
  check_field(K, field, K.num_vertices(), "dual_flat_of_primal_field", "vertex");
  const IndexMatrixView top = K.simplices(K.dimension());
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(top.rows(), field.cols());
  for (Index t = 0; t < top.rows(); ++t)
    for (Index j = 0; j < top.cols(); ++j) mean.row(t) += field.row(top(t, j));
  mean /= static_cast<double>(top.cols());
  const detail::ConstantForms forms(geometry, "dual_flat_of_primal_field");
  return forms.to_dual(1, forms.covectors(mean));
}

}  // namespace dec
