#pragma once
/// @file io/read_file.hpp
/// Reading a whole file within bounds: what every reader of the library
/// (and the `dec` program's value files) does before parsing.
/// docs/io.md, "Reading within bounds".
///
/// - A regular file is read up to its size, once: one that grows while it
///   is read is refused (it is being written), never read on. (The mesh
///   readers map a regular file instead of reading it, and refuse one that
///   grew by the end of the read: docs/io.md.)
/// - A file whose size is not known in advance (a pipe, a FIFO, a device
///   such as /dev/zero, `<(zcat mesh.obj.gz)`) and the std::istream
///   overloads of the readers read at most stream_byte_limit bytes; a
///   longer stream is refused. Where its first bytes declare the length
///   (a binary STL's triangle count) the read stops there, and where they
///   show it is not the format (a NUL byte in a text format, a PLY file
///   without 'ply') it is refused at once.
/// Formats that declare counts are checked against the bytes read before
/// anything is allocated from a count (docs/io.md, "Bad input").

#include <cstddef>
#include <string>

namespace dec::io {

/// The most bytes read from a stream whose size is not known in advance:
/// 256 MiB, a binary STL of 5 million triangles. A larger mesh is read
/// from a regular file.
inline constexpr std::size_t stream_byte_limit = std::size_t{1} << 28;

/// The whole text file at `path`, within the bounds above; a stream with
/// a NUL byte in its first 64 KiB is refused as not text.
/// @throws FileError "PATH: REASON" when it cannot be opened or read, grows
///         while being read, or is a stream longer than stream_byte_limit.
std::string read_text_file(const std::string& path);

}  // namespace dec::io
