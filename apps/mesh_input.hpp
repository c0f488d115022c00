#pragma once
// The mesh a subcommand reads: a file argument and the reader options
// every subcommand shares (--format, --triangulate, --merge-tolerance,
// --mesh), and one way to read it that prints the reader's warnings.

#include <dec/io/mesh_io.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace dec::cli {

struct MeshInput {
  std::string path;
  io::ReadOptions options;
  std::string mesh;  // --mesh NAME or #INDEX
};

/// Adds the positional `mesh` argument and the reader options to `cmd`.
/// Without `required`, an empty path means "no file given".
void add_mesh_input(CLI::App* cmd, MeshInput& input, const std::string& description = "Mesh file",
                    bool required = true);

/// Reads the mesh; prints each of its warnings to stderr as
/// "dec: warning: FILE: ..." unless `quiet` (the JSON output has them).
Mesh load_mesh(const MeshInput& input, bool quiet = false);

/// {"file", "format", "renumbered", "warnings"} of the read (docs/cli-json.md).
nlohmann::json describe_input(const MeshInput& input, const Mesh& mesh);

/// Registers the optional components' formats (assimp) once.
void register_component_formats();

}  // namespace dec::cli
