#pragma once
// Subcommands of the `dec` program. Each registers its options on the
// CLI11 app and returns the callback that runs it; output goes to stdout
// as text or, with --json, as one JSON document (docs/cli-json.md).

#include <dec/complex.hpp>
#include <dec/mesh.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace dec::cli {

/// Version of the JSON contract in docs/cli-json.md.
constexpr const char* schema = "dec-cli/1";

/// A subcommand's result: its exit status (0 = every check passed).
using Run = std::function<int()>;

Run add_info(CLI::App& app);
Run add_generate(CLI::App& app);
Run add_demo(CLI::App& app);

/// The topology summary shared by `info` and `demo` (docs/cli-json.md,
/// "complex" object).
nlohmann::json describe_complex(const SimplicialComplex& complex);
/// Prints a JSON document, or nothing.
void print_json(const nlohmann::json& doc);

}  // namespace dec::cli
