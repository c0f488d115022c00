// `dec generate cube|solid-torus|hollow-cube ... -o FILE`.

#include "commands.hpp"

#include <dec/generators.hpp>
#include <dec/io/mesh_io.hpp>

#include <iostream>
#include <stdexcept>

namespace dec::cli {

Run add_generate(CLI::App& app) {
  auto* cmd = app.add_subcommand("generate", "Write a generated mesh; the format follows the extension");
  struct Options {
    std::string shape, output, split = "ex42";
    int n = 4, wall = -1;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("shape", o->shape, "cube | solid-torus | hollow-cube")
      ->required()
      ->check(CLI::IsMember({"cube", "solid-torus", "hollow-cube"}));
  cmd->add_option("--n", o->n, "Cubes per side of the unit box")->check(CLI::Range(1, 1000));
  cmd->add_option("--split", o->split, "How cubes are split: ex42 (Poincaré paper Example 42) or kuhn")
      ->check(CLI::IsMember({"ex42", "kuhn"}));
  auto* wall_option = cmd->add_option("--wall", o->wall,
                                      "Wall thickness in cubes for solid-torus / hollow-cube (default n/3, at least 1)")
                          ->check(CLI::Range(1, 1000));
  cmd->add_option("-o,--output", o->output, "Output file")->required();
  cmd->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
  return [=] {
    if (o->shape == "cube" && wall_option->count() > 0)
      throw std::invalid_argument("--wall applies to solid-torus and hollow-cube, not to cube");
    const CubeSplit split = parse_cube_split(o->split);
    const int wall = o->wall > 0 ? o->wall : std::max(1, o->n / 3);
    const Mesh mesh = o->shape == "cube"          ? box(o->n, split)
                      : o->shape == "solid-torus" ? solid_torus(o->n, wall, split)
                                                  : hollow_cube(o->n, wall, split);
    io::write_mesh(o->output, mesh);
    if (o->json) {
      nlohmann::json params = {{"n", o->n}, {"split", o->split}};
      if (o->shape != "cube") params["wall"] = wall;
      print_json({{"schema", schema}, {"command", "generate"}, {"shape", o->shape}, {"parameters", params},
                  {"file", o->output}, {"format", io::format_of(o->output)},
                  {"vertices", mesh.vertices.rows()}, {"simplices", mesh.simplices.rows()}});
    } else {
      std::cout << "wrote " << o->output << ": " << mesh.source << ", " << mesh.vertices.rows() << " vertices, "
                << mesh.simplices.rows() << " tetrahedra\n";
    }
    return 0;
  };
}

}  // namespace dec::cli
