// The inner product chosen per mesh (inner_product.hpp).

#include <dec/inner_product.hpp>

#include <dec/error.hpp>
#include <dec/whitney.hpp>

#include <algorithm>
#include <sstream>

namespace dec {

const char* to_string(InnerProduct kind) {
  switch (kind) {
    case InnerProduct::automatic: return "automatic";
    case InnerProduct::diagonal: return "diagonal";
    case InnerProduct::intrinsic: return "intrinsic";
    case InnerProduct::galerkin: return "galerkin";
  }
  return "?";
}

InnerProduct inner_product_from_name(const std::string& name) {
  for (InnerProduct k : {InnerProduct::automatic, InnerProduct::diagonal, InnerProduct::intrinsic, InnerProduct::galerkin})
    if (name == to_string(k)) return k;
  throw InputError("unknown inner product \"" + name + "\" (inner products: automatic, diagonal, intrinsic, galerkin)");
}

InnerProduct resolved_kind(const Geometry& geometry, int k, InnerProduct kind) {
  const int n = geometry.complex().dimension();
  if (k < 0 || k > n)
    throw InputError("mass_matrix: degree " + std::to_string(k) + " is outside 0.." + std::to_string(n));
  if (kind == InnerProduct::intrinsic)
    throw InputError("mass_matrix: the intrinsic inner product lives on another complex (the intrinsic Delaunay "
                     "triangulation): build a Discretization and use its mass_matrix(k)");
  if (kind != InnerProduct::automatic) return kind;
  return nonpositive_star_entries(geometry, k).count == 0 ? InnerProduct::diagonal : InnerProduct::galerkin;
}

SparseMatrix mass_matrix(const Geometry& geometry, int k, InnerProduct kind, const Eigen::VectorXd& weights) {
  const InnerProduct used = resolved_kind(geometry, k, kind);
  if (used == InnerProduct::galerkin)
    return weights.size() ? whitney_mass_matrix(geometry, k, weights) : whitney_mass_matrix(geometry, k);
  if (!weights.size()) return geometry.hodge_star_matrix(k);
  const Eigen::VectorXd star = geometry.weighted_hodge_star(k, weights);
  SparseMatrix W(star.size(), star.size());
  W.reserve(Eigen::VectorXi::Ones(star.size()));
  for (Index i = 0; i < star.size(); ++i) W.insert(i, i) = star[i];
  W.makeCompressed();
  return W;
}

NonPositiveEntries nonpositive_star_entries(const Geometry& geometry, int k, bool zero_allowed) {
  const Eigen::VectorXd& star = geometry.hodge_star(k);
  const Eigen::VectorXi zero = geometry.zero_star_entries(k);
  NonPositiveEntries found;
  if (!zero_allowed) {
    found.count = zero.size();
    if (zero.size()) found.example = zero[0];
  }
  for (Index i = 0; i < star.size(); ++i) {
    if (!(star[i] < 0)) continue;
    // Entries classified zero may be slightly negative: count them once.
    if (std::binary_search(zero.data(), zero.data() + zero.size(), i)) continue;
    ++found.count;
    if (found.example < 0 || i < found.example) found.example = i;
  }
  return found;
}

Discretization::Discretization(const SimplicialComplex& input, InnerProduct kind, std::vector<int> definite,
                               std::vector<int> semidefinite)
    : input_(std::make_unique<const SimplicialComplex>(input)), requested_(kind) {
  const int n = input_->dimension();
  definite_.assign(static_cast<std::size_t>(n + 1), 0);
  for (const std::vector<int>* list : {&definite, &semidefinite})
    for (int k : *list) {
      if (k < 0 || k > n)
        throw InputError("Discretization: degree " + std::to_string(k) + " is outside 0.." + std::to_string(n));
      if (std::find(degrees_.begin(), degrees_.end(), k) != degrees_.end()) continue;
      degrees_.push_back(k);
      definite_[static_cast<std::size_t>(k)] = list == &definite;
    }
  galerkin_.assign(static_cast<std::size_t>(n + 1), 0);
  input_failures_.assign(static_cast<std::size_t>(n + 1), -1);
  const bool surface = n == 2 && input_->has_positions();
  if (kind == InnerProduct::intrinsic && !surface)
    throw InputError("the intrinsic Delaunay inner product needs a triangle surface with positions, not a " +
                     std::to_string(n) + "-complex" + (input_->has_positions() ? "" : " without positions") +
                     " (use automatic, diagonal or galerkin)");
  input_geometry_ = std::make_unique<Geometry>(*input_);
  auto failures = [&](const Geometry& G, int k) {
    return nonpositive_star_entries(G, k, !definite_[static_cast<std::size_t>(k)]).count;
  };
  if (kind == InnerProduct::galerkin) {
    for (int k : degrees_) galerkin_[static_cast<std::size_t>(k)] = 1;
    return;
  }
  if (kind == InnerProduct::diagonal) return;
  bool fine = kind == InnerProduct::automatic;
  if (kind == InnerProduct::automatic)
    for (int k : degrees_) {
      input_failures_[static_cast<std::size_t>(k)] = failures(*input_geometry_, k);
      fine = fine && input_failures_[static_cast<std::size_t>(k)] == 0;
    }
  if (fine) return;  // the input's diagonal stars will do
  if (surface) intrinsic_ = std::make_unique<IntrinsicTriangulation>(*input_);
  if (kind == InnerProduct::automatic)
    for (int k : degrees_) galerkin_[static_cast<std::size_t>(k)] = failures(geometry(), k) > 0;
}

Discretization::Discretization(Discretization&&) noexcept = default;
Discretization::~Discretization() = default;

const SimplicialComplex& Discretization::complex() const { return intrinsic_ ? intrinsic_->complex() : *input_; }
const Geometry& Discretization::geometry() const { return intrinsic_ ? intrinsic_->geometry() : *input_geometry_; }

bool Discretization::galerkin(int k) const {
  return k >= 0 && k < static_cast<int>(galerkin_.size()) && galerkin_[static_cast<std::size_t>(k)];
}

SparseMatrix Discretization::mass_matrix(int k, const Eigen::VectorXd& weights) const {
  return dec::mass_matrix(geometry(), k, galerkin(k) ? InnerProduct::galerkin : InnerProduct::diagonal, weights);
}

namespace {

// Without an intrinsic triangulation transfer and to_input are the
// identity on the input's k-cochains, which are checked.
const Eigen::VectorXd& identity_on(const SimplicialComplex& input, int k, const Eigen::VectorXd& cochain,
                                   const char* who) {
  if (k < 0 || k > input.dimension() || cochain.size() != input.num_simplices(k)) {
    std::ostringstream message;
    message << "Discretization::" << who << ": a " << k << "-cochain needs "
            << (k >= 0 && k <= input.dimension() ? input.num_simplices(k) : 0) << " values, not " << cochain.size();
    throw InputError(message.str());
  }
  return cochain;
}

}  // namespace

Eigen::VectorXd Discretization::transfer(int k, const Eigen::VectorXd& input_cochain) const {
  if (intrinsic_) return intrinsic_->transfer(k, input_cochain);
  return identity_on(*input_, k, input_cochain, "transfer");
}

Eigen::VectorXd Discretization::to_input(int k, const Eigen::VectorXd& cochain) const {
  if (intrinsic_) return intrinsic_->to_input(k, cochain);
  return identity_on(*input_, k, cochain, "to_input");
}

Index Discretization::input_failures(int k) const {
  return k >= 0 && k < static_cast<int>(input_failures_.size()) ? input_failures_[static_cast<std::size_t>(k)] : -1;
}

std::string Discretization::name() const {
  std::ostringstream out;
  out << (intrinsic_ ? "intrinsic" : "diagonal");
  std::vector<int> mass;
  for (int k : degrees_)
    if (galerkin(k)) mass.push_back(k);
  if (!mass.empty()) {
    if (!intrinsic_ && mass.size() == degrees_.size()) return "galerkin";
    out << "+galerkin(";
    for (std::size_t i = 0; i < mass.size(); ++i) out << (i ? "," : "") << mass[i];
    out << ")";
  }
  return out.str();
}

std::string Discretization::summary() const {
  std::ostringstream out;
  if (intrinsic_) {
    const IntrinsicDelaunayReport& r = intrinsic_->report();
    out << "intrinsic Delaunay triangulation (" << r.flips << " flips, " << r.refused_flips
        << " refused as not simplicial, " << r.boundary_splits << " boundary splits)";
  } else {
    out << "the input's circumcentric dual";
  }
  out << ":";
  for (std::size_t i = 0; i < degrees_.size(); ++i) {
    const int k = degrees_[i];
    out << (i ? "," : "") << " W" << k << " = " << (galerkin(k) ? "Whitney mass M" : "diagonal star ⋆") << k;
  }
  bool any = false;
  for (int k : degrees_)
    if (input_failures(k) > 0) {
      out << (any ? ", " : "; the input's diagonal stars fail in ") << input_failures(k) << " entries of ⋆" << k
          << (definite_[static_cast<std::size_t>(k)] ? " (zero or negative)" : " (negative)");
      any = true;
    }
  return out.str();
}

}  // namespace dec
