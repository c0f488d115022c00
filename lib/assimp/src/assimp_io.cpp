/// @file assimp/assimp_io.cpp
/// assimp scene → dec::Mesh: walk the node tree with accumulated
/// transformations, collect the triangles of the chosen meshes, then merge
/// coincident corners with the core's merge (io/merge.hpp). COLLADA and
/// glTF files are pre-scanned for what assimp would read without bound or
/// drop in silence (declared_counts.hpp); after the read, the faces are
/// compared with what the file declares.

#include <dec/assimp/assimp_io.hpp>

#include "declared_counts.hpp"
#include <dec/error.hpp>
#include <dec/io/merge.hpp>

#include "count_text.hpp"  // lib/src

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace dec::assimp {
namespace {

using dec::detail::with_commas;

// What a file's own header declares, for the formats that have counts in
// it (PLY, OFF, binary STL). assimp can read such a file as far fewer
// faces than it holds and still succeed: 5.2 reads PLY `element
// tristrips` as a single triangle. A read that returns fewer faces than
// the header declares lost data, and is refused.
struct Declared {
  std::string text;          // "element face 2, element tristrips 1"
  long long faces = 0;       // each gives at least one face
  long long strip_lists = 0; // PLY tristrips: each list gives one or more triangles
};

std::optional<Declared> ply_header(std::istream& in) {
  Declared declared;
  std::string line;
  // A header is text; 10,000 lines is more than any writer emits.
  for (int n = 0; n < 10000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword, name;
    long long count = 0;
    words >> keyword;
    if (keyword == "end_header") return declared;
    if (keyword != "element" || !(words >> name >> count) || count < 0) continue;
    if (name == "face") declared.faces += count;
    if (name == "tristrips") declared.strip_lists += count;
    if (name == "face" || name == "tristrips") {
      declared.text += (declared.text.empty() ? "" : ", ") + ("element " + name + " " + std::to_string(count));
    }
  }
  return std::nullopt;
}

std::optional<Declared> off_header(std::istream& in) {
  std::string token;
  const auto next = [&]() -> bool {
    while (in >> token) {
      if (token[0] != '#') return true;
      std::getline(in, token);  // a comment, to the end of its line
    }
    return false;
  };
  if (!next() || token.size() < 3 || token.compare(token.size() - 3, 3, "OFF") != 0) return std::nullopt;
  const bool has_dimension = token.find('n') != std::string::npos;
  long long vertices = 0, faces = 0;
  if (has_dimension && !next()) return std::nullopt;
  if (!(in >> vertices >> faces) || faces < 0) return std::nullopt;
  Declared declared;
  declared.text = "OFF counts of " + std::to_string(faces) + " faces";
  declared.faces = faces;
  return declared;
}

std::optional<Declared> declared_by_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char start[84] = {};
  in.read(start, sizeof start);
  const std::streamsize got = in.gcount();
  in.clear();
  in.seekg(0);
  if (got >= 4 && std::string(start, 3) == "ply" && (start[3] == '\n' || start[3] == '\r')) return ply_header(in);
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
  if (got == 84 && extension == ".stl") {  // binary: 80 bytes, a count, 50 bytes per triangle
    std::uint32_t count = 0;
    for (int i = 3; i >= 0; --i) count = (count << 8) | static_cast<unsigned char>(start[80 + i]);
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (!error && size == 84 + 50ull * count) {
      return Declared{"a binary STL header of " + std::to_string(count) + " triangles", count, 0};
    }
  }
  return off_header(in);
}

void check_against_header(const aiScene& scene, const std::string& path) {
  const std::optional<Declared> declared = declared_by_header(path);
  if (!declared) return;
  long long faces = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) faces += scene.mMeshes[m]->mNumFaces;
  // Every declared face is at least one of assimp's faces, and a strip list
  // that gives only one triangle is rare enough to refuse as well.
  const bool lost = faces < declared->faces ||
                    (declared->strip_lists > 0 && faces <= declared->faces + declared->strip_lists);
  if (!lost) return;
  throw FileError(path + ": assimp read " + std::to_string(faces) + (faces == 1 ? " face" : " faces") +
                  ", but the header declares " + declared->text +
                  (declared->strip_lists > 0 ? " (assimp does not expand triangle strips)" : "") +
                  ": it lost data; read it with dec's own reader (without --input-format assimp)");
}

// glTF: assimp imports every mesh primitive of the file, so it reads at
// least the triangles the checked accessors declare; fewer is data lost.
void check_against_accessors(const aiScene& scene, const detail::GltfDeclared& declared, const std::string& path) {
  long long triangles = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    for (unsigned f = 0; f < scene.mMeshes[m]->mNumFaces; ++f) triangles += scene.mMeshes[m]->mFaces[f].mNumIndices == 3;
  }
  if (triangles >= declared.triangles) return;
  throw FileError(path + ": assimp read " + with_commas(triangles) + " triangles, but the file's accessors declare " +
                  with_commas(declared.triangles) + " (mode 4 primitives): it dropped " +
                  with_commas(declared.triangles - triangles));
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
  const std::optional<detail::GltfDeclared> gltf = detail::check_declared_counts(path);
  Assimp::Importer importer;
  // Validation catches malformed data structures before we walk them.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw FileError(path + ": assimp cannot read it: " + importer.GetErrorString());
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0) throw FileError(path + ": the scene has no meshes");
  check_against_header(*scene, path);
  if (gltf) check_against_accessors(*scene, *gltf, path);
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
