// dec::petsc on the Dirichlet Poisson problem of box(n): assembly per
// partition, CG + BoomerAMG (iterations and time per size), against the
// serial solvers of dec::solvers on the same reduced system in the same
// run (rank 0, when run on one rank): CG with the diagonal preconditioner
// and CHOLMOD.
//
//   mpirun -n P bench_petsc [n ...] [--no-serial] [--curl]
//
// --curl: curl curl E + E = f (d1ᵀ⋆2d1 + the Whitney mass) with the
// boundary edges given, by CG + hypre AMS (d0 as the discrete gradient),
// against serial diagonal CG.
//
// (default n: 26 56, i.e. 1.05·10^5 and 1.05·10^6 tetrahedra).
//
// Relative tolerance 1e-10 everywhere (PETSc: preconditioned residual).

#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/petsc.hpp>
#include <dec/solvers/dirichlet.hpp>
#include <dec/whitney.hpp>

#include "bench_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
using dec::bench::Clock;
using dec::bench::peak_rss;
using dec::bench::seconds;
}  // namespace

int main(int argc, char** argv) {
  dec::petsc::Session session(&argc, &argv);
  std::vector<int> sizes;
  bool serial = true, curl = false;
  for (int i = 1; i < argc; ++i)
    if (argv[i][0] != '-') sizes.push_back(std::atoi(argv[i]));
    else if (std::string(argv[i]) == "--no-serial") serial = false;
    else if (std::string(argv[i]) == "--curl") curl = true;
  if (sizes.empty()) sizes = {26, 56};
  const bool root = session.rank() == 0;
  if (root) std::printf("ranks %d\n", session.size());
  for (int n : sizes) {
    if (n < 2) continue;
    if (curl) {
      const dec::SimplicialComplex K = dec::box(n).complex();
      const dec::Geometry G(K);
      const dec::SparseMatrix M = dec::whitney_mass_matrix(G, 1);
      const dec::SparseMatrix A =
          dec::SparseMatrix(dec::SparseMatrix(K.coboundary(1).transpose()) * G.hodge_star_matrix(2) * K.coboundary(1)) + M;
      std::vector<dec::Index> constrained;
      for (dec::Index e = 0; e < K.num_simplices(1); ++e)
        if (K.on_boundary(1)[e]) constrained.push_back(e);
      const Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<dec::Index>(constrained.size()));
      const Eigen::VectorXd b = M * Eigen::VectorXd::Ones(K.num_simplices(1));
      const dec::petsc::Layout L(K);
      dec::petsc::SolveOptions options;
      options.preconditioner = "ams";
      const dec::petsc::SolveReport ams = dec::petsc::solve_dirichlet(L, 1, L.distribute(1, A), b, constrained, g, options);
      if (root)
        std::printf("box(%d) curl-curl + mass: %ld tetrahedra, %ld edge unknowns\n"
                    "  CG + AMS: %ld iterations, %.3f s (set-up included), relative residual %.1e, %s\n",
                    n, static_cast<long>(K.num_top_simplices()),
                    static_cast<long>(K.num_simplices(1) - static_cast<dec::Index>(constrained.size())),
                    static_cast<long>(ams.iterations), ams.seconds, ams.relative_residual, ams.reason.c_str());
      if (session.size() == 1 && serial) {
        dec::solvers::DirichletOptions o;
        o.solver.method = dec::solvers::Method::cg;
        o.solver.cg_tolerance = 1e-10;
        const auto t0 = Clock::now();
        dec::solvers::DirichletProblem problem(A, constrained, o);
        const Eigen::VectorXd x = problem.solve(b, g);
        const double s = seconds(t0);
        std::printf("  serial cg: %.3f s (ratio to CG + AMS %.2f), %d iterations, largest difference %.1e\n", s,
                    s / ams.seconds, static_cast<int>(problem.report().iterations),
                    (x - ams.x).cwiseAbs().maxCoeff() / x.cwiseAbs().maxCoeff());
      }
      continue;
    }
    const dec::SimplicialComplex K = dec::box(n).complex();
    const dec::Geometry G(K);
    std::vector<dec::Index> constrained;
    for (dec::Index v = 0; v < K.num_vertices(); ++v)
      if (K.on_boundary(0)[v]) constrained.push_back(v);
    Eigen::VectorXd g(static_cast<dec::Index>(constrained.size())), f(K.num_vertices());
    for (std::size_t i = 0; i < constrained.size(); ++i) {
      const auto p = K.positions().row(constrained[i]);
      g[static_cast<dec::Index>(i)] = std::exp(p[0]) * std::sin(M_PI * p[1]) * p[2];
    }
    for (dec::Index v = 0; v < K.num_vertices(); ++v) f[v] = 1 + K.positions()(v, 0);
    const Eigen::VectorXd b = G.hodge_star(0).cwiseProduct(f);
    // The geometry (every rank holds it whole in this first stage) apart.
    auto t0 = Clock::now();
    for (int k = 0; k <= 3; ++k) G.volume(k), G.circumcenter_barycentric(k);
    G.hodge_star(1);
    const double geometry_s = seconds(t0);
    t0 = Clock::now();
    const dec::petsc::Layout L(K);
    const double layout_s = seconds(t0);
    t0 = Clock::now();
    const dec::petsc::Assembly A(G, L);
    const dec::petsc::Matrix S = A.stiffness(0);
    const double assembly_s = seconds(t0);
    const dec::petsc::SolveReport amg = dec::petsc::solve_dirichlet(L, 0, S, b, constrained, g);
    if (root)
      std::printf("box(%d): %ld tetrahedra, %ld unknowns; geometry (whole, every rank) %.3f s, layout (PT-Scotch) %.3f s,\n"
                  "  assembly of d0^T star1 d0 (own top simplices) %.3f s\n"
                  "  CG + BoomerAMG: %ld iterations, %.3f s (set-up included), relative residual %.1e, %s\n",
                  n, static_cast<long>(K.num_top_simplices()), static_cast<long>(K.num_vertices() - constrained.size()),
                  geometry_s, layout_s, assembly_s, static_cast<long>(amg.iterations), amg.seconds, amg.relative_residual,
                  amg.reason.c_str());
    if (session.size() == 1 && serial) {
      const dec::SparseMatrix W = G.weak_laplacian(0);
      for (dec::solvers::Method method : {dec::solvers::Method::cg, dec::solvers::Method::cholmod}) {
        dec::solvers::DirichletOptions options;
        options.solver.method = method;
        options.solver.cg_tolerance = 1e-10;
        t0 = Clock::now();
        dec::solvers::DirichletProblem problem(W, constrained, options);
        const Eigen::VectorXd x = problem.solve(b, g);
        const double s = seconds(t0);
        const double difference = (x - amg.x).cwiseAbs().maxCoeff() / x.cwiseAbs().maxCoeff();
        std::printf("  serial %s: %.3f s (ratio to CG + BoomerAMG %.2f), %d iterations, largest difference %.1e\n",
                    dec::solvers::to_string(method), s, s / amg.seconds,
                    static_cast<int>(problem.report().iterations), difference);
      }
    }
    if (root) std::printf("  peak RSS of rank 0: %.0f MB\n", peak_rss() / 1048576.0);
  }
  return 0;
}
