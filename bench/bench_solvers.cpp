// Dirichlet Poisson on a Kuhn box with every solver of dec::suitesparse
// (docs/solvers.md), against the assembly of the operator in the same run.
//
//   bench_solvers [N=56] [small=16]     the table: CHOLMOD, UMFPACK, CG (IC
//                                       and diagonal) at N, all six methods
//                                       (LDLT and SPQR too) at `small`
//   bench_solvers sweep [N...]          CHOLMOD against CG over box sizes
//                                       (3D) and square grids (2D), for the
//                                       automatic rule
//
// Operator: K = d0ᵀ ⋆1 d0 on box(N, kuhn) (6N³ tetrahedra; N = 56 gives
// 1,053,696), load ⋆0 f for u = e^x sin(πy)(z − z²) (not an eigenvector
// of the stencil, so CG does real work), boundary values u on ∂. Each
// solver runs in a forked child so that its peak memory is its own.

#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include "bench_support.hpp"

#include <dec/solvers/dirichlet.hpp>

#include <dlfcn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace dec;
using namespace dec::solvers;
using Clock = std::chrono::steady_clock;
constexpr double pi = 3.14159265358979323846;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

long current_rss_bytes() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

using dec::bench::blas_in_use;

struct Problem {
  SparseMatrix K;
  std::vector<Index> boundary;
  Eigen::VectorXd load, g, exact;
  double generate_s = 0, complex_s = 0, operator_s = 0;
  long long tets = 0;
};

Problem make_problem(int n, int dimension) {
  Problem p;
  const auto t0 = Clock::now();
  const Mesh mesh = dimension == 3 ? box(n, CubeSplit::kuhn) : kuhn_grid(2, n);
  const auto t1 = Clock::now();
  const SimplicialComplex complex(mesh.simplices, mesh.vertices);
  const Eigen::VectorXi boundary = complex.boundary_simplices(0);
  const auto t2 = Clock::now();
  const Geometry geometry(complex);
  p.K = geometry.weak_laplacian(0);
  const Eigen::VectorXd star0 = geometry.hodge_star(0);
  const auto t3 = Clock::now();
  p.generate_s = seconds(t0, t1);
  p.complex_s = seconds(t1, t2);
  p.operator_s = seconds(t2, t3);
  p.tets = mesh.simplices.rows();
  p.boundary.assign(boundary.data(), boundary.data() + boundary.size());
  const PositionMatrix& x = complex.positions();
  p.exact.resize(x.rows());
  p.load.resize(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double z = dimension == 3 ? x(i, 2) : 0.5;
    const double bump = dimension == 3 ? z - z * z : 0.25;
    const double u = std::exp(x(i, 0)) * std::sin(pi * x(i, 1)) * bump;
    // −Δu: (π² − 1)u, plus 2 e^x sin(πy) from ∂z² in 3D.
    const double f = (pi * pi - 1) * u + (dimension == 3 ? 2 * std::exp(x(i, 0)) * std::sin(pi * x(i, 1)) : 0.0);
    p.exact[i] = u;
    p.load[i] = star0[i] * f;
  }
  p.g.resize(static_cast<Eigen::Index>(p.boundary.size()));
  for (std::size_t i = 0; i < p.boundary.size(); ++i) p.g[static_cast<Eigen::Index>(i)] = p.exact[p.boundary[i]];
  return p;
}

struct Run {
  bool ok = false;
  char message[240] = {};
  double setup_s = 0, factor_s = 0, solve_s = 0, residual = 0, error = 0;
  long long unknowns = 0, nnz_A = 0, nnz_factor = 0;
  int iterations = 0;
  Method chosen = Method::automatic;
  long memory = 0;  // peak RSS above the RSS at fork
};

// One solver in a forked child: elimination + factor + one solve.
Run run(const Problem& p, const SolverOptions& options) {
  int fds[2];
  if (pipe(fds) != 0) std::exit(2);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Run r{};
    const long base = current_rss_bytes();
    try {
      DirichletOptions d;
      d.solver = options;
      const auto t0 = Clock::now();
      DirichletProblem problem(p.K, p.boundary, d);
      const auto t1 = Clock::now();
      const Eigen::VectorXd x = problem.solve(p.load, p.g);
      const SolveReport& report = problem.report();
      r.factor_s = report.factor_seconds;
      r.setup_s = seconds(t0, t1) - report.factor_seconds;
      r.solve_s = report.solve_seconds;
      r.residual = report.relative_residual;
      r.unknowns = report.rows;
      r.nnz_A = report.nnz_A;
      r.nnz_factor = report.nnz_factor;
      r.iterations = report.iterations;
      r.chosen = report.method;
      r.error = (x - p.exact).lpNorm<Eigen::Infinity>() / p.exact.lpNorm<Eigen::Infinity>();
      r.ok = true;
    } catch (const std::exception& e) {
      std::snprintf(r.message, sizeof r.message, "%s", e.what());
    }
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    r.memory = u.ru_maxrss * 1024L - base;
    if (write(fds[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::_Exit(4);
    std::_Exit(0);
  }
  close(fds[1]);
  Run r{};
  if (read(fds[0], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::snprintf(r.message, sizeof r.message, "child died");
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

SolverOptions method(Method m, Preconditioner pre = Preconditioner::diagonal) {
  SolverOptions o;
  o.method = m;
  o.preconditioner = pre;
  return o;
}

std::string name(const SolverOptions& o) {
  if (o.method != Method::cg) return to_string(o.method);
  return o.preconditioner == Preconditioner::diagonal ? "cg+diagonal" : "cg+ic";
}

void table(int n, const std::vector<SolverOptions>& methods) {
  const Problem p = make_problem(n, 3);
  const double assembly = p.complex_s + p.operator_s;
  std::printf("\nbox(%d, kuhn): %lld tetrahedra, %lld vertices, %zu boundary\n", n, p.tets,
              static_cast<long long>(p.K.rows()), p.boundary.size());
  std::printf("  generate %.2f s; assembly %.2f s (complex + boundary %.2f s, ⋆ and K = d0ᵀ⋆1d0 %.2f s)\n",
              p.generate_s, assembly, p.complex_s, p.operator_s);
  std::printf("  %-12s %9s %8s %8s %8s %10s %7s %6s %9s %9s %8s %11s\n", "method", "unknowns", "elim s", "factor s",
              "solve s", "nnz(fact)", "fill", "iters", "residual", "max err", "MB", "(f+s)/asm");
  double fastest = 0;
  std::vector<Run> runs;
  for (const SolverOptions& o : methods) {
    const Run r = run(p, o);
    runs.push_back(r);
    if (!r.ok) {
      std::printf("  %-12s failed: %s\n", name(o).c_str(), r.message);
      continue;
    }
    const double total = r.factor_s + r.solve_s;
    if (o.method != Method::automatic && (fastest == 0 || total < fastest)) fastest = total;
    const std::string label = o.method == Method::automatic ? std::string("auto→") + to_string(r.chosen) : name(o);
    std::printf("  %-12s %9lld %8.3f %8.3f %8.3f %10lld %7.2f %6d %9.1e %9.2e %8.0f %11.2f\n", label.c_str(),
                r.unknowns, r.setup_s, r.factor_s, r.solve_s, r.nnz_factor,
                static_cast<double>(r.nnz_factor) / static_cast<double>(r.nnz_A), r.iterations, r.residual, r.error,
                static_cast<double>(r.memory) / 1e6, total / assembly);
    std::fflush(stdout);
  }
  std::printf("  assembly / fastest (factor + solve): %.2f\n", fastest > 0 ? assembly / fastest : 0.0);
}

void sweep(const std::vector<int>& sizes) {
  const std::vector<SolverOptions> methods = {method(Method::cholmod), method(Method::cg, Preconditioner::diagonal),
                                              method(Method::cg, Preconditioner::incomplete_cholesky)};
  std::printf("%-4s %6s %9s %8s | %s\n", "dim", "N", "unknowns", "nnz/row", "factor+solve s: cholmod  cg+diag  cg+ic");
  for (int dimension : {3, 2})
    for (int n : sizes) {
      const int cells = dimension == 3 ? n : n * n / 8;  // 2D grids with comparable unknowns: (N²/8)² ~ N³
      if (dimension == 2 && cells < 8) continue;
      const Problem p = make_problem(cells, dimension);
      std::printf("%-4d %6d", dimension, cells);
      bool first = true;
      for (const SolverOptions& o : methods) {
        const Run r = run(p, o);
        if (first) {
          std::printf(" %9lld %8.1f |", r.unknowns, static_cast<double>(r.nnz_A) / static_cast<double>(r.unknowns));
          first = false;
        }
        if (r.ok)
          std::printf(" %8.3f", r.factor_s + r.solve_s);
        else
          std::printf(" %8s", "fail");
        std::fflush(stdout);
      }
      std::printf("\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_solvers [N=56 (1..400)] [SMALL=16 (1..400)] | bench_solvers "
                                              "sweep [N (1..400)]...");
  if (argc > 1 && std::strcmp(argv[1], "sweep") == 0) {
    std::vector<int> sizes;
    for (int i = 2; i < argc; ++i) sizes.push_back(static_cast<int>(args.integer(i, 0, 1, 400)));
    if (sizes.empty()) sizes = {8, 12, 16, 24, 32, 40};
    std::printf("BLAS:\n%s", blas_in_use().c_str());
    sweep(sizes);
    return 0;
  }
  args.at_most(2);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int small = static_cast<int>(args.integer(2, 16, 1, 400));
  std::printf("BLAS:\n%s", blas_in_use().c_str());
  table(small, {method(Method::automatic), method(Method::cholmod), method(Method::umfpack), method(Method::ldlt), method(Method::spqr),
                method(Method::cg, Preconditioner::incomplete_cholesky), method(Method::cg, Preconditioner::diagonal)});
  if (n > 0)
    table(n, {method(Method::automatic), method(Method::cholmod), method(Method::umfpack), method(Method::cg, Preconditioner::incomplete_cholesky),
              method(Method::cg, Preconditioner::diagonal)});
  return 0;
}
