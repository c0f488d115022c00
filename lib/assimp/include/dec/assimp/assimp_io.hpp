#pragma once
/// @file assimp/assimp_io.hpp
/// Surface import through assimp (component dec::assimp, CMake option
/// DEC_WITH_ASSIMP): every format assimp reads that the core has no reader
/// of its own for (glTF, FBX, COLLADA, 3DS, ...).
///
/// assimp renumbers: it stores vertices per mesh and usually per face
/// corner, and drops what no face uses. So the result is always
/// `Mesh::renumbered`: corners at exactly equal positions are merged
/// (across the scene's meshes too, so meshes that share an edge connect),
/// with ReadOptions::merge_tolerance as for STL. assimp's own
/// JoinIdenticalVertices step is not used (it merges silently, on more
/// than the position). The scene's node transformations are applied, so
/// the mesh is where the file places it; each instance of a mesh is its
/// own copy. Debian's assimp stores positions in single precision
/// (ai_real = float): coordinates come back rounded to float. Only triangles are read: polygons are an error unless
/// ReadOptions::triangulate (then assimp triangulates them and the count
/// is reported); point and line primitives are left out with a warning.
/// ReadOptions::mesh_name / mesh_index pick one mesh of the scene (by the
/// mesh's or its node's name, or by index in the scene's mesh list).

#include <dec/io/mesh_io.hpp>

#include <string>
#include <vector>

namespace dec::assimp {

/// @throws FileError naming the file and assimp's reason, or what is wrong
/// (no triangles, polygons without `triangulate`, no mesh of that name).
Mesh read(const std::string& path, const io::ReadOptions& options = {});

/// File extensions (lower case, no dot) assimp can import.
std::vector<std::string> extensions();

/// Registers format "assimp" for every extension assimp reads that no
/// built-in format has (obj, off, ply, stl, ... keep the core's readers,
/// which keep the file's numbering; `--format assimp` still reaches
/// assimp for them). Call once at start-up; the `dec` program does.
void register_formats();

}  // namespace dec::assimp
