// Cochains under simplicial maps (flows.hpp).

#include <dec/flows.hpp>

#include <dec/error.hpp>

#include <algorithm>
#include <sstream>
#include <vector>

namespace dec {
namespace {

// The image of a simplex's vertices: its id in `to` and the sign of its
// order against the reference one, or id −1 when degenerate, −2 when it
// is no simplex of `to`.
std::pair<Index, int> image(const SimplicialComplex& to, const Eigen::VectorXi& vertex, const IndexMatrixView& s,
                            Index row) {
  std::vector<int> w;
  for (Index j = 0; j < s.cols(); ++j) w.push_back(vertex[s(row, j)]);
  int sign = 1;
  for (std::size_t a = 0; a < w.size(); ++a)
    for (std::size_t b = a + 1; b < w.size(); ++b) {
      if (w[a] == w[b]) return {-1, 0};
      if (w[a] > w[b]) sign = -sign;
    }
  const Index id = to.find_simplex(w);
  return {id < 0 ? -2 : id, sign};
}

}  // namespace

SimplicialMap::SimplicialMap(const SimplicialComplex& from, const SimplicialComplex& to, Eigen::VectorXi vertex)
    : from_(&from), to_(&to), vertex_(std::move(vertex)) {
  if (vertex_.size() != from.num_vertices()) {
    std::ostringstream message;
    message << "SimplicialMap: " << vertex_.size() << " vertex images for " << from.num_vertices() << " vertices";
    throw InputError(message.str());
  }
  for (Index v = 0; v < vertex_.size(); ++v)
    if (vertex_[v] < 0 || vertex_[v] >= to.num_vertices()) {
      std::ostringstream message;
      message << "SimplicialMap: " << from.describe(0, v) << " goes to vertex " << vertex_[v] << ", not in 0.."
              << to.num_vertices() - 1;
      throw InputError(message.str());
    }
  // Every top simplex onto a simplex (then so is every face: faces of a
  // simplex of `to` are in `to`).
  const int n = from.dimension();
  const IndexMatrixView top = from.simplices(n);
  for (Index t = 0; t < top.rows(); ++t) {
    std::vector<int> w;
    for (int j = 0; j <= n; ++j) w.push_back(vertex_[top(t, j)]);
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    if (static_cast<int>(w.size()) - 1 > to.dimension() || to.find_simplex(w) < 0) {
      std::ostringstream message;
      message << "SimplicialMap: " << from.describe(n, t) << " goes to vertices [";
      for (std::size_t i = 0; i < w.size(); ++i) message << (i ? " " : "") << w[i];
      message << "], which span no simplex of the target";
      throw InputError(message.str());
    }
  }
}

SparseMatrix SimplicialMap::pull_back_matrix(int k) const {
  if (k < 0 || k > std::min(from_->dimension(), to_->dimension()))
    throw InputError("SimplicialMap: degree " + std::to_string(k) + " is outside 0.." +
                     std::to_string(std::min(from_->dimension(), to_->dimension())));
  const IndexMatrixView s = from_->simplices(k);
  std::vector<Eigen::Triplet<double>> entries;
  for (Index i = 0; i < s.rows(); ++i) {
    const auto [id, sign] = image(*to_, vertex_, s, i);
    if (id >= 0) entries.emplace_back(i, id, sign);
  }
  SparseMatrix P(s.rows(), to_->num_simplices(k));
  P.setFromTriplets(entries.begin(), entries.end());
  return P;
}

Eigen::VectorXd SimplicialMap::pull_back(int k, const Eigen::VectorXd& alpha) const {
  const SparseMatrix P = pull_back_matrix(k);
  if (alpha.size() != P.cols())
    throw InputError("SimplicialMap::pull_back: the " + std::to_string(k) + "-cochain has " +
                     std::to_string(alpha.size()) + " values, the target " + std::to_string(P.cols()) + " " +
                     std::to_string(k) + "-simplices");
  return P * alpha;
}

Eigen::VectorXd SimplicialMap::push_forward(int k, const Eigen::VectorXd& chain) const {
  const SparseMatrix P = pull_back_matrix(k);
  if (chain.size() != P.rows())
    throw InputError("SimplicialMap::push_forward: the " + std::to_string(k) + "-chain has " +
                     std::to_string(chain.size()) + " values, the source " + std::to_string(P.rows()) + " " +
                     std::to_string(k) + "-simplices");
  return P.transpose() * chain;
}

}  // namespace dec
