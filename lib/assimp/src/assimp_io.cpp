/// @file assimp/assimp_io.cpp
/// assimp scene → dec::Mesh: walk the node tree with accumulated
/// transformations, collect the triangles of the chosen meshes, then merge
/// coincident corners with the core's merge (io/merge.hpp).

#include <dec/assimp/assimp_io.hpp>
#include <dec/error.hpp>
#include <dec/io/merge.hpp>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

namespace dec::assimp {
namespace {

std::string with_commas(long long n) {
  std::string digits = std::to_string(n < 0 ? -n : n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(static_cast<std::size_t>(i), ",");
  return (n < 0 ? "-" : "") + digits;
}

struct Counts {
  long long triangles = 0, polygons = 0, points_or_lines = 0;
};

// Which meshes of the scene to read: all, or the one ReadOptions names.
std::vector<char> chosen_meshes(const aiScene& scene, const io::ReadOptions& options, const std::string& path) {
  std::vector<char> chosen(scene.mNumMeshes, options.mesh_name.empty() && options.mesh_index < 0);
  if (options.mesh_index >= 0) {
    if (static_cast<unsigned>(options.mesh_index) >= scene.mNumMeshes) {
      throw FileError(path + ": no mesh at index " + std::to_string(options.mesh_index) + " (the scene has " +
                      std::to_string(scene.mNumMeshes) + ")");
    }
    chosen[static_cast<std::size_t>(options.mesh_index)] = 1;
  } else if (!options.mesh_name.empty()) {
    std::vector<std::string> names;
    bool found = false;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
      const std::string name = scene.mMeshes[m]->mName.C_Str();
      names.push_back(name.empty() ? "(unnamed)" : name);
      if (name == options.mesh_name) chosen[m] = 1, found = true;
    }
    // Node names too: many exporters name the node, not the mesh.
    std::vector<const aiNode*> stack{scene.mRootNode};
    while (!stack.empty()) {
      const aiNode* node = stack.back();
      stack.pop_back();
      if (node == nullptr) continue;
      if (options.mesh_name == node->mName.C_Str()) {
        for (unsigned i = 0; i < node->mNumMeshes; ++i) chosen[node->mMeshes[i]] = 1, found = true;
      }
      for (unsigned c = 0; c < node->mNumChildren; ++c) stack.push_back(node->mChildren[c]);
    }
    if (!found) {
      std::string list;
      for (std::size_t i = 0; i < names.size() && i < 20; ++i) list += (i ? ", " : "") + names[i];
      throw FileError(path + ": no mesh or node named '" + options.mesh_name + "' (meshes: " + list + ")");
    }
  }
  return chosen;
}

struct Collector {
  std::vector<double> positions;  // x y z per corner
  std::vector<int> triangles;     // 3 corner rows per triangle
  Counts counts;

  void add(const aiMesh& mesh, const aiMatrix4x4& transform, const std::string& path, unsigned mesh_id) {
    const int base = static_cast<int>(positions.size() / 3);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw FileError(path + ": mesh " + std::to_string(mesh_id) + " ('" + mesh.mName.C_Str() + "') vertex " +
                        std::to_string(v) + ": coordinate is not a finite number");
      }
      positions.insert(positions.end(), {p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) {
        ++counts.points_or_lines;
        continue;
      }
      if (face.mNumIndices > 3) {
        ++counts.polygons;
        continue;
      }
      for (unsigned i = 0; i < 3; ++i) {
        if (face.mIndices[i] >= mesh.mNumVertices) {
          throw FileError(path + ": mesh " + std::to_string(mesh_id) + " face " + std::to_string(f) +
                          ": vertex index " + std::to_string(face.mIndices[i]) + " out of range");
        }
        triangles.push_back(base + static_cast<int>(face.mIndices[i]));
      }
      ++counts.triangles;
    }
  }
};

void walk(const aiScene& scene, const aiNode* node, const aiMatrix4x4& parent, const std::vector<char>& chosen,
          Collector& out, const std::string& path, int depth) {
  if (node == nullptr) return;
  if (depth > 1000) throw FileError(path + ": scene graph deeper than 1000 nodes (a cycle?)");
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const unsigned m = node->mMeshes[i];
    if (m >= scene.mNumMeshes) throw FileError(path + ": node '" + node->mName.C_Str() + "' names a missing mesh");
    if (chosen[m]) out.add(*scene.mMeshes[m], transform, path, m);
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) walk(scene, node->mChildren[c], transform, chosen, out, path, depth + 1);
}

}  // namespace

Mesh read(const std::string& path, const io::ReadOptions& options) {
  if (!std::filesystem::exists(path)) throw FileError("cannot open '" + path + "': No such file or directory");
  Assimp::Importer importer;
  // Validation catches malformed data structures before we walk them.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw FileError(path + ": assimp cannot read it: " + importer.GetErrorString());
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0) throw FileError(path + ": the scene has no meshes");
  const std::vector<char> chosen = chosen_meshes(*scene, options, path);

  Collector first;
  walk(*scene, scene->mRootNode, aiMatrix4x4(), chosen, first, path, 0);
  Collector collected;
  long long triangulated = 0;
  if (first.counts.polygons > 0) {
    if (!options.triangulate) {
      throw FileError(path + ": " + with_commas(first.counts.polygons) +
                      " polygons with more than three corners (ask for triangulation: ReadOptions::triangulate, "
                      "dec --triangulate)");
    }
    triangulated = first.counts.polygons;
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
    if (scene == nullptr) throw FileError(path + ": assimp failed to triangulate: " + importer.GetErrorString());
    walk(*scene, scene->mRootNode, aiMatrix4x4(), chosen, collected, path, 0);
  } else {
    collected = std::move(first);
  }
  if (collected.counts.triangles == 0) {
    throw FileError(path + ": no triangles in the " + std::string(options.mesh_name.empty() && options.mesh_index < 0
                                                                      ? "scene"
                                                                      : "chosen mesh"));
  }

  Mesh mesh;
  const Index corners = static_cast<Index>(collected.positions.size() / 3);
  mesh.vertices = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      collected.positions.data(), corners, 3);
  mesh.simplices = Eigen::Map<const IndexMatrix>(collected.triangles.data(),
                                                 static_cast<Index>(collected.triangles.size() / 3), 3);
  const io::MergeReport merge = io::merge_coincident_vertices(mesh.vertices, mesh.simplices, options.merge_tolerance);
  mesh.source = path;
  mesh.element_name = "triangle";
  mesh.index_base = 0;
  mesh.renumbered = true;
  mesh.warnings.push_back("read through assimp, which renumbers: merged " + with_commas(merge.vertices_before) +
                          " corners into " + with_commas(merge.vertices_after) + " vertices at " +
                          (merge.merged_within_tolerance > 0
                               ? "equal positions (" + with_commas(merge.merged_within_tolerance) +
                                     " merges within the tolerance)"
                               : std::string("exactly equal positions")));
  if (triangulated > 0) mesh.warnings.push_back("triangulated " + with_commas(triangulated) + " polygons (assimp)");
  if (collected.counts.points_or_lines > 0) {
    mesh.warnings.push_back(with_commas(collected.counts.points_or_lines) +
                            " point and line primitives are left out (only triangles are read)");
  }
  // Triangles whose corners merged into fewer than three vertices have no
  // area: bad input, not something to drop silently.
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    const auto r = mesh.simplices.row(t);
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
      throw FileError(path + ": triangle " + std::to_string(t) + " (in scene order): two corners at the same position" +
                      " (zero area)");
    }
  }
  return mesh;
}

std::vector<std::string> extensions() {
  Assimp::Importer importer;
  std::string list;
  importer.GetExtensionList(list);  // "*.3ds;*.obj;..."
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ';')) {
    if (item.rfind("*.", 0) == 0) item = item.substr(2);
    std::transform(item.begin(), item.end(), item.begin(),
                   [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
    if (!item.empty()) out.push_back(item);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void register_formats() {
  std::vector<std::string> own;
  for (const std::string& extension : extensions()) {
    try {
      io::format_of("x." + extension);  // a built-in format has it: keep that reader
    } catch (const FileError&) {
      own.push_back(extension);
    }
  }
  io::register_format("assimp", own, [](const std::string& path, const io::ReadOptions& options) {
    return read(path, options);
  }, nullptr);
}

}  // namespace dec::assimp
