#pragma once
// The mesh a subcommand reads: a file argument and the reader options
// every subcommand shares (--format, --triangulate, --merge-tolerance,
// --mesh, --component), and one way to read it that prints the reader's
// warnings.

#include <dec/io/mesh_io.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace dec::cli {

/// What `--component` kept (load_mesh fills it; describe_input reports it).
struct ComponentChoice {
  std::string requested;  ///< the option's value: "N" or "largest"
  Index index = 0;        ///< the component kept
  Index count = 0;        ///< connected components of the mesh as read
  Index top_simplices = 0, all_top_simplices = 0;  ///< kept, and in the mesh as read
  Index vertices = 0, all_vertices = 0;            ///< used by the kept ones, and by all
};

struct MeshInput {
  std::string path;
  io::ReadOptions options;
  std::string mesh;  // --mesh NAME or #INDEX
  std::string component;  // --component N or largest; empty: every component
  /// Filled by load_mesh when `component` is given (a result, not an
  /// option: mutable so that a const input can record what was read).
  mutable std::optional<ComponentChoice> chosen;
};

/// Adds the positional `mesh` argument and the reader options to `cmd`.
/// Without `required`, an empty path means "no file given".
void add_mesh_input(CLI::App* cmd, MeshInput& input, const std::string& description = "Mesh file",
                    bool required = true);

/// Reads the mesh; prints each of its warnings to stderr as
/// "dec: warning: FILE: ..." unless `quiet` (the JSON output has them).
/// With `input.component`, keeps only the top simplices of that connected
/// component (select_component) and records it in `input.chosen`.
Mesh load_mesh(const MeshInput& input, bool quiet = false);

/// Keeps the top simplices of one connected component of `mesh`
/// (top simplices joined through shared vertices, as
/// SimplicialComplex::vertex_components joins them), in the file's order,
/// with their labels and the label-block elements on them. `requested` is
/// "N", components numbered in the order of their first vertex in the
/// file (vertex_components' numbering, as --dirichlet component:N counts
/// them), or "largest" (the most top simplices; the lowest N of a tie).
/// The vertex rows are untouched: the file's numbering stays, and the
/// other components' vertices are rows no simplex uses, left out of the
/// complex (its input_vertex() maps back), NaN in a VTU output. Top
/// simplices are the kept ones, numbered within the component. Adds a
/// line to mesh.warnings saying what was kept.
/// @throws InputError naming the file and the count when N is out of range,
///         or naming the value when it is neither an integer nor "largest".
ComponentChoice select_component(Mesh& mesh, const std::string& requested);

/// {"file", "format", "renumbered", "warnings"} of the read, and
/// "component" when --component chose one (docs/cli-json.md).
nlohmann::json describe_input(const MeshInput& input, const Mesh& mesh);

/// Registers the optional components' formats (assimp) once.
void register_component_formats();

}  // namespace dec::cli
