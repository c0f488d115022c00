#pragma once
// Subcommands of the `dec` program. Each registers its options on the
// CLI11 app and returns the callback that runs it; output goes to stdout
// as text or, with --json, as one JSON document (docs/cli-json.md).

#include <dec/complex.hpp>
#include <dec/homotopy.hpp>
#include <dec/mesh.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace dec::cli {

/// Version of the JSON contract in docs/cli-json.md.
constexpr const char* schema = "dec-cli/1";

/// A subcommand's result: its exit status (0 = every check passed).
using Run = std::function<int()>;

Run add_info(CLI::App& app);
Run add_generate(CLI::App& app);
Run add_demo(CLI::App& app);
Run add_verify(CLI::App& app);
Run add_export(CLI::App& app);
/// Without the CGAL component the subcommand exists and says so.
Run add_tetrahedralize(CLI::App& app);
Run add_formats(CLI::App& app);
/// Without the SuiteSparse component the subcommand exists and says so.
Run add_harmonic(CLI::App& app);
Run add_maxwell(CLI::App& app);
Run add_transport(CLI::App& app);

/// One verified property: its name, whether it held, and the figures.
struct Check {
  std::string name;
  bool passed;
  std::string detail;
  /// False: the property does not hold for this input (e.g. Lefschetz
  /// duality on a non-manifold), so nothing was checked; reported as "n/a"
  /// (JSON "applicable": false), never as a pass, and it fails nothing.
  bool applicable = true;
};
nlohmann::json to_json(const std::vector<Check>& checks);
/// "  ok    name  (detail)" lines ("FAIL", "n/a" for the others).
void print_checks(const std::vector<Check>& checks);
void print_checks(std::ostream& out, const std::vector<Check>& checks);
/// 0 when every check passed; else 1, after one line on stderr naming
/// `source` and the first failed check: "dec: error: k.mesh: 2 of 12 checks
/// failed, the first: NAME (DETAIL)" (the report itself stays on stdout).
int exit_status(const std::string& source, const std::vector<Check>& checks);

double seconds_since(std::chrono::steady_clock::time_point start);

/// The exact identities of the combinatorial calculus: d∘d = 0 and Stokes
/// in every degree, on random integer data.
std::vector<Check> verify_calculus(const SimplicialComplex& complex, unsigned seed);

/// The homotopy operator's findings as `verify` and `demo` report them:
/// the "homotopy" JSON object (docs/cli-json.md, "verify") and the text
/// line, two views made from the operator's values.
struct HomotopyReport {
  nlohmann::json json;
  std::string summary;  ///< critical cells, Betti numbers, integral homology, contractibility, root, paths
  double matching_seconds = 0;
};
/// The homotopy operator's identities and residuals, its integral homology
/// and what it proves about contractibility: appends its checks.
/// @throws OverflowError if the torsion cannot be computed in 64 bits.
HomotopyReport verify_homotopy(const SimplicialComplex& complex, const MatchingOptions& options, unsigned seed,
                               std::vector<Check>& checks);

/// The topology summary shared by `info` and `demo` (docs/cli-json.md,
/// "complex" object).
nlohmann::json describe_complex(const SimplicialComplex& complex);
/// Prints a JSON document, or nothing.
void print_json(const nlohmann::json& doc);

}  // namespace dec::cli
