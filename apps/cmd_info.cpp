// `dec info MESH`: what a mesh file holds, as a complex.

#include "commands.hpp"

#include <dec/io/mesh_io.hpp>

#include <iostream>

namespace dec::cli {

// File names need not be UTF-8: invalid bytes are replaced (U+FFFD)
// rather than failing after the work is done.
void print_json(const nlohmann::json& doc) {
  std::cout << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

nlohmann::json describe_complex(const SimplicialComplex& K) {
  nlohmann::json j;
  const int n = K.dimension();
  j["dimension"] = n;
  j["ambient_dimension"] = K.ambient_dimension();
  j["simplex_counts"] = K.simplex_counts();
  j["euler_characteristic"] = K.euler_characteristic();
  j["unused_input_vertices"] = K.num_unused_input_vertices();
  j["components"] = {{"vertex_connected", K.vertex_components().count},
                     {"facet_connected", K.top_components().count}};
  const OrientationReport& o = K.orientation();
  j["orientation"] = {{"pseudomanifold", o.pseudomanifold},
                      {"orientable", o.orientable},
                      {"non_manifold_facets", o.non_manifold_faces},
                      {"flipped", o.flipped},
                      {"message", o.message}};
  nlohmann::json b;
  std::vector<Index> counts;
  for (int k = 0; k < n; ++k) counts.push_back(static_cast<Index>(K.boundary_simplices(k).size()));
  b["simplex_counts"] = counts;
  const auto boundary = K.boundary_complex();
  b["closed"] = !boundary.has_value();
  b["euler_characteristic"] = boundary ? nlohmann::json(boundary->euler_characteristic()) : nlohmann::json();
  b["components"] = boundary ? boundary->vertex_components().count : 0;
  j["boundary"] = b;
  return j;
}

namespace {

void print_text(const std::string& path, const Mesh& mesh, const nlohmann::json& c) {
  std::cout << path << ": " << c["dimension"] << "-dimensional complex in R^" << c["ambient_dimension"] << "\n";
  std::cout << "  simplices per dimension: ";
  for (std::size_t k = 0; k < c["simplex_counts"].size(); ++k) std::cout << (k ? ", " : "") << c["simplex_counts"][k];
  std::cout << "\n  Euler characteristic: " << c["euler_characteristic"] << "\n";
  if (c["unused_input_vertices"] != 0)
    std::cout << "  warning: " << c["unused_input_vertices"] << " vertices are used by no simplex (left out)\n";
  std::cout << "  components: " << c["components"]["vertex_connected"] << " (vertex-connected), "
            << c["components"]["facet_connected"] << " (facet-connected)\n";
  std::cout << "  boundary simplices per dimension: ";
  const auto& b = c["boundary"];
  for (std::size_t k = 0; k < b["simplex_counts"].size(); ++k) std::cout << (k ? ", " : "") << b["simplex_counts"][k];
  if (b["closed"])
    std::cout << "; closed (no boundary)\n";
  else
    std::cout << "; boundary Euler characteristic " << b["euler_characteristic"] << ", " << b["components"]
              << " component(s)\n";
  std::cout << "  orientation: " << c["orientation"]["message"].get<std::string>() << "\n";
  for (const LabelBlock& block : mesh.label_blocks)
    std::cout << "  labels: " << block.simplices.rows() << " " << block.name << "\n";
}

}  // namespace

Run add_info(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Counts, Euler characteristic, boundary, components, orientation");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("mesh", *path, "Mesh file (.mesh)")->required();
  cmd->add_flag("--json", *json, "Print one JSON document (docs/cli-json.md)");
  return [=] {
    const Mesh mesh = io::read_mesh(*path);
    const SimplicialComplex K = mesh.complex();
    nlohmann::json c = describe_complex(K);
    if (*json) {
      nlohmann::json labels = nlohmann::json::array();
      for (const LabelBlock& block : mesh.label_blocks)
        labels.push_back({{"name", block.name}, {"dimension", block.dimension}, {"count", block.simplices.rows()}});
      print_json({{"schema", schema}, {"command", "info"}, {"file", *path},
                  {"format", io::format_of(*path)}, {"complex", c}, {"label_blocks", labels}});
    } else {
      print_text(*path, mesh, c);
    }
    return 0;
  };
}

}  // namespace dec::cli
