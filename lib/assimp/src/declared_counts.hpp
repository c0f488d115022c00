#pragma once
/// @file assimp/declared_counts.hpp
/// A light pre-scan of the formats whose files declare their element
/// counts (COLLADA, glTF), run before assimp sees the file: assimp 5.2
/// trusts a COLLADA `<p>` list to be numbers (one letter, or a "2.5", and
/// its index list grows until std::bad_alloc, 3 GB later) and drops a glTF
/// triangle with an index out of range without a word. Each check refuses
/// with FileError "PATH[:LINE]: the element: the reason". Not a second
/// parser: it reads the counts, the index lists' tokens and (glTF) the
/// index buffers, nothing else.

#include <optional>
#include <string>

namespace dec::assimp::detail {

/// What a glTF file's accessors declare: the triangles of its mode 4
/// (triangles) primitives, each of whose indices has been checked to be
/// below its POSITION count. assimp imports every mesh of the file, so it
/// must read at least these.
struct GltfDeclared {
  long long triangles = 0;
};

/// Checks a COLLADA or glTF file (by extension, or by its first bytes) and
/// refuses what assimp would read wrongly or without bound. Other formats
/// pass unread. glTF: what the checked accessors declare, for the count
/// assimp reads to be compared with.
/// @throws FileError naming the file, the element and the reason.
std::optional<GltfDeclared> check_declared_counts(const std::string& path);

}  // namespace dec::assimp::detail
