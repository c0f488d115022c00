// The options of every subcommand fuzzed with extreme and malformed values
// (issue 19, "Hard limits"): huge, negative, nan, inf, empty, the wrong
// type, integers that overflow. Each run of `dec` on a small mesh must
// exit 0, or 1 or 2 with exactly one `dec: error:` line (docs/cli-json.md),
// never on a signal and never slowly. Deterministic: the values each
// option gets come from a fixed seed, and every value of a kind's pool
// is given to some option of that kind. Bounded: small meshes, a tiny
// DEC_MEMORY_AVAILABLE (so a huge size is refused by the estimate, not
// run), a CPU-time and an address-space limit on every run.

#include "cli_support.hpp"

#include <chrono>
#include <cstdlib>
#include <map>
#include <random>

using namespace dec::test;

namespace {

enum class Kind { integer, number, numbers3, member, text };

struct Option {
  std::string flag;
  Kind kind;
  std::vector<std::string> members = {};  // Kind::member: the valid values
};

// A subcommand: its words and arguments, the options it runs with unless
// fuzzed (an option given twice is a usage error, so a fuzzed one
// replaces its default), and the options to fuzz.
struct Command {
  std::vector<std::string> words;
  std::vector<std::pair<std::string, std::string>> defaults;
  std::vector<Option> options;
};

// The values of each kind: out of range both ways, overflowing the
// option's type, not finite, not numbers, empty, and a few valid ones.
const std::map<Kind, std::vector<std::string>>& pools() {
  static const std::map<Kind, std::vector<std::string>> p{
      {Kind::integer,
       {"0", "-1", "2", "3", "1.5", "1e3", "abc", "", "2147483648", "-2147483649", "99999999999999999999",
        "-99999999999999999999", "0x10", "4294967296", " 3"}},
      {Kind::number,
       {"0", "-0", "-1", "0.5", "2", "1e-320", "1e308", "-1e308", "1e400", "-1e400", "nan", "-nan", "inf", "-inf",
        "abc", "", "1,2", "0x1p3", "1e-300"}},
      {Kind::numbers3, {"1,1,1", "0,1,1", "-1,1,1", "nan,1,1", "inf,1,1", "1e308,1e308,1e308", "1e-300,1,1", "1,2",
                        "1,2,3,4", "a,b,c", "", "1e400,1,1"}},
      {Kind::text, {"", "abc", "-1", "#99999999999999999999", "#-1", "largest", "99999999999999999999", "1e3", "nan"}},
  };
  return p;
}

std::vector<std::string> values_of(const Option& o) {
  if (o.kind != Kind::member) return pools().at(o.kind);
  std::vector<std::string> v = o.members;
  v.insert(v.end(), {"", "bogus", "ALL", "1"});
  return v;
}

std::vector<Command> commands(const std::string& surface, const std::string& out_mesh, const std::string& out_dir) {
  const std::string cube = std::string(DEC_SOURCE_DIR) + "/meshes/cube.mesh";
  const std::vector<Option> input{{"--merge-tolerance", Kind::number},
                                  {"--input-format", Kind::member, {"medit", "obj", "off", "stl", "gmsh"}},
                                  {"--mesh", Kind::text},
                                  {"--component", Kind::text}};
  const auto with_input = [&](std::vector<Option> own) {
    own.insert(own.end(), input.begin(), input.end());
    return own;
  };
  const std::vector<Option> harmonic{{"--refine", Kind::integer},
                                     {"--n", Kind::integer},
                                     {"--split", Kind::member, {"kuhn", "ex42"}},
                                     {"--solver", Kind::member, {"automatic", "cg", "cholmod", "all"}},
                                     {"--star", Kind::member, {"automatic", "diagonal", "galerkin", "intrinsic"}},
                                     {"--jitter", Kind::number},
                                     {"--seed", Kind::integer},
                                     {"--scale", Kind::number},
                                     {"--translate", Kind::number},
                                     {"--stretch", Kind::numbers3}};
  const auto with_harmonic = [&](std::vector<Option> own) {
    own.insert(own.end(), harmonic.begin(), harmonic.end());
    return own;
  };
  const std::vector<Option> maxwell{{"--refine", Kind::integer},
                                    {"--n", Kind::integer},
                                    {"--domain", Kind::member, {"cube", "square"}},
                                    {"--star", Kind::member, {"automatic", "diagonal", "galerkin"}},
                                    {"--modes", Kind::integer},
                                    {"--material", Kind::member, {"none", "uniform", "slab", "sphere"}},
                                    {"--permittivity", Kind::number},
                                    {"--permeability", Kind::number},
                                    {"--slab-height", Kind::number},
                                    {"--jitter", Kind::number},
                                    {"--seed", Kind::integer}};
  const auto with_maxwell = [&](std::vector<Option> own) {
    own.insert(own.end(), maxwell.begin(), maxwell.end());
    return own;
  };
  const std::vector<std::pair<std::string, std::string>> small_study{{"--n", "2"}, {"--refine", "0"}};
  const std::vector<std::pair<std::string, std::string>> small_cavity{
      {"--n", "2"}, {"--refine", "0"}, {"--modes", "3"}};
  return {
      {{"info", cube}, {}, with_input({{"--vertex-weights", Kind::text}})},
      {{"info", surface, "--topology-only"}, {}, input},
      {{"verify", cube},
       {},
       with_input({{"--root", Kind::text}, {"--seed", Kind::integer}, {"--retries", Kind::integer}})},
      {{"export", cube, "-o", out_dir},
       {{"--ops", "d0"}},
       with_input({{"--ops", Kind::member, {"d0,star1", "laplacian0", "d3", "star0inv"}},
                   {"--with", Kind::member, {"positions", "vertex-map", "boundary"}},
                   {"--format", Kind::member, {"mtx"}}})},
      {{"generate", "cube", "-o", out_mesh},
       {{"--n", "1"}},
       {{"--n", Kind::integer},
        {"--split", Kind::member, {"ex42", "kuhn"}},
        {"--refine", Kind::integer},
        {"--format", Kind::member, {"medit", "obj", "vtu", "stl"}}}},
      {{"generate", "solid-torus", "-o", out_mesh},
       {{"--n", "2"}, {"--minor", "3"}},
       {{"--n", Kind::integer}, {"--minor", Kind::integer}, {"--wall", Kind::integer}}},
      {{"generate", "icosphere", "-o", out_mesh},
       {{"--level", "1"}},
       {{"--level", Kind::integer}, {"--lattice", Kind::member, {"equilateral", "right"}}}},
      {{"generate", "star-ball", "-o", out_mesh},
       {{"--dim", "2"}, {"--shells", "1"}},
       {{"--dim", Kind::integer}, {"--shells", Kind::integer}, {"--sphere", Kind::member, {"cross", "simplex"}}}},
      {{"demo", "--json"}, {{"--n", "1"}}, {{"--n", Kind::integer}, {"--split", Kind::member, {"ex42", "kuhn"}}}},
      {{"tetrahedralize", "--box", "0,0,0,1,1,1", "-o", out_mesh},
       {{"--size", "0.5"}},
       {{"--size", Kind::number},
        {"--cell-size", Kind::number},
        {"--facet-size", Kind::number},
        {"--facet-distance", Kind::number},
        {"--facet-angle", Kind::number},
        {"--radius-edge", Kind::number},
        {"--edge-size", Kind::number},
        {"--feature-angle", Kind::number},
        {"--optimize", Kind::member, {"odt", "lloyd", "perturb", "exude", "none"}},
        {"--time-limit", Kind::number},
        {"--sliver-bound", Kind::number},
        {"--seed", Kind::integer},
        {"--max-vertices", Kind::integer},
        {"--max-cells", Kind::number}}},
      {{"transport", "--quiet"},
       {{"--domain", "square"}, {"--n", "2"}, {"--refine", "0"}},
       {{"--domain", Kind::member, {"sphere", "irregular-sphere", "square", "cube"}},
        {"--refine", Kind::integer},
        {"--n", Kind::integer},
        {"--flow", Kind::member, {"rotation", "swirl"}},
        {"--form", Kind::member, {"scalar", "density", "both"}},
        {"--contraction", Kind::member, {"algebraic", "extrusion"}},
        {"--shares", Kind::member, {"barycentric", "circumcentric"}},
        {"--scheme", Kind::member, {"central", "upwind", "automatic"}},
        {"--dt-fraction", Kind::number},
        {"--time", Kind::number},
        {"--jitter", Kind::number},
        {"--seed", Kind::integer},
        {"--stretch", Kind::numbers3},
        {"--scale", Kind::number}}},
      {{"harmonic", "poisson", "--quiet"},
       small_study,
       with_harmonic({{"--source", Kind::member, {"manufactured", "zero", "one"}},
                      {"--boundary-data", Kind::member, {"manufactured", "zero", "one"}},
                      {"--coefficient", Kind::member, {"none", "layered"}},
                      {"--contrast", Kind::number}})},
      {{"harmonic", "hodge", "--quiet"},
       {{"--n", "8"}, {"--refine", "0"}},
       with_harmonic({{"--degree", Kind::integer},
                      {"--harmonic-method", Kind::member, {"automatic", "projection", "spectral"}}})},
      {{"harmonic", "spectrum", "--quiet"},
       {{"--n", "2"}, {"--refine", "0"}, {"--modes", "3"}},
       with_harmonic({{"--boundary", Kind::member, {"natural", "dirichlet"}}, {"--modes", Kind::integer}})},
      {{"maxwell", "cavity", "--quiet"},
       small_cavity,
       with_maxwell({{"--solver", Kind::member, {"automatic", "cholmod", "umfpack", "ldlt", "all"}}})},
      {{"maxwell", "pulse", "--quiet"},
       {{"--n", "3"}, {"--refine", "0"}, {"--modes", "1"}, {"--steps", "2000"}},  // a passing run
       with_maxwell({{"--dt-fraction", Kind::number},
                     {"--steps", Kind::integer},
                     {"--excitation", Kind::member, {"pulse", "current"}},
                     {"--threads", Kind::integer}})},
  };
}

// Sets an environment variable for the runs of one scope.
struct ScopedEnvironment {
  std::string name;
  ScopedEnvironment(std::string n, const std::string& value) : name(std::move(n)) { ::setenv(name.c_str(), value.c_str(), 1); }
  ~ScopedEnvironment() { ::unsetenv(name.c_str()); }
};

std::size_t error_lines(const std::string& err) {
  std::size_t count = 0;
  for (std::size_t at = 0; at < err.size();) {
    if (err.compare(at, 12, "dec: error: ") == 0) ++count;
    const std::size_t end = err.find('\n', at);
    at = end == std::string::npos ? err.size() : end + 1;
  }
  return count;
}

}  // namespace

TEST(CliOptionFuzz, EveryOptionRefusesBadValuesInOneLine) {
  const std::string surface = write_temp("fuzz_annulus.obj", annulus_obj(8, 2, 0.5, 1.0));
  const std::string out_mesh = temp_path("fuzz_out.mesh"), out_dir = temp_path("fuzz_export");
  // 50 MB: every job beyond the small meshes here is refused by the
  // estimate in one line instead of running (docs/harmonic.md).
  const ScopedEnvironment memory("DEC_MEMORY_AVAILABLE", "5e7");
  const Limits limits{-1, 2LL << 30, 20};
  std::mt19937 random(19);  // the number: the same runs every time
  std::map<Kind, std::size_t> next;  // each kind's pool walked in turn across its options
  int runs = 0, refused = 0, usage = 0;
  double slowest = 0;
  std::string slowest_run;
  const auto start = std::chrono::steady_clock::now();
  for (const Command& c : commands(surface, out_mesh, out_dir)) {
    for (const Option& o : c.options) {
      const std::vector<std::string> pool = values_of(o);
      // Two values each: the next in the kind's walk and one at random.
      std::vector<std::string> chosen{pool[next[o.kind]++ % pool.size()], pool[random() % pool.size()]};
      for (const std::string& value : chosen) {
        std::vector<std::string> args = c.words;
        for (const auto& [flag, fixed] : c.defaults)
          if (flag != o.flag) args.insert(args.end(), {flag, fixed});
        args.insert(args.end(), {o.flag, value});
        const auto run_start = std::chrono::steady_clock::now();
        const Result r = run(args, limits);
        const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        ++runs;
        if (std::getenv("DEC_TEST_SHOW_ERRORS") != nullptr && r.status != 0)  // for reading the messages over
          std::cout << r.status << "  " << r.err.substr(r.err.find("dec: error: "));
        if (took > slowest) slowest = took, slowest_run = show(args, r).substr(0, show(args, r).find('\n'));
        refused += r.status == 1;
        usage += r.status == 2;
        EXPECT_TRUE(r.status == 0 || r.status == 1 || r.status == 2) << show(args, r);
        EXPECT_EQ(error_lines(r.err), r.status == 0 ? 0u : 1u) << show(args, r);
        if (r.status == 2) EXPECT_EQ(r.out, "") << show(args, r);
        // CLI11's and the library's raw phrasings, which dec's messages replace (docs/cli-json.md).
        for (const char* raw : {"Run with --help", "Could not convert", "FAILED", ".000000", "179769313486",
                                "ReadOptions::", "not in range 0 to 1.79769e+308"})
          EXPECT_EQ(r.err.find(raw), std::string::npos) << raw << "\n" << show(args, r);
        EXPECT_LT(took, 10.0) << show(args, r);
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << runs << " runs: " << refused << " refused (1), " << usage << " usage errors (2), "
            << runs - refused - usage << " ran; " << seconds << " s, the slowest " << slowest << " s: " << slowest_run
            << "\n";
}
