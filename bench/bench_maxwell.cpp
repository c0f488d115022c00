// The Maxwell demos of dec::suitesparse (docs/maxwell.md) at scale: the
// cavity resonances on ~10⁵ tetrahedra and the leapfrog on ~10⁶, the
// leapfrog's memory bandwidth against a STREAM-like triad measured in the
// same run.
//
//   bench_maxwell [cavity=26] [time=55] [steps=200] [galerkin_limit_s=120]
//                 (cavity = 0 or time = 0 skips that part)
//
// 1. Cavity: box(cavity, kuhn) (6·26³ = 105,456 tetrahedra), the first 12
//    modes with the diagonal star (condensed: Yee's scheme) against the
//    exact unit cube π²(m²+n²+p²) (2π² ×3, 3π² ×2, 5π² ×6, 6π² ...), with
//    cavity_modes' own timings and its inertia check (12 modes cut the
//    6π² sextet: cavity_modes computes on past it to place the shift in a
//    gap). Then the Galerkin
//    (Whitney) star on the same mesh if it finishes within
//    galerkin_limit_s, else on box(16). Each cavity runs in a forked child
//    (its own peak memory; the Galerkin one is stopped at the limit).
// 2. Time domain: box(time, kuhn) (6·55³ = 998,250 tetrahedra), condensed
//    system, stability_bound(system, 0) (no factorisation: the Gershgorin
//    certificate), Δt = 0.9 Δt_max, b = C a for a random a, e = 0; 20
//    warm-up steps, then 5 rounds of `steps` MaxwellLeapfrog::step (with
//    the thread's CPU/wall, < 1 when it was descheduled, and the staggered
//    energy before and after). Bandwidth = bytes_per_step() × steps/s.
// 3. Baseline, interleaved with the leapfrog rounds (both see the same
//    machine load; the ratio is also taken round by round): a[i] = b[i] +
//    s·c[i] on three 2·10⁷-double arrays (480 MB), 1 thread and 2 threads
//    (std::thread, one half each), counted 3×8 B per element (STREAM; the
//    ratio uses this) and 4×8 B (with the write-allocate read of a); a
//    read-only sum as context.
// 4. The library step on 2 threads (MaxwellLeapfrog::set_threads(2))
//    against the 2-thread triad, interleaved the same way.
// The machine is shared: repeat runs and compare ranges. What was tried
// to speed the step up (kernel variants, reorderings, float values) and
// measured is in docs/maxwell.md, "Speed".

#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include "bench_support.hpp"

#include <dec/solvers/maxwell.hpp>

#include <dlfcn.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace dec;
using namespace dec::solvers;
using Clock = std::chrono::steady_clock;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
constexpr double pi = 3.14159265358979323846;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
double since(Clock::time_point a) { return seconds(a, Clock::now()); }
// CPU time of the calling thread: CPU/wall < 1 means it was descheduled.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

long peak_rss_kb(int who = RUSAGE_SELF) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_maxrss;
}

using dec::bench::blas_in_use;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double maximum(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Two threads for a region: f(0) here, f(1) on a new thread.
void parallel2(const std::function<void(int)>& f) {
  std::thread other(f, 1);
  f(0);
  other.join();
}

// --- 1. cavity ----------------------------------------------------------

constexpr int kModes = 12;
// π²(m²+n²+p²) of the unit cube: 2π² ×3, 3π² ×2, 5π² ×6, 6π² (first of 6).
const double kExact[kModes] = {2, 2, 2, 3, 3, 5, 5, 5, 5, 5, 5, 6};

struct CavityRun {  // POD: crosses the pipe from the child
  bool ok = false;
  char message[400] = {};
  int n = 0;
  long long tets = 0, unknowns = 0, condensed = 0, removed = 0, curl_faces = 0, nnz_stiffness = 0, null_space = 0;
  double mesh_s = 0, complex_geometry_s = 0, system_s = 0;
  double projector_s = 0, factor_s = 0, solve_s = 0, eigen_total_s = 0, modes_total_s = 0, end_to_end_s = 0;
  long long nnz_factor = 0, operator_applications = 0;
  int iterations = 0, deflation_rounds = 0;
  bool verified = false;
  double omega2[kModes] = {}, residual[kModes] = {}, divergence_max = 0;
  bool inertia_done = false, inertia_passed = false;
  double inertia_s = 0, inertia_shift = 0;
  long long inertia_nnz = 0, inertia_negative = 0, inertia_computed_below = 0;
  char inertia_note[200] = {};
  long peak_kb = 0;
};

CavityRun cavity(int n, InnerProduct star) {
  CavityRun r;
  r.n = n;
  const auto t0 = Clock::now();
  const Mesh mesh = box(n, CubeSplit::kuhn);
  const auto t1 = Clock::now();
  const SimplicialComplex complex = mesh.complex();
  const Geometry geometry(complex);
  const auto t2 = Clock::now();
  MaxwellOptions options;
  options.star = star;
  const MaxwellSystem system = maxwell_system(geometry, options);
  const auto t3 = Clock::now();
  const CavityModes modes = cavity_modes(system, kModes);
  const auto t4 = Clock::now();
  r.tets = mesh.simplices.rows();
  r.mesh_s = seconds(t0, t1);
  r.complex_geometry_s = seconds(t1, t2);
  r.system_s = seconds(t2, t3);
  r.end_to_end_s = seconds(t0, t4);
  r.unknowns = system.unknowns.size();
  r.condensed = system.condensed.size();
  r.removed = system.removed.size();
  r.curl_faces = system.curl_faces.size();
  r.nnz_stiffness = system.stiffness.nonZeros();
  r.null_space = system.null_space_dimension();
  r.projector_s = modes.projector_seconds;
  r.factor_s = modes.eigen.factor_seconds;
  r.solve_s = modes.eigen.solve_seconds;
  r.eigen_total_s = modes.eigen.total_seconds;
  r.modes_total_s = modes.total_seconds;
  r.nnz_factor = modes.eigen.factorization.nnz_factor;
  r.operator_applications = modes.eigen.operator_applications;
  r.iterations = modes.eigen.iterations;
  r.deflation_rounds = modes.eigen.deflation_rounds;
  r.verified = modes.eigen.verified;
  for (int i = 0; i < kModes; ++i) {
    r.omega2[i] = modes.omega2[i];
    r.residual[i] = modes.relative_residuals[i];
  }
  r.divergence_max = modes.divergence.maxCoeff();
  r.inertia_done = modes.inertia.done;
  r.inertia_passed = modes.inertia.passed();
  r.inertia_s = modes.inertia.seconds;
  r.inertia_shift = modes.inertia.shift;
  r.inertia_nnz = modes.inertia.nnz_factor;
  r.inertia_negative = modes.inertia.negative;
  r.inertia_computed_below = modes.inertia.computed_below;
  std::snprintf(r.inertia_note, sizeof r.inertia_note, "%s", modes.inertia.note.c_str());
  r.ok = true;
  return r;
}

// Runs cavity(n, star) in a forked child; stops it (SIGKILL to its pid)
// after `limit_s`. timed_out tells the caller.
CavityRun cavity_in_child(int n, InnerProduct star, double limit_s, bool& timed_out) {
  timed_out = false;
  int fds[2];
  if (pipe(fds) != 0) std::exit(2);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    CavityRun r;
    try {
      r = cavity(n, star);
    } catch (const std::exception& e) {
      r.ok = false;
      std::snprintf(r.message, sizeof r.message, "%s", e.what());
    }
    r.peak_kb = peak_rss_kb();
    if (write(fds[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::_Exit(4);
    std::_Exit(0);
  }
  close(fds[1]);
  CavityRun r;
  pollfd p{fds[0], POLLIN, 0};
  const int ready = poll(&p, 1, static_cast<int>(limit_s * 1000));
  if (ready <= 0) {
    timed_out = true;
    kill(pid, SIGKILL);
    std::snprintf(r.message, sizeof r.message, "stopped after %.0f s", limit_s);
  } else {
    std::size_t got = 0;
    auto* bytes = reinterpret_cast<char*>(&r);
    while (got < sizeof r) {
      const ssize_t k = read(fds[0], bytes + got, sizeof r - got);
      if (k <= 0) break;
      got += static_cast<std::size_t>(k);
    }
    if (got != sizeof r) {
      r = CavityRun{};
      std::snprintf(r.message, sizeof r.message, "child died");
    }
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

void print_cavity(const CavityRun& r, const char* star) {
  if (!r.ok) {
    std::printf("  %s star, box(%d): failed: %s\n", star, r.n, r.message);
    return;
  }
  std::printf("  %s star, box(%d, kuhn): %lld tetrahedra; %lld unknowns (%lld condensed, %lld removed edges), "
              "%lld curl faces, nnz(S) %lld, null space %lld\n",
              star, r.n, r.tets, r.unknowns, r.condensed, r.removed, r.curl_faces, r.nnz_stiffness, r.null_space);
  std::printf("    mesh %.2f s, complex+geometry %.2f s, maxwell_system %.2f s\n", r.mesh_s, r.complex_geometry_s,
              r.system_s);
  std::printf("    cavity_modes %.2f s: projector (GᵀMG) %.2f s, Lanczos %.2f s (factor %.2f s, nnz(L) %lld; "
              "solves %.2f s, %lld applications, %d restarts, %d deflation rounds, verified %s)\n",
              r.modes_total_s, r.projector_s, r.eigen_total_s, r.factor_s, r.nnz_factor, r.solve_s,
              r.operator_applications, r.iterations, r.deflation_rounds, r.verified ? "yes" : "no");
  std::printf("    inertia check: %s, %.2f s, nnz(LDLᵀ) %lld, σ = %.4f, %lld negative = null space + %lld, "
              "computed below σ %lld%s%s\n",
              r.inertia_done ? (r.inertia_passed ? "passed" : "FAILED") : "not done", r.inertia_s, r.inertia_nnz,
              r.inertia_shift, r.inertia_negative, r.inertia_negative - r.null_space, r.inertia_computed_below,
              r.inertia_note[0] ? "; " : "", r.inertia_note);
  std::printf("    end to end (mesh → %d modes) %.2f s; peak RSS of the run %.0f MB\n", kModes, r.end_to_end_s,
              static_cast<double>(r.peak_kb) / 1024);
  std::printf("    %4s %12s %14s %10s %10s\n", "mode", "ω²", "exact π²·k", "rel err", "residual");
  double worst = 0;
  for (int i = 0; i < kModes; ++i) {
    const double exact = pi * pi * kExact[i];
    const double error = (r.omega2[i] - exact) / exact;
    worst = std::max(worst, std::abs(error));
    std::printf("    %4d %12.6f %9.5f (%gπ²) %+10.3e %10.1e\n", i + 1, r.omega2[i], exact, kExact[i], error,
                r.residual[i]);
  }
  std::printf("    max |rel err| %.3e; max relative divergence %.1e\n", worst, r.divergence_max);
}

// --- 3. triad -----------------------------------------------------------

__attribute__((noinline)) void triad(double* __restrict a, const double* __restrict b, const double* __restrict c,
                                     double s, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) a[i] = b[i] + s * c[i];
}
// Context only (not the baseline): read-only, Σ b[i] + c[i], 2×8 B per element.
__attribute__((noinline)) double read_sum(const double* __restrict b, const double* __restrict c, std::size_t n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += b[i] + c[i];
    s1 += b[i + 1] + c[i + 1];
    s2 += b[i + 2] + c[i + 2];
    s3 += b[i + 3] + c[i + 3];
  }
  for (; i < n; ++i) s0 += b[i] + c[i];
  return s0 + s1 + s2 + s3;
}

struct Triad {
  std::size_t n;
  std::vector<double> a, b, c;
  std::vector<double> one_thread, two_threads;  // GB/s, 3×8 B per element
  std::vector<double> read_only, cpu_fraction;  // GB/s at 2×8 B; 1-thread triad CPU/wall
  double sink = 0;
  explicit Triad(std::size_t size) : n(size), a(size), b(size), c(size) {
    for (std::size_t i = 0; i < n; ++i) {  // touch every page
      a[i] = 0;
      b[i] = 1.0 + 1e-9 * static_cast<double>(i % 1000);
      c[i] = 2.0;
    }
  }
  double bytes() const { return 24.0 * static_cast<double>(n); }
  void read_pass() {
    const auto t0 = Clock::now();
    sink += read_sum(b.data(), c.data(), n);
    read_only.push_back(16.0 * static_cast<double>(n) / since(t0) / 1e9);
  }
  void pass(int threads) {
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = Clock::now();
    if (threads == 1) {
      triad(a.data(), b.data(), c.data(), 0.5, 0, n);
    } else {
      parallel2([&](int t) { triad(a.data(), b.data(), c.data(), 0.5, t == 0 ? 0 : n / 2, t == 0 ? n / 2 : n); });
    }
    const double s = since(t0);
    (threads == 1 ? one_thread : two_threads).push_back(bytes() / s / 1e9);
    if (threads == 1) cpu_fraction.push_back((thread_cpu_seconds() - cpu0) / s);
  }
  double checksum() const { return a[0] + a[n / 2] + a[n - 1]; }
};

}  // namespace

int main(int argc, char** argv) {
  const auto program_start = Clock::now();
  const dec::bench::Arguments args(argc, argv,
                                  "bench_maxwell [CAVITY_N=26 (0..200, 0 skips)] [TIME_N=55 (0..400, 0 skips)] "
                                  "[STEPS=200 (1..10000000)] [GALERKIN_LIMIT_S=120 (0..1e6)]");
  args.at_most(4);
  const int cavity_n = static_cast<int>(args.integer(1, 26, 0, 200));
  const int time_n = static_cast<int>(args.integer(2, 55, 0, 400));
  const int steps = static_cast<int>(args.integer(3, 200, 1, 10000000));
  const double galerkin_limit = args.number(4, 120, 0, 1e6);
  const int warmup = 20, rounds = 5;
  const std::size_t triad_n = 20000000;
  std::printf("BLAS:\n%s", blas_in_use().c_str());

  // --- 1. cavity --------------------------------------------------------
  if (cavity_n > 0) {
    std::printf("\n1. Cavity: the first %d modes of the unit PEC cube (each run in a forked child)\n", kModes);
    bool timed_out = false;
    const CavityRun diagonal = cavity_in_child(cavity_n, InnerProduct::diagonal, 1e6, timed_out);
    print_cavity(diagonal, "diagonal");
    const auto galerkin_start = Clock::now();
    CavityRun galerkin = cavity_in_child(cavity_n, InnerProduct::galerkin, galerkin_limit, timed_out);
    if (timed_out) {
      std::printf("  galerkin star, box(%d): did not finish within %.0f s (stopped after %.0f s); on box(16) "
                  "instead:\n",
                  cavity_n, galerkin_limit, since(galerkin_start));
      galerkin = cavity_in_child(16, InnerProduct::galerkin, 1e6, timed_out);
    }
    print_cavity(galerkin, "galerkin");
    std::fflush(stdout);
  }
  if (time_n <= 0) {
    std::printf("\npeak RSS of this process %.0f MB; total run time %.1f s\n",
                static_cast<double>(peak_rss_kb()) / 1024, since(program_start));
    return 0;
  }

  // --- 2. time domain: assembly -------------------------------------------
  std::printf("\n2. Time domain: box(%d, kuhn), condensed diagonal-star system\n", time_n);
  const auto t0 = Clock::now();
  Mesh mesh = box(time_n, CubeSplit::kuhn);
  const long long tets = mesh.simplices.rows();
  const auto t1 = Clock::now();
  auto complex = std::make_unique<SimplicialComplex>(mesh.complex());
  mesh = Mesh{};
  auto geometry = std::make_unique<Geometry>(*complex);
  const auto t2 = Clock::now();
  const MaxwellSystem system = maxwell_system(*geometry);
  const auto t3 = Clock::now();
  geometry.reset();
  complex.reset();
  const long peak_after_assembly = peak_rss_kb();
  const auto t4 = Clock::now();
  const StabilityBound bound = stability_bound(system, 0);
  const auto t5 = Clock::now();
  const double dt = 0.9 * bound.dt_max();
  MaxwellLeapfrog leapfrog(system, dt);
  const auto t6 = Clock::now();
  const Index P = system.unknowns.size(), F = system.curl_faces.size();
  std::printf("  %lld tetrahedra; %d unknowns (%d condensed, %d removed edges), %d curl faces, nnz(C) %lld "
              "(%.2f per face)\n",
              tets, P, static_cast<int>(system.condensed.size()), static_cast<int>(system.removed.size()), F,
              static_cast<long long>(system.curl.nonZeros()), static_cast<double>(system.curl.nonZeros()) / F);
  std::printf("  mesh %.2f s, complex+geometry %.2f s, maxwell_system %.2f s; "
              "peak RSS so far %.0f MB\n",
              seconds(t0, t1), seconds(t1, t2), seconds(t2, t3),
              static_cast<double>(peak_after_assembly) / 1024);
  std::printf("  stability_bound(system, 0): %.2f s, certificate %s, λ_max ≤ %.6g (Ritz %.6g, residual %.2g, "
              "Gershgorin %.6g), Δt_max %.6g; Δt = 0.9 Δt_max = %.6g\n",
              seconds(t4, t5), bound.certificate.c_str(), bound.upper_bound, bound.ritz_value, bound.residual,
              bound.gershgorin, bound.dt_max(), dt);
  const double constructor_s = seconds(t5, t6);
  std::printf("  MaxwellLeapfrog constructor %.2f s; bytes_per_step() %.1f MB\n", constructor_s,
              leapfrog.bytes_per_step() / 1e6);

  std::mt19937_64 random(12345);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::VectorXd a(P);
  for (Index i = 0; i < P; ++i) a[i] = uniform(random);
  leapfrog.set_state(Eigen::VectorXd::Zero(P), system.curl * a);
  const double energy0 = leapfrog.naive_energy();
  const double staggered0 = leapfrog.step_with_energy();  // the first warm-up step
  leapfrog.step(warmup - 1);

  // --- 3. triad, interleaved with the leapfrog rounds -----------------------
  Triad stream(triad_n);
  stream.pass(1);
  stream.pass(2);  // warm-up passes, not counted
  stream.one_thread.clear();
  stream.two_threads.clear();
  const int passes = 3;
  const double bytes = leapfrog.bytes_per_step();
  std::vector<double> leapfrog_per_step, round_ratio, round_ratio2, leapfrog_cpu;
  for (int r = 0; r < rounds; ++r) {
    for (int k = 0; k < passes; ++k) stream.pass(1);
    for (int k = 0; k < passes; ++k) stream.pass(2);
    stream.read_pass();
    const double cpu0 = thread_cpu_seconds();
    const auto s0 = Clock::now();
    leapfrog.step(steps);
    const double wall = since(s0);
    leapfrog_per_step.push_back(wall / steps);
    leapfrog_cpu.push_back((thread_cpu_seconds() - cpu0) / wall);
    const double gbs = bytes / leapfrog_per_step.back() / 1e9;
    round_ratio.push_back(gbs / median({stream.one_thread.end() - passes, stream.one_thread.end()}));
    round_ratio2.push_back(gbs / median({stream.two_threads.end() - passes, stream.two_threads.end()}));
  }
  const double energy1 = leapfrog.naive_energy();
  const double staggered1 = leapfrog.step_with_energy();
  const double step_med = median(leapfrog_per_step), step_best = minimum(leapfrog_per_step);
  const double triad1_median = median(stream.one_thread), triad1_best = maximum(stream.one_thread);
  const double triad2_median = median(stream.two_threads), triad2_best = maximum(stream.two_threads);

  std::printf("\n  leapfrog: %d warm-up steps, then %d rounds of %d steps (each round after %d+%d triad passes)\n",
              warmup, rounds, steps, passes, passes);
  std::printf("    per round, steps/s:");
  for (double s : leapfrog_per_step) std::printf(" %.1f", 1 / s);
  std::printf("\n    steps/s: best %.1f, median %.1f, worst %.1f (%.2f / %.2f / %.2f ms per step)\n", 1 / step_best,
              1 / step_med, 1 / maximum(leapfrog_per_step), 1e3 * step_best, 1e3 * step_med,
              1e3 * maximum(leapfrog_per_step));
  std::printf("    bandwidth (bytes_per_step × steps/s): best %.2f GB/s, median %.2f GB/s\n", bytes / step_best / 1e9,
              bytes / step_med / 1e9);
  std::printf("    staggered energy W (conserved by the scheme) after %lld steps: W/W₀ − 1 = %.2e (W₀ = %.15g); naive energy "
              "½eᵀMe + ½bᵀ⋆2b / initial: %.4f (mixed time levels: oscillates by O(Δtω))\n",
              static_cast<long long>(leapfrog.steps_taken()), staggered1 / staggered0 - 1, staggered0, energy1 / energy0);
  std::printf("    CPU/wall of the rounds: %.3f..%.3f (1: never descheduled)\n", minimum(leapfrog_cpu),
              maximum(leapfrog_cpu));
  std::printf("\n3. Triad a = b + s·c, 3 × %zu doubles (%.0f MB), %zu passes each, GB/s at 3×8 B/element "
              "(STREAM) [4×8 B with write-allocate]\n",
              triad_n, 3 * 8.0 * triad_n / 1e6, stream.one_thread.size());
  std::printf("    1 thread : best %.2f [%.2f], median %.2f [%.2f], worst %.2f\n", triad1_best, triad1_best * 4 / 3,
              triad1_median, triad1_median * 4 / 3, minimum(stream.one_thread));
  std::printf("    2 threads: best %.2f [%.2f], median %.2f [%.2f], worst %.2f   (checksum %.3f)\n", triad2_best,
              triad2_best * 4 / 3, triad2_median, triad2_median * 4 / 3, minimum(stream.two_threads),
              stream.checksum());
  std::printf("    1-thread triad CPU/wall %.3f..%.3f; context, not the baseline: read-only Σ b+c, 1 thread, 2×8 "
              "B/element: best %.2f, median %.2f (sum %.3g)\n",
              minimum(stream.cpu_fraction), maximum(stream.cpu_fraction), maximum(stream.read_only),
              median(stream.read_only), stream.sink);
  std::printf("\n  RATIO leapfrog / 1-thread triad (3×8 B): median/median %.3f, best/best %.3f, per round",
              (bytes / step_med / 1e9) / triad1_median, (bytes / step_best / 1e9) / triad1_best);
  for (double q : round_ratio) std::printf(" %.2f", q);
  std::printf(" (median %.3f; target ≥ 0.8)\n", median(round_ratio));
  std::printf("        leapfrog (1 thread) / 2-thread triad: median/median %.3f, best/best %.3f, per round",
              (bytes / step_med / 1e9) / triad2_median, (bytes / step_best / 1e9) / triad2_best);
  for (double q : round_ratio2) std::printf(" %.2f", q);
  std::printf(" (median %.3f)\n", median(round_ratio2));
  std::fflush(stdout);

  // --- 4. the library step on two threads, against the two-thread triad ---
  // MaxwellLeapfrog::set_threads(2): each half step's rows split at half
  // the entries (bit-identical results), threads started per half step.
  leapfrog.set_threads(2);
  std::vector<double> two_per_step, two_ratio;
  const std::size_t two_first = stream.two_threads.size();
  for (int r = 0; r < rounds; ++r) {
    for (int k = 0; k < passes; ++k) stream.pass(2);
    const auto s0 = Clock::now();
    leapfrog.step(steps);
    two_per_step.push_back(since(s0) / steps);
    two_ratio.push_back(bytes / two_per_step.back() / 1e9 /
                        median({stream.two_threads.end() - passes, stream.two_threads.end()}));
  }
  const std::vector<double> two_triads(stream.two_threads.begin() + static_cast<std::ptrdiff_t>(two_first),
                                       stream.two_threads.end());
  std::printf("\n4. The library step on 2 threads (set_threads(2)), %d rounds of %d steps, each after %d 2-thread "
              "triad passes\n",
              rounds, steps, passes);
  std::printf("    steps/s: best %.1f, median %.1f (%.2f / %.2f ms per step); %.2f GB/s median; speed-up over 1 "
              "thread %.2f\n",
              1 / minimum(two_per_step), 1 / median(two_per_step), 1e3 * minimum(two_per_step),
              1e3 * median(two_per_step), bytes / median(two_per_step) / 1e9, step_med / median(two_per_step));
  std::printf("    2-thread triad in these rounds: median %.2f GB/s, best %.2f\n", median(two_triads),
              maximum(two_triads));
  std::printf("  RATIO leapfrog (2 threads) / 2-thread triad: median/median %.3f, per round",
              bytes / median(two_per_step) / 1e9 / median(two_triads));
  for (double q : two_ratio) std::printf(" %.2f", q);
  std::printf(" (median %.3f; target ≥ 0.8)\n", median(two_ratio));

  std::printf("\npeak RSS (getrusage ru_maxrss): this process %.0f MB, largest child %.0f MB (a stopped child "
              "counts); total run time %.1f s\n",
              static_cast<double>(peak_rss_kb()) / 1024, static_cast<double>(peak_rss_kb(RUSAGE_CHILDREN)) / 1024,
              since(program_start));
  return 0;
}
