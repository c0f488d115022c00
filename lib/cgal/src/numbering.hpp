#pragma once
// How messages of dec::cgal name the elements of an input Mesh: as its file
// numbers them (Mesh::index_base, Mesh::vertex_ids), prefixed by its source.
// Internal to the component; no CGAL here.

#include <dec/mesh.hpp>

#include <sstream>
#include <string>
#include <vector>

namespace dec::cgal::detail {

/// "ball.mesh: ", or "" for a mesh without a source.
inline std::string prefix(const Mesh& mesh) { return mesh.source.empty() ? std::string() : mesh.source + ": "; }

/// The file's number of vertex row `row`.
inline long long file_vertex(const Mesh& mesh, Index row) {
  if (mesh.vertex_ids.size() == mesh.vertices.rows() && row >= 0 && row < mesh.vertex_ids.size())
    return mesh.vertex_ids[row];
  return static_cast<long long>(row) + mesh.index_base;
}

/// "[3 9 12]" in the file's numbering.
inline std::string describe_vertices(const Mesh& mesh, const std::vector<int>& rows) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < rows.size(); ++i) s << (i ? " " : "") << file_vertex(mesh, rows[i]);
  s << "]";
  return s.str();
}

/// "vertex 12 (0.5, 0, 1)".
inline std::string describe_vertex(const Mesh& mesh, Index row) {
  std::ostringstream s;
  s.precision(17);
  s << "vertex " << file_vertex(mesh, row) << " (";
  for (Index c = 0; c < mesh.vertices.cols(); ++c) s << (c ? ", " : "") << mesh.vertices(row, c);
  s << ")";
  return s.str();
}

/// "Triangles 7 [3 9 12]" (the file's element keyword, or "triangle" for
/// generated meshes).
inline std::string describe_face(const Mesh& mesh, Index face) {
  const std::string word =
      mesh.element_name.empty() || mesh.element_name == "simplex" ? std::string("triangle") : mesh.element_name;
  std::vector<int> rows(static_cast<std::size_t>(mesh.simplices.cols()));
  for (Index c = 0; c < mesh.simplices.cols(); ++c) rows[static_cast<std::size_t>(c)] = mesh.simplices(face, c);
  return word + " " + std::to_string(static_cast<long long>(face) + mesh.index_base) + " " +
         describe_vertices(mesh, rows);
}

}  // namespace dec::cgal::detail
