#include "mesh_input.hpp"

#include <dec/error.hpp>
#include <dec/version.hpp>
#if DEC_WITH_ASSIMP
#include <dec/assimp/assimp_io.hpp>
#endif

#include <iostream>

namespace dec::cli {

void add_mesh_input(CLI::App* cmd, MeshInput& input, const std::string& description, bool required) {
  auto* mesh = cmd->add_option("mesh", input.path, description);
  if (required) mesh->required();
  cmd->add_option("--input-format", input.options.format,
                  "Format of the mesh file, overriding its extension (dec formats lists them)");
  cmd->add_flag("--triangulate", input.options.triangulate,
                "Split polygons with more than three corners into triangles by ear clipping (reported; a polygon "
                "that is not simple is an error); otherwise polygons are an error");
  cmd->add_option("--merge-tolerance", input.options.merge_tolerance,
                  "STL/assimp: also merge vertices closer than this fraction of the bounding-box diagonal "
                  "(default 0: exactly equal positions only)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--mesh", input.mesh,
                  "Files with several meshes (OBJ objects, STL solids, assimp scenes): read only the one of this "
                  "name, or #N for the N-th (0-based); default: all of them");
}

namespace {

io::ReadOptions options_of(const MeshInput& input) {
  io::ReadOptions options = input.options;
  if (!input.mesh.empty() && input.mesh[0] == '#') {
    try {
      std::size_t used = 0;
      options.mesh_index = std::stoi(input.mesh.substr(1), &used);
      if (used + 1 != input.mesh.size() || options.mesh_index < 0) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw InputError("--mesh " + input.mesh + ": #N needs a non-negative integer N");
    }
  } else {
    options.mesh_name = input.mesh;
  }
  return options;
}

}  // namespace

Mesh load_mesh(const MeshInput& input, bool quiet) {
  Mesh mesh = io::read_mesh(input.path, options_of(input));
  if (!quiet) {
    for (const std::string& warning : mesh.warnings) std::cerr << "dec: warning: " << input.path << ": " << warning << "\n";
  }
  return mesh;
}

nlohmann::json describe_input(const MeshInput& input, const Mesh& mesh) {
  return {{"file", input.path},
          {"format", input.options.format.empty() ? io::format_of(input.path) : input.options.format},
          {"renumbered", mesh.renumbered},
          {"warnings", mesh.warnings}};
}

void register_component_formats() {
#if DEC_WITH_ASSIMP
  dec::assimp::register_formats();
#endif
}

}  // namespace dec::cli
