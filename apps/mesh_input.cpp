#include "mesh_input.hpp"

#include "count_text.hpp"  // lib/src
#include "option_checks.hpp"

#include <dec/error.hpp>
#include <dec/version.hpp>
#if DEC_WITH_ASSIMP
#include <dec/assimp/assimp_io.hpp>
#endif

#include <algorithm>
#include <iostream>
#include <type_traits>
#include <vector>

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
      ->check(non_negative_number);
  cmd->add_option("--mesh", input.mesh,
                  "Files with several meshes (OBJ objects, STL solids, assimp scenes): read only the one of this "
                  "name, or #N for the N-th (0-based); default: all of them");
  cmd->add_option("--component", input.component,
                  "Keep only connected component N (0-based, numbered in the order of their first vertex in the "
                  "file), or 'largest' (most elements); the vertex rows keep the file's numbering");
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

ComponentChoice select_component(Mesh& mesh, const std::string& requested) {
  const SimplicialComplex K = mesh.complex();  // the checks of a plain read, on the whole file
  const Components components = K.vertex_components();
  const IndexMatrixView top = K.simplices(K.dimension());
  std::vector<Index> size(static_cast<std::size_t>(components.count), 0);
  for (Index t = 0; t < top.rows(); ++t) ++size[static_cast<std::size_t>(components.label[top(t, 0)])];
  ComponentChoice c;
  c.requested = requested;
  c.count = components.count;
  c.all_top_simplices = top.rows();
  c.all_vertices = K.num_vertices();
  const int n = K.dimension();
  const std::string elements = n == 1 ? "edges" : n == 2 ? "triangles" : n == 3 ? "tetrahedra" : "top simplices";
  if (requested == "largest") {
    c.index = std::max_element(size.begin(), size.end()) - size.begin();
  } else {
    try {
      std::size_t used = 0;
      const long long index = std::stoll(requested, &used);
      if (used != requested.size() || index < 0) throw std::invalid_argument("");
      c.index = static_cast<Index>(std::min<long long>(index, components.count));
    } catch (const std::exception&) {
      throw InputError(mesh.source + ": --component " + requested + ": needs a component number N (0-based) or 'largest'");
    }
    if (c.index >= components.count)
      throw InputError(mesh.source + ": --component " + requested + ": the mesh has " +
                       std::to_string(components.count) + " connected component" + (components.count == 1 ? "" : "s") +
                       " (0.." + std::to_string(components.count - 1) +
                       ", numbered in the order of their first vertex in the file; --component largest picks the "
                       "one of most " + elements + ")");
  }
  // Label blocks were checked against K: each element is a simplex of
  // it, so all its vertices lie in one component, that of its first.
  const auto in_component = [&](Index row) {
    const int v = K.vertex_of_input()[row];
    return v >= 0 && components.label[v] == c.index;
  };
  const auto keep_rows = [](const auto& matrix, const std::vector<Index>& rows) {
    std::decay_t<decltype(matrix)> kept(static_cast<Index>(rows.size()), matrix.cols());
    for (std::size_t r = 0; r < rows.size(); ++r) kept.row(static_cast<Index>(r)) = matrix.row(rows[r]);
    return kept;
  };
  std::vector<Index> rows;
  for (Index t = 0; t < mesh.simplices.rows(); ++t)
    if (in_component(mesh.simplices(t, 0))) rows.push_back(t);
  mesh.simplices = keep_rows(mesh.simplices, rows);
  if (mesh.simplex_labels.size() > 0) mesh.simplex_labels = keep_rows(mesh.simplex_labels, rows);
  for (LabelBlock& block : mesh.label_blocks) {
    std::vector<Index> kept;
    for (Index i = 0; i < block.simplices.rows(); ++i)
      if (in_component(block.simplices(i, 0))) kept.push_back(i);
    block.simplices = keep_rows(block.simplices, kept);
    if (block.labels.size() > 0) block.labels = keep_rows(block.labels, kept);
  }
  c.top_simplices = static_cast<Index>(rows.size());
  for (Index v = 0; v < K.num_vertices(); ++v) c.vertices += components.label[v] == c.index;
  using dec::detail::with_commas;
  mesh.warnings.push_back("--component " + requested + ": kept connected component " + std::to_string(c.index) +
                          " of " + std::to_string(c.count) + ", " + with_commas(c.top_simplices) + " of " +
                          with_commas(c.all_top_simplices) + " " + elements + " (numbered within the component) and " +
                          "their " + with_commas(c.vertices) + " of " + with_commas(c.all_vertices) +
                          " used vertices; vertex rows keep the file's numbering");
  return c;
}

namespace {

// The readers' messages name the ReadOptions field; the user typed the flag.
std::string with_flag_names(std::string text) {
  const std::string flag = "--merge-tolerance";
  for (const std::string field : {"ReadOptions::merge_tolerance", "merge_tolerance"})
    for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at + flag.size()))
      text.replace(at, field.size(), flag);
  return text;
}

}  // namespace

Mesh load_mesh(const MeshInput& input, bool quiet) {
  Mesh mesh;
  try {
    mesh = io::read_mesh(input.path, options_of(input));
  } catch (const FileError& e) {
    throw FileError(with_flag_names(e.what()));
  } catch (const InputError& e) {
    throw InputError(with_flag_names(e.what()));
  }
  for (std::string& warning : mesh.warnings) warning = with_flag_names(warning);
  input.chosen.reset();
  if (!input.component.empty()) input.chosen = select_component(mesh, input.component);
  if (!quiet) {
    for (const std::string& warning : mesh.warnings) std::cerr << "dec: warning: " << input.path << ": " << warning << "\n";
  }
  return mesh;
}

nlohmann::json describe_input(const MeshInput& input, const Mesh& mesh) {
  nlohmann::json doc{{"file", input.path},
                     {"format", input.options.format.empty() ? io::format_of(input.path) : input.options.format},
                     {"renumbered", mesh.renumbered},
                     {"warnings", mesh.warnings}};
  if (input.chosen) {
    const ComponentChoice& c = *input.chosen;
    doc["component"] = {{"requested", c.requested},         {"index", c.index},
                        {"count", c.count},                 {"top_simplices", c.top_simplices},
                        {"all_top_simplices", c.all_top_simplices}, {"vertices", c.vertices},
                        {"all_vertices", c.all_vertices}};
  }
  return doc;
}

void register_component_formats() {
#if DEC_WITH_ASSIMP
  dec::assimp::register_formats();
#endif
}

}  // namespace dec::cli
