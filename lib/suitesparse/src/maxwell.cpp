// The discrete Maxwell cavity: assembly with condensation of the zero-⋆1
// edges, resonances by projected shift-invert Lanczos with an inertia
// check, the certified leapfrog bound and the leapfrog itself.
// docs/maxwell.md; DEC paper (Desbrun, Hirani, Leok, Marsden 2005) §12.

#include <dec/solvers/maxwell.hpp>

#include "cholmod_views.hpp"

#include <dec/error.hpp>
#include <dec/homotopy.hpp>
#include <dec/whitney.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseCholesky.h>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>
#include <Spectra/SymGEigsSolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <thread>

namespace dec::solvers {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
using Triplets = std::vector<Eigen::Triplet<double>>;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

Eigen::VectorXd material(const SimplicialComplex& K, const Eigen::VectorXd& values, const char* name) {
  const Index T = K.num_top_simplices();
  if (values.size() == 0) return Eigen::VectorXd::Ones(T);
  if (values.size() != T) {
    std::ostringstream message;
    message << "maxwell_system: " << values.size() << " " << name << " values for " << T << " top simplices";
    throw InputError(message.str());
  }
  for (Index t = 0; t < T; ++t)
    if (!(values[t] > 0) || !std::isfinite(values[t])) {
      std::ostringstream message;
      message << "maxwell_system: the " << name << " of " << K.describe(K.dimension(), t) << " is " << values[t]
              << " (materials must be positive and finite)";
      throw InputError(message.str());
    }
  return values;
}

Eigen::VectorXi to_vector(const std::vector<int>& ids) {
  return Eigen::Map<const Eigen::VectorXi>(ids.data(), static_cast<Eigen::Index>(ids.size()));
}

double norm_inf(const SparseMatrix& A) {
  if (A.rows() == 0) return 0;
  return (A.cwiseAbs() * Eigen::VectorXd::Ones(A.cols())).maxCoeff();
}

// Rows of a sparse matrix selected by `rows` (new row i = old rows[i]),
// columns renumbered by `column` (old column → new, −1 dropped).
SparseMatrix select(const SparseMatrix& A, const std::vector<int>& row_of, const std::vector<int>& column_of,
                    Index new_rows, Index new_cols) {
  Triplets triplets;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    const int c = column_of[static_cast<std::size_t>(j)];
    if (c < 0) continue;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const int r = row_of[static_cast<std::size_t>(it.row())];
      if (r >= 0) triplets.emplace_back(r, c, it.value());
    }
  }
  SparseMatrix B(new_rows, new_cols);
  B.setFromTriplets(triplets.begin(), triplets.end());
  return B;
}

SparseMatrix diagonal_matrix(const Eigen::VectorXd& d) {
  SparseMatrix D(d.size(), d.size());
  D.reserve(Eigen::VectorXi::Ones(d.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) D.insert(i, i) = d[i];
  D.makeCompressed();
  return D;
}

}  // namespace

NegativeCavityStars negative_cavity_stars(const Geometry& geometry) {
  const SimplicialComplex& K = geometry.complex();
  NegativeCavityStars found;
  for (int k : {1, 2}) {
    if (k > K.dimension()) break;
    const Eigen::VectorXd& star = geometry.hodge_star(k);
    const auto& on_wall = K.on_boundary(k);
    const Eigen::VectorXi zero = geometry.zero_star_entries(k);
    for (Index i = 0; i < star.size(); ++i) {
      if (on_wall[i] || !(star[i] < 0) || std::binary_search(zero.data(), zero.data() + zero.size(), i)) continue;
      if (found.count++ == 0) {
        std::ostringstream example;
        example << "negative ⋆" << k << " = " << star[i] << " on " << K.describe(k, i);
        found.example = example.str();
      }
    }
  }
  return found;
}

MaxwellSystem maxwell_system(const Geometry& geometry, const MaxwellOptions& options) {
  const Clock::time_point start = Clock::now();
  const SimplicialComplex& K = geometry.complex();
  const int n = K.dimension();
  if (n != 2 && n != 3) {
    std::ostringstream message;
    message << "maxwell_system: the cavity needs a triangle (2D, E in the plane) or tetrahedral mesh, not a "
            << n << "-dimensional complex";
    throw InputError(message.str());
  }
  const Eigen::VectorXd eps = material(K, options.permittivity, "permittivity");
  const Eigen::VectorXd mu = material(K, options.permeability, "permeability");
  const Eigen::VectorXd inverse_mu = mu.cwiseInverse();
  if (K.boundary_simplices(n - 1).size() == 0)
    throw InputError("maxwell_system: the mesh has no boundary, so there is no perfectly conducting wall to close "
                     "the cavity (a closed surface or a periodic mesh is not a cavity)");
  const std::vector<Index> unclosed = K.closed_components();
  if (!unclosed.empty()) {
    const Components components = K.vertex_components();
    Index v = 0;
    while (components.label[v] != unclosed.front()) ++v;
    throw InputError("maxwell_system: the connected component of " + K.describe(0, v) +
                     " has no boundary face, so no wall closes it");
  }

  if (options.star == InnerProduct::intrinsic)
    throw InputError("maxwell_system: the intrinsic inner product is for triangle surfaces' 0- and 1-forms; the "
                     "cavity takes diagonal, galerkin or automatic");
  MaxwellSystem system;
  system.dimension = n;
  // automatic: the diagonal stars unless one of them is negative where the
  // cavity uses it (⋆1 on an unknown edge is its mass, ⋆2 on an interior
  // face its curl-curl weight), then the Whitney/Nédélec mass matrices.
  system.star = options.star != InnerProduct::automatic ? options.star
                : negative_cavity_stars(geometry).count > 0 ? InnerProduct::galerkin
                                                             : InnerProduct::diagonal;
  system.num_edges = K.num_simplices(1);
  system.num_faces = K.num_simplices(2);
  const auto& wall_edge = K.on_boundary(1);
  const auto& wall_face = K.on_boundary(2);
  const bool diagonal = system.star == InnerProduct::diagonal;

  Eigen::VectorXd star1, star2;
  double zero1 = 0, zero2 = 0;
  if (diagonal) {
    star1 = (eps.array() == 1).all() ? geometry.hodge_star(1) : geometry.weighted_hodge_star(1, eps);
    star2 = (inverse_mu.array() == 1).all() ? geometry.hodge_star(2) : geometry.weighted_hodge_star(2, inverse_mu);
    zero1 = options.zero_tolerance * star1.cwiseAbs().maxCoeff();
    zero2 = options.zero_tolerance * star2.cwiseAbs().maxCoeff();
  }

  // Faces in the curl: off the wall and, for the diagonal star, with
  // nonzero ⋆2 (a zero-⋆2 face contributes nothing to K).
  std::vector<int> face_row(static_cast<std::size_t>(system.num_faces), -1), curl_faces;
  for (Index f = 0; f < system.num_faces; ++f)
    if (!wall_face[f] && (!diagonal || std::abs(star2[f]) > zero2)) {
      face_row[static_cast<std::size_t>(f)] = static_cast<int>(curl_faces.size());
      curl_faces.push_back(f);
    }
  system.curl_faces = to_vector(curl_faces);
  const Index F = static_cast<Index>(curl_faces.size());
  const SparseMatrix d1 = K.boundary(2).transpose();  // faces × edges

  // Edge classes.
  std::vector<char> in_curl_face(static_cast<std::size_t>(system.num_edges), 0);
  for (Eigen::Index e = 0; e < d1.outerSize(); ++e)
    for (SparseMatrix::InnerIterator it(d1, e); it; ++it)
      if (face_row[static_cast<std::size_t>(it.row())] >= 0) in_curl_face[static_cast<std::size_t>(e)] = 1;
  std::vector<int> unknowns, condensed, removed, pec;
  std::vector<int> unknown_of(static_cast<std::size_t>(system.num_edges), -1),
      condensed_of(static_cast<std::size_t>(system.num_edges), -1);
  for (Index e = 0; e < system.num_edges; ++e) {
    if (wall_edge[e]) {
      pec.push_back(e);
    } else if (diagonal && std::abs(star1[e]) <= zero1) {
      if (in_curl_face[static_cast<std::size_t>(e)]) {
        condensed_of[static_cast<std::size_t>(e)] = static_cast<int>(condensed.size());
        condensed.push_back(e);
      } else {
        removed.push_back(e);
      }
    } else {
      unknown_of[static_cast<std::size_t>(e)] = static_cast<int>(unknowns.size());
      unknowns.push_back(e);
    }
  }
  system.unknowns = to_vector(unknowns);
  system.condensed = to_vector(condensed);
  system.removed = to_vector(removed);
  system.pec = to_vector(pec);
  const Index P = static_cast<Index>(unknowns.size()), Z = static_cast<Index>(condensed.size());
  if (P == 0)
    throw InputError("maxwell_system: every edge is on the wall (or has a zero ⋆1), so the cavity has no unknown; "
                     "refine the mesh");

  const SparseMatrix d1_p = select(d1, face_row, unknown_of, F, P);
  Triplets prolongation;
  for (Index j = 0; j < P; ++j) prolongation.emplace_back(unknowns[static_cast<std::size_t>(j)], j, 1.0);
  if (diagonal) {
    Eigen::VectorXd w(F);
    for (Index r = 0; r < F; ++r) w[r] = star2[curl_faces[static_cast<std::size_t>(r)]];
    system.face_mass = diagonal_matrix(w);
    Eigen::VectorXd m(P);
    for (Index j = 0; j < P; ++j) m[j] = star1[unknowns[static_cast<std::size_t>(j)]];
    system.mass = diagonal_matrix(m);
    system.negative_mass = static_cast<Index>((m.array() < 0).count());
    for (Index j = 0; j < P && system.negative_mass > 0; ++j)
      if (m[j] < 0) {
        std::ostringstream edge;
        edge << K.describe(1, unknowns[static_cast<std::size_t>(j)]) << ": ⋆1 = " << m[j];
        system.negative_mass_edge = edge.str();
        break;
      }
    system.negative_face_star = static_cast<Index>((w.array() < 0).count());
    if (Z == 0) {
      system.curl = d1_p;
    } else {
      // Static condensation of the zero-⋆1 edges, block by block of K_zz.
      const SparseMatrix d1_z = select(d1, face_row, condensed_of, F, Z);
      const SparseMatrix Kzz = SparseMatrix(d1_z.transpose()) * system.face_mass * d1_z;
      const SparseMatrix Kzp = SparseMatrix(d1_z.transpose()) * system.face_mass * d1_p;
      std::vector<int> parent(static_cast<std::size_t>(Z));
      std::iota(parent.begin(), parent.end(), 0);
      auto find = [&](int x) {
        while (parent[static_cast<std::size_t>(x)] != x)
          x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        return x;
      };
      for (Eigen::Index j = 0; j < Kzz.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(Kzz, j); it; ++it)
          if (it.row() != j && it.value() != 0) parent[static_cast<std::size_t>(find(it.row()))] = find(static_cast<int>(j));
      std::map<int, std::vector<int>> blocks;
      for (int z = 0; z < Z; ++z) blocks[find(z)].push_back(z);
      const RowMajorSparse Kzp_rows = Kzp;
      const RowMajorSparse Kzz_rows = Kzz;
      Triplets t_zp;  // −K_zz⁻¹ K_zp, Z × P
      for (const auto& [root, members] : blocks) {
        const Index s = static_cast<Index>(members.size());
        system.largest_condensed_block = std::max(system.largest_condensed_block, s);
        const int first_edge = condensed[static_cast<std::size_t>(members.front())];
        if (s > options.max_condensed_block) {
          std::ostringstream message;
          message << "maxwell_system: " << s << " zero-⋆1 edges around " << K.describe(1, first_edge)
                  << " are coupled through faces with nonzero ⋆2, more than max_condensed_block = "
                  << options.max_condensed_block << "; their condensation would fill in: use the Galerkin star";
          throw InputError(message.str());
        }
        std::map<int, int> local;
        for (Index a = 0; a < s; ++a) local[members[static_cast<std::size_t>(a)]] = static_cast<int>(a);
        Eigen::MatrixXd block = Eigen::MatrixXd::Zero(s, s);
        std::map<int, int> column;  // unknown → local column
        for (Index a = 0; a < s; ++a) {
          const int z = members[static_cast<std::size_t>(a)];
          for (RowMajorSparse::InnerIterator it(Kzz_rows, z); it; ++it) block(a, local.at(static_cast<int>(it.col()))) = it.value();
          for (RowMajorSparse::InnerIterator it(Kzp_rows, z); it; ++it)
            column.emplace(static_cast<int>(it.col()), static_cast<int>(column.size()));
        }
        Eigen::MatrixXd coupling = Eigen::MatrixXd::Zero(s, static_cast<Eigen::Index>(column.size()));
        for (Index a = 0; a < s; ++a)
          for (RowMajorSparse::InnerIterator it(Kzp_rows, members[static_cast<std::size_t>(a)]); it; ++it)
            coupling(a, column.at(static_cast<int>(it.col()))) = it.value();
        const Eigen::LLT<Eigen::MatrixXd> llt(block);
        const double scale = block.diagonal().cwiseAbs().maxCoeff();
        if (llt.info() != Eigen::Success || !(scale > 0) ||
            llt.matrixLLT().diagonal().minCoeff() <= 1e-7 * std::sqrt(scale)) {
          std::ostringstream message;
          message << "maxwell_system: the zero-⋆1 edges around " << K.describe(1, first_edge)
                  << " cannot be condensed: their block of d1ᵀ⋆2d1 is singular (the pencil is singular there)";
          throw InputError(message.str());
        }
        const Eigen::MatrixXd x = llt.solve(coupling);
        for (const auto& [unknown, c] : column)
          for (Index a = 0; a < s; ++a)
            if (x(a, c) != 0) t_zp.emplace_back(members[static_cast<std::size_t>(a)], unknown, -x(a, c));
      }
      SparseMatrix Tzp(Z, P);
      Tzp.setFromTriplets(t_zp.begin(), t_zp.end());
      system.curl = d1_p + d1_z * Tzp;
      system.curl.prune(0.0);
      for (Eigen::Index j = 0; j < Tzp.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(Tzp, j); it; ++it)
          prolongation.emplace_back(condensed[static_cast<std::size_t>(it.row())], static_cast<int>(j), it.value());
    }
  } else {
    system.curl = d1_p;
    const SparseMatrix M1 = whitney_mass_matrix(geometry, 1, eps);
    const SparseMatrix M2 = whitney_mass_matrix(geometry, 2, inverse_mu);
    system.mass = select(M1, unknown_of, unknown_of, P, P);
    system.face_mass = select(M2, face_row, face_row, F, F);
  }
  system.curl.makeCompressed();
  system.stiffness = SparseMatrix(system.curl.transpose()) * system.face_mass * system.curl;
  system.stiffness = 0.5 * (system.stiffness + SparseMatrix(system.stiffness.transpose()));
  system.prolongation.resize(system.num_edges, P);
  system.prolongation.setFromTriplets(prolongation.begin(), prolongation.end());

  const auto& wall_vertex = K.on_boundary(0);
  std::vector<int> vertex_column(static_cast<std::size_t>(K.num_vertices()), -1), interior;
  for (Index v = 0; v < K.num_vertices(); ++v)
    if (!wall_vertex[v]) {
      vertex_column[static_cast<std::size_t>(v)] = static_cast<int>(interior.size());
      interior.push_back(v);
    }
  system.interior_vertices = to_vector(interior);
  const SparseMatrix d0 = K.boundary(1).transpose();  // edges × vertices
  system.gradient = select(d0, unknown_of, vertex_column, P, static_cast<Index>(interior.size()));

  system.betti = HomotopyOperator(K).betti_numbers();
  system.harmonic_dimension = system.betti[static_cast<std::size_t>(n - 1)];
  system.build_seconds = seconds_since(start);
  return system;
}

Inertia symmetric_inertia(const SparseMatrix& A) {
  // CHOLMOD's simplicial LDLᵀ (its supernodal factorisation is LLᵀ only),
  // with its choice among AMD and METIS orderings: about 3× less fill and
  // time than Eigen's SimplicialLDLT with AMD on the 3D curl-curl
  // matrices here. D(j) is the first entry of column j of the factor.
  const Clock::time_point start = Clock::now();
  cholmod_common common{};
  cholmod_l_start(&common);
  common.print = 0;
  common.supernodal = CHOLMOD_SIMPLICIAL;
  common.final_ll = 0;
  SparseMatrix compressed;
  const SparseMatrix& B = A.isCompressed() ? A : (compressed = A, compressed.makeCompressed(), compressed);
  LongIndexCopy index(B);
  cholmod_sparse view = cholmod_view(B, index, -1);
  cholmod_factor* L = cholmod_l_analyze(&view, &common);
  const auto fail = [&](const std::string& why) {
    cholmod_l_free_factor(&L, &common);
    cholmod_l_finish(&common);
    std::ostringstream message;
    message << "symmetric_inertia: the LDLᵀ factorisation without pivoting of the " << A.rows() << " × " << A.cols()
            << " matrix " << why;
    throw SolverError(message.str());
  };
  if (!L || common.status < CHOLMOD_OK) fail("failed in its symbolic analysis");
  cholmod_l_factorize(&view, L, &common);
  if (common.status < CHOLMOD_OK || L->is_ll || L->is_super || L->minor < L->n)
    fail("met a zero pivot (the shift is an eigenvalue, or pivoting would be needed): move the shift");
  Inertia inertia;
  const auto* p = static_cast<const long*>(L->p);
  const auto* x = static_cast<const double*>(L->x);
  for (std::size_t j = 0; j < L->n; ++j) {
    const double d = x[p[j]];
    if (!std::isfinite(d)) fail("produced a non-finite pivot");
    (d < 0 ? inertia.negative : d > 0 ? inertia.positive : inertia.zero) += 1;
  }
  inertia.nnz_factor = static_cast<long long>(common.lnz);
  cholmod_l_free_factor(&L, &common);
  cholmod_l_finish(&common);
  inertia.seconds = seconds_since(start);
  return inertia;
}

namespace {

void check_positive_mass(const MaxwellSystem& system, const char* who) {
  if (!system.diagonal_mass()) return;
  const Eigen::VectorXd m = system.mass.diagonal();
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!(m[i] > 0)) {
      std::ostringstream message;
      message << who << system.negative_mass << " of the " << m.size() << " unknown edges have a negative ⋆1(ε) ("
              << (system.negative_mass_edge.empty() ? "edge " + std::to_string(system.unknowns[i])
                                                    : system.negative_mass_edge)
              << "), so the diagonal mass is not positive definite and the pencil has no guaranteed real "
                 "spectrum (the leapfrog would grow at any Δt): use the Galerkin star";
      throw InputError(message.str());
    }
}

}  // namespace

CavityModes cavity_modes(const MaxwellSystem& system, Index count, const CavityOptions& options) {
  const Clock::time_point start = Clock::now();
  const Index n = system.stiffness.rows();
  const Index gradients = system.interior_vertices.size();
  const Index h = system.harmonic_dimension;
  const Index nonzero_modes = n - system.null_space_dimension();
  if (count < 1 || count > nonzero_modes - 1) {
    std::ostringstream message;
    message << "cavity_modes: " << count << " modes asked, but the cavity has " << nonzero_modes
            << " nonzero modes (" << n << " unknown edges less " << gradients << " gradients and " << h
            << " harmonic fields), and the Lanczos run needs one more than it reports: ask for 1 to "
            << std::max<Index>(nonzero_modes - 1, 0) << " or refine the mesh";
    throw InputError(message.str());
  }
  check_positive_mass(system, "cavity_modes: ");
  CavityModes result;

  // The divergence constraint: x ← x − G (GᵀMG)⁻¹ GᵀM x, here unless an
  // external eigensolver applies it itself.
  const Clock::time_point projector_start = Clock::now();
  const SparseMatrix& G = system.gradient;
  const SparseMatrix& M = system.mass;
  const bool external = static_cast<bool>(options.eigensolver);
  EigenOptions eigen = options.eigen;
  SparseMatrix MG;
  if (external && !eigen.shift) eigen.shift = default_shift(system.stiffness, M);
  if (gradients > 0 && !external) {
    MG = M * G;
    SolverOptions projector_options;
    projector_options.method = Method::cholmod;
    projector_options.constant_kernel_tolerance = 0;  // Dirichlet: no constant kernel
    auto projector_solver = std::make_shared<LinearSolver>(projector_options);
    projector_solver->factor(SparseMatrix(G.transpose()) * MG, MatrixKind::spd);
    eigen.projector = [projector_solver, &G, &MG](Eigen::Ref<Eigen::VectorXd> x) {
      const Eigen::VectorXd potential = projector_solver->solve(MG.transpose() * x);
      x -= G * potential;
    };
  }
  result.projector_seconds = seconds_since(projector_start);
  // Past the reported modes a few more, to see where the last multiplet
  // ends (the inertia shift goes into the next gap).
  // The inertia shift needs a gap after the last reported multiplet: if
  // the computed values end inside one (12 modes of the cube cut the 6π²
  // sextet), compute more, up to 3 times.
  const Index searched = n - gradients;  // dimension of range(P)
  const Index most = nonzero_modes - 1 - count;
  Index extra = std::min<Index>(4, most);
  const bool fixed_ncv = eigen.ncv != 0;
  Index gap = -1;  // index into the nonzero values of the first one past the gap
  for (int attempt = 0;; ++attempt) {
    const Index requested = count + h + extra;
    if (!fixed_ncv) eigen.ncv = std::min<Index>(searched, std::max<Index>(2 * requested + 1, 20));
    result.eigen = external ? options.eigensolver(system.stiffness, M, G, requested, eigen)
                            : smallest_eigenpairs(system.stiffness, M, requested, eigen);
    const Eigen::VectorXd& v = result.eigen.eigenvalues;
    gap = -1;
    for (Index j = count; j < count + extra && gap < 0; ++j)
      if (v[h + j] > v[h + j - 1] * (1 + 1e-6)) gap = j;
    if (gap >= 0 || !options.inertia_check || extra >= most || attempt == 2) break;
    extra = std::min<Index>(most, extra + 8);
  }
  if (external) result.projector_seconds += result.eigen.constraint_seconds;
  const Eigen::VectorXd& values = result.eigen.eigenvalues;

  // The first h are the harmonic fields: ≈ 0 next to the first resonance.
  const double first = values[h];
  if ((h > 0 && !(std::abs(values[h - 1]) <= 1e-6 * first)) || !(first > 0)) {
    std::ostringstream message;
    message << "cavity_modes: the topology gives b_" << system.dimension - 1 << " = " << h
            << " harmonic fields (zero modes beyond the gradients), but the smallest divergence-free eigenvalues are";
    for (Index i = 0; i < std::min<Index>(h + 2, values.size()); ++i) message << ' ' << values[i];
    throw SolverError(message.str());
  }
  result.harmonic_omega2 = values.head(h);
  result.omega2 = values.segment(h, count);
  result.extra_omega2 = values.segment(h + count, extra);
  result.modes = result.eigen.eigenvectors.middleCols(h, count);
  result.relative_residuals = result.eigen.relative_residuals.segment(h, count);
  result.divergence.resize(count);
  const double G_norm = norm_inf(G);
  for (Index j = 0; j < count; ++j) {
    const Eigen::VectorXd Me = M * result.modes.col(j);
    const double denominator = G_norm * Me.norm();
    result.divergence[j] = gradients > 0 && denominator > 0 ? (G.transpose() * Me).norm() / denominator : 0;
  }

  // Sylvester: the negative eigenvalues of S − σM are those of the pencil
  // below σ, the null space included.
  CavityModes::InertiaCheck& check = result.inertia;
  check.null_space = system.null_space_dimension();
  if (!options.inertia_check) {
    check.note = "not asked";
  } else if (n > options.inertia_max_unknowns) {
    std::ostringstream note;
    note << "skipped: " << n << " unknowns > inertia_max_unknowns = " << options.inertia_max_unknowns;
    check.note = note.str();
  } else {
    const Eigen::VectorXd nonzero = values.segment(h, count + extra);
    if (gap < 0) {
      std::ostringstream note;
      note << "not done: the eigenvalue " << nonzero[count - 1] << " continues past all " << nonzero.size()
           << " computed ones, so no shift separates the reported modes from the next";
      check.note = note.str();
    } else {
      check.shift = 0.5 * (nonzero[gap - 1] + nonzero[gap]);
      check.computed_below = gap;
      const SparseMatrix shifted = system.stiffness - check.shift * M;
      const Inertia inertia = options.inertia_count ? options.inertia_count(shifted) : symmetric_inertia(shifted);
      check.method = options.inertia_method;
      check.done = true;
      check.negative = inertia.negative;
      check.seconds = inertia.seconds;
      check.nnz_factor = inertia.nnz_factor;
      if (!check.passed()) {
        std::ostringstream note;
        note << "the inertia counts " << check.counted_below() << " nonzero eigenvalues below σ = " << check.shift
             << " but " << check.computed_below << " were computed";
        check.note = note.str();
      }
    }
  }
  result.total_seconds = seconds_since(start);
  return result;
}

double StabilityBound::dt_max() const { return upper_bound > 0 ? 2 / std::sqrt(upper_bound) : 0; }

StabilityBound stability_bound(const MaxwellSystem& system, Index inertia_max_unknowns,
                               const std::function<Inertia(const SparseMatrix&)>& inertia_count) {
  const Clock::time_point start = Clock::now();
  check_positive_mass(system, "stability_bound: ");
  const SparseMatrix& S = system.stiffness;
  const SparseMatrix& M = system.mass;
  const Index n = S.rows();
  StabilityBound bound;
  constexpr int ncv_cap = 40;
  if (system.diagonal_mass()) {
    const Eigen::VectorXd scale = M.diagonal().cwiseSqrt().cwiseInverse();
    const SparseMatrix A = scale.asDiagonal() * S * scale.asDiagonal();
    bound.gershgorin = norm_inf(A);
    Eigen::VectorXd y;
    if (n <= 200) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(A)};
      bound.ritz_value = dense.eigenvalues()[n - 1];
      y = dense.eigenvectors().col(n - 1);
    } else {
      Spectra::SparseSymMatProd<double> op(A);
      Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> lanczos(op, 1, std::min<Index>(n, ncv_cap));
      lanczos.init();
      lanczos.compute(Spectra::SortRule::LargestAlge, 2000, 1e-12);
      if (lanczos.info() != Spectra::CompInfo::Successful)
        throw SolverError("stability_bound: the Lanczos run for λ_max did not converge");
      bound.ritz_value = lanczos.eigenvalues()[0];
      y = lanczos.eigenvectors().col(0);
    }
    y.normalize();
    bound.residual = (A * y - bound.ritz_value * y).norm();
    Index where = 0;
    bound.dominant_share = y.cwiseAbs2().maxCoeff(&where);  // y = M^{1/2} x: its squares are energy shares
    bound.dominant_edge = system.unknowns[where];
  } else {
    // Generalized: x M-normalised, ‖r‖_{M⁻¹} by a CHOLMOD solve.
    Eigen::VectorXd x;
    if (n <= 200) {
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(S), Eigen::MatrixXd(M)};
      bound.ritz_value = dense.eigenvalues()[n - 1];
      x = dense.eigenvectors().col(n - 1);
    } else {
      Spectra::SparseSymMatProd<double> op(S);
      Spectra::SparseCholesky<double> bop(M);
      Spectra::SymGEigsSolver<Spectra::SparseSymMatProd<double>, Spectra::SparseCholesky<double>,
                              Spectra::GEigsMode::Cholesky>
          lanczos(op, bop, 1, std::min<Index>(n, ncv_cap));
      lanczos.init();
      lanczos.compute(Spectra::SortRule::LargestAlge, 2000, 1e-12);
      if (lanczos.info() != Spectra::CompInfo::Successful)
        throw SolverError("stability_bound: the Lanczos run for λ_max did not converge");
      bound.ritz_value = lanczos.eigenvalues()[0];
      x = lanczos.eigenvectors().col(0);
    }
    x /= std::sqrt(x.dot(M * x));
    const Eigen::VectorXd r = S * x - bound.ritz_value * (M * x);
    // Energy shares x_i (M x)_i sum to 1 (they may be slightly negative off
    // the diagonal of a Galerkin mass); the largest names the edge.
    Index where = 0;
    bound.dominant_share = x.cwiseProduct(M * x).maxCoeff(&where);
    bound.dominant_edge = system.unknowns[where];
    SolverOptions cholmod;
    cholmod.method = Method::cholmod;
    cholmod.constant_kernel_tolerance = 0;
    LinearSolver solver(cholmod);
    solver.factor(M, MatrixKind::spd);
    bound.residual = std::sqrt(std::max(0.0, r.dot(solver.solve(r))));
  }
  const double tau = bound.ritz_value + bound.residual + 1e-9 * std::abs(bound.ritz_value);
  bool certified = false;
  if (n <= inertia_max_unknowns) {
    const SparseMatrix shifted = S - tau * M;
    const Inertia inertia = inertia_count ? inertia_count(shifted) : symmetric_inertia(shifted);
    certified = inertia.positive == 0 && inertia.zero == 0;
  }
  if (certified) {
    bound.upper_bound = tau;
    bound.certificate = "inertia";
  } else if (system.diagonal_mass()) {
    bound.upper_bound = bound.gershgorin;
    bound.certificate = "gershgorin";
  } else {
    std::ostringstream message;
    message << "stability_bound: the Ritz bound " << tau << " could not be certified by an inertia count ("
            << (n <= inertia_max_unknowns ? "an eigenvalue lies above it" : "too many unknowns")
            << ") and the Galerkin mass has no Gershgorin bound";
    throw SolverError(message.str());
  }
  bound.seconds = seconds_since(start);
  return bound;
}

// --- leapfrog ---------------------------------------------------------------

namespace {

// A CSR matrix with int indices, for the fused leapfrog loops.
struct Csr {
  std::vector<int> start, column;
  std::vector<double> value;
  explicit Csr(const SparseMatrix& A) {
    RowMajorSparse R = A;
    R.makeCompressed();
    start.assign(R.outerIndexPtr(), R.outerIndexPtr() + R.rows() + 1);
    column.assign(R.innerIndexPtr(), R.innerIndexPtr() + R.nonZeros());
    value.assign(R.valuePtr(), R.valuePtr() + R.nonZeros());
  }
  Csr() = default;
  Index rows() const { return static_cast<Index>(start.size()) - 1; }
  // y ← y + sign · A x on rows [begin, end)
  void multiply_add(const double* x, double* y, double sign, Index begin, Index end) const {
    for (Index i = begin; i < end; ++i) {
      double sum = 0;
      for (int k = start[static_cast<std::size_t>(i)]; k < start[static_cast<std::size_t>(i) + 1]; ++k)
        sum += value[static_cast<std::size_t>(k)] * x[column[static_cast<std::size_t>(k)]];
      y[i] += sign * sum;
    }
  }
  void multiply_add(const double* x, double* y, double sign) const { multiply_add(x, y, sign, 0, rows()); }
  // Row ranges of about equal entries, one per thread.
  std::vector<Index> split(int parts) const {
    std::vector<Index> bounds{0};
    const double total = static_cast<double>(value.size());
    Index row = 0;
    for (int p = 1; p < parts; ++p) {
      const double target = total * p / parts;
      while (row < rows() && start[static_cast<std::size_t>(row)] < target) ++row;
      bounds.push_back(row);
    }
    bounds.push_back(rows());
    return bounds;
  }
  double bytes() const {
    return static_cast<double>(value.size()) * (sizeof(double) + sizeof(int)) +
           static_cast<double>(start.size()) * sizeof(int);
  }
};

}  // namespace

struct MaxwellLeapfrog::Impl {
  const MaxwellSystem* system = nullptr;
  bool diagonal = true;
  Csr dt_curl, dt_curl_adjoint;  // Δt C and Δt M⁻¹ Cᵀ ⋆2 (diagonal mass)
  Eigen::VectorXd inverse_mass;  // diagonal mass
  SparseMatrix curl, curl_adjoint;  // C and Cᵀ ⋆2 (Galerkin)
  LinearSolver mass_solver;
  int threads = 1;
  std::vector<Index> curl_rows, adjoint_rows;  // row ranges per thread

  // One half step, y ← y + sign·A x, split over the threads by rows: each
  // row's sum is the same as with one thread, so the results are too.
  void multiply_add(const Csr& A, const std::vector<Index>& ranges, const double* x, double* y, double sign) const {
    if (threads == 1) return A.multiply_add(x, y, sign);
    std::vector<std::thread> workers;
    for (int t = 1; t < threads; ++t)
      workers.emplace_back([&, t] { A.multiply_add(x, y, sign, ranges[static_cast<std::size_t>(t)], ranges[static_cast<std::size_t>(t) + 1]); });
    A.multiply_add(x, y, sign, ranges[0], ranges[1]);
    for (std::thread& w : workers) w.join();
  }
};

MaxwellLeapfrog::MaxwellLeapfrog(const MaxwellSystem& system, double dt) : impl_(std::make_unique<Impl>()), dt_(dt) {
  if (!(dt > 0) || !std::isfinite(dt)) {
    std::ostringstream message;
    message << "MaxwellLeapfrog: the time step " << dt << " must be positive and finite";
    throw InputError(message.str());
  }
  check_positive_mass(system, "MaxwellLeapfrog: ");
  Impl& impl = *impl_;
  impl.system = &system;
  impl.diagonal = system.diagonal_mass();
  const SparseMatrix adjoint = SparseMatrix(system.curl.transpose()) * system.face_mass;
  if (impl.diagonal) {
    impl.inverse_mass = system.mass.diagonal().cwiseInverse();
    impl.dt_curl = Csr(dt * system.curl);
    // A named vector: Eigen 3.4's diagonal × sparse product keeps the
    // diagonal by value in each column's iterator, so an expression there
    // is re-evaluated per column (109 s instead of 0.4 s on box(55)).
    const Eigen::VectorXd scale = dt * impl.inverse_mass;
    impl.dt_curl_adjoint = Csr(SparseMatrix(scale.asDiagonal() * adjoint));
  } else {
    impl.curl = system.curl;
    impl.curl_adjoint = adjoint;
    SolverOptions options;
    options.method = Method::cholmod;
    options.constant_kernel_tolerance = 0;
    impl.mass_solver = LinearSolver(options);
    impl.mass_solver.factor(system.mass, MatrixKind::spd);
  }
  e_ = Eigen::VectorXd::Zero(system.stiffness.rows());
  b_ = Eigen::VectorXd::Zero(system.curl.rows());
}

MaxwellLeapfrog::~MaxwellLeapfrog() = default;
MaxwellLeapfrog::MaxwellLeapfrog(MaxwellLeapfrog&&) noexcept = default;

void MaxwellLeapfrog::set_state(const Eigen::VectorXd& e, const Eigen::VectorXd& b) {
  if (e.size() != e_.size() || b.size() != b_.size()) {
    std::ostringstream message;
    message << "MaxwellLeapfrog::set_state: e has " << e.size() << " entries for " << e_.size()
            << " unknown edges, b " << b.size() << " for " << b_.size() << " curl faces";
    throw InputError(message.str());
  }
  e_ = e;
  b_ = b;
}

void MaxwellLeapfrog::step(Index count) {
  Impl& impl = *impl_;
  for (Index s = 0; s < count; ++s) {
    if (impl.diagonal) {
      impl.multiply_add(impl.dt_curl, impl.curl_rows, e_.data(), b_.data(), -1);
      impl.multiply_add(impl.dt_curl_adjoint, impl.adjoint_rows, b_.data(), e_.data(), 1);
    } else {
      b_.noalias() -= dt_ * (impl.curl * e_);
      e_ += dt_ * impl.mass_solver.solve(impl.curl_adjoint * b_);
    }
  }
  steps_ += count;
}

void MaxwellLeapfrog::set_threads(int threads) {
  if (threads < 1 || threads > 256) {
    std::ostringstream message;
    message << "MaxwellLeapfrog::set_threads: " << threads << " threads (1 to 256)";
    throw InputError(message.str());
  }
  Impl& impl = *impl_;
  impl.threads = impl.diagonal ? threads : 1;
  if (impl.diagonal) {
    impl.curl_rows = impl.dt_curl.split(impl.threads);
    impl.adjoint_rows = impl.dt_curl_adjoint.split(impl.threads);
  }
}

int MaxwellLeapfrog::threads() const { return impl_->threads; }

double MaxwellLeapfrog::step_with_energy() {
  const Eigen::VectorXd previous = e_;
  step(1);
  const MaxwellSystem& system = *impl_->system;
  return 0.5 * b_.dot(system.face_mass * b_) + 0.5 * previous.dot(system.mass * e_);
}

double MaxwellLeapfrog::naive_energy() const {
  const MaxwellSystem& system = *impl_->system;
  return 0.5 * e_.dot(system.mass * e_) + 0.5 * b_.dot(system.face_mass * b_);
}

void MaxwellLeapfrog::inject_current(const Eigen::VectorXd& j) {
  if (j.size() != e_.size()) {
    std::ostringstream message;
    message << "MaxwellLeapfrog::inject_current: " << j.size() << " entries for " << e_.size() << " unknown edges";
    throw InputError(message.str());
  }
  if (impl_->diagonal)
    e_ -= dt_ * j.cwiseProduct(impl_->inverse_mass);
  else
    e_ -= dt_ * impl_->mass_solver.solve(j);
}

double MaxwellLeapfrog::bytes_per_step() const {
  const double P = static_cast<double>(e_.size()), F = static_cast<double>(b_.size());
  // Matrices once; the first pass reads e and reads/writes b, the second
  // reads b and reads/writes e.
  return impl_->dt_curl.bytes() + impl_->dt_curl_adjoint.bytes() + 8 * (P + 2 * F) + 8 * (F + 2 * P);
}

}  // namespace dec::solvers
