// Size bombs: a job whose memory estimate exceeds what the machine has
// (apps/resources.hpp, docs/harmonic.md "Resource limits") or whose sizes
// the index type cannot number is refused in one line, in well under a
// second, before anything is allocated: each refusal here runs under a
// 2 GiB address-space limit, so a job that started allocating would fail
// with another message. --force passes the estimate (checked where the
// next stage refuses cheaply, or on a small run with a tiny
// DEC_MEMORY_AVAILABLE).

#include "cli_support.hpp"

#include <dec/version.hpp>

#include <chrono>
#include <cstdlib>

using namespace dec::test;

namespace {

constexpr long long two_gib = 2LL << 30;

// Runs `args` under the address-space limit and expects the one-line
// refusal with `fragments`, in less than `seconds`.
void expect_fast_refusal(const std::vector<std::string>& args, const std::vector<std::string>& fragments,
                         double seconds = 2) {
  const auto start = std::chrono::steady_clock::now();
  const Result r = run(args, Limits{-1, two_gib});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "stderr lacks '" << f << "'\n" << show(args, r);
  EXPECT_LT(took, seconds) << show(args, r);
}

// Sets an environment variable for the runs of one scope.
struct ScopedEnvironment {
  std::string name;
  ScopedEnvironment(std::string n, const std::string& value) : name(std::move(n)) { ::setenv(name.c_str(), value.c_str(), 1); }
  ~ScopedEnvironment() { ::unsetenv(name.c_str()); }
};

}  // namespace

TEST(CliLimits, GenerateCubeOf1000IsRefusedByTheEstimate) {
  const std::string out = temp_path("bomb.mesh");
  expect_fast_refusal({"generate", "cube", "--n", "1000", "-o", out},
                      {"--n 1000: about ", "GB for 6.0e9 tetrahedra", "available (pass --force to try anyway)"});
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliLimits, ForcePassesTheEstimateAndTheIndexTypeStillRefuses) {
  // Past the estimate, box() counts in 64 bits and refuses before allocating.
  expect_fast_refusal({"generate", "cube", "--n", "1000", "--force", "-o", temp_path("bomb.mesh")},
                      {"box: n = 1000 gives 6,000,000,000 tetrahedra", "beyond the 2,147,483,647 the index type holds"});
  expect_fast_refusal({"generate", "icosphere", "--level", "8", "--refine", "8", "--force", "-o", temp_path("s.off")},
                      {"refine", "levels = 8 gives 85,899,345,920 triangles", "index type"});
}

TEST(CliLimits, RefinementCountsInTheEstimate) {
  expect_fast_refusal({"generate", "cube", "--n", "200", "--refine", "2", "-o", temp_path("r.mesh")},
                      {"--n 200 --refine 2: about ", "for 3.1e9 tetrahedra"});
}

TEST(CliLimits, TheMachineCanBeGivenLessMemory) {
  // DEC_MEMORY_AVAILABLE stands in for a smaller machine: a small cube is
  // refused, and passes with --force.
  const ScopedEnvironment small("DEC_MEMORY_AVAILABLE", "1000");
  const std::string out = temp_path("small.mesh");
  expect_fast_refusal({"generate", "cube", "--n", "4", "-o", out},
                      {"--n 4: about 26.9 kB for 384 tetrahedra, the machine has 1.0 kB available"});
  const Result forced = run({"generate", "cube", "--n", "4", "--force", "-o", out});
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  const ScopedEnvironment bad("DEC_MEMORY_AVAILABLE", "lots");
  expect_fast_refusal({"generate", "cube", "--n", "4", "-o", out}, {"DEC_MEMORY_AVAILABLE=lots", "number of bytes"});
}

TEST(CliLimits, DemoOf200IsRefused) {
  expect_fast_refusal({"demo", "--n", "200"}, {"--n 200: about ", "tetrahedra", "pass --force"});
}

#if DEC_WITH_SUITESPARSE
TEST(CliLimits, HarmonicPoissonOf400IsRefusedWithItsRefinements) {
  expect_fast_refusal({"harmonic", "poisson", "--n", "400"}, {"--n 400 --refine 3: about ", "for 2.0e11 tetrahedra"});
  expect_fast_refusal({"harmonic", "poisson", "--n", "400", "--refine", "8"}, {"--n 400 --refine 8", "6.4e15 tetrahedra"});
  expect_fast_refusal({"harmonic", "spectrum", "--n", "9"}, {"--n 9 --refine 3", "3.4e8 triangles"});
}

TEST(CliLimits, MaxwellAndItsForce) {
  expect_fast_refusal({"maxwell", "cavity", "--n", "200", "--refine", "6"}, {"--n 200 --refine 6: about ", "1.3e13 tetrahedra"});
  expect_fast_refusal({"maxwell", "pulse", "--n", "200", "--refine", "2"}, {"--n 200 --refine 2", "3.1e9 tetrahedra"});
  const ScopedEnvironment small("DEC_MEMORY_AVAILABLE", "1000");
  expect_fast_refusal({"maxwell", "cavity", "--n", "2", "--refine", "0"}, {"--n 2 --refine 0", "48 tetrahedra"});
  // Past the estimate the cavity's own check speaks: the mesh has too few modes.
  expect_fast_refusal({"maxwell", "cavity", "--n", "2", "--refine", "0", "--force", "--quiet"},
                      {"--modes 11: box(n=2, kuhn) has 5 nonzero cavity modes"});
  // pulse's --force (a step above the stability bound) also passes the estimate.
  const Result pulse = run({"maxwell", "pulse", "--n", "2", "--refine", "0", "--steps", "64", "--force", "--quiet"});
  EXPECT_EQ(pulse.err.find("pass --force"), std::string::npos) << pulse.err;
}

TEST(CliLimits, HarmonicForceRunsASmallJobPastATinyMachine) {
  const ScopedEnvironment small("DEC_MEMORY_AVAILABLE", "1000");
  expect_fast_refusal({"harmonic", "poisson", "--n", "2", "--refine", "0"}, {"--n 2 --refine 0", "48 tetrahedra"});
  const Result forced = run({"harmonic", "poisson", "--n", "2", "--refine", "0", "--force", "--quiet"});
  EXPECT_EQ(forced.status, 0) << forced.err;
}
#endif

TEST(CliLimits, TransportIsRefusedAtItsFinestLevel) {
  expect_fast_refusal({"transport", "--domain", "cube", "--n", "256", "--refine", "6"},
                      {"--n 256 --refine 6: about ", "2.6e13 tetrahedra"});
  const ScopedEnvironment small("DEC_MEMORY_AVAILABLE", "1000");
  expect_fast_refusal({"transport", "--n", "2", "--refine", "0"}, {"--n 2 --refine 0", "320 triangles"});
}

TEST(CliLimits, RunningOutOfMemoryIsOneLine) {
  // --force past the estimate, under a 256 MiB address space: the
  // allocation fails. Before: "dec: error: std::bad_alloc".
  const std::vector<std::string> args{"generate", "cube", "--n", "200", "--force", "-o", temp_path("oom.mesh")};
  const Result r = run(args, Limits{-1, 256LL << 20});
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: out of memory (std::bad_alloc): ", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
}
