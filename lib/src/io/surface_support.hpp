#pragma once
/// @file io/surface_support.hpp (internal)
/// What the surface readers and writers (obj.cpp, off.cpp, ply.cpp,
/// stl.cpp) share: messages naming the file and line, the checks of read
/// options, the faces read so far (polygons triangulated by ear clipping), the matrices
/// of what was read, and the checks every writer makes of a mesh.
///
/// The readers load the whole file and parse it with pointers (text_io.hpp)
/// and keep the file's numbering (STL has none to keep: its corners are
/// merged). Every reader checks syntax, counts, index ranges, finite
/// coordinates and the corners of each face; combinatorial checks across
/// faces are Mesh::complex()'s. A count read from a file never reserves
/// more than the rest of the file could hold (bounded_reserve).

#include <dec/io/surface.hpp>

#include "ear_clipping.hpp"
#include "mapped_file.hpp"
#include "text_io.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dec::io::detail {

// --- messages

/// "name: what" and "name:line: what", as FileError.
[[noreturn]] void fail_in(const std::string& name, const std::string& what);
[[noreturn]] void fail_at(const std::string& name, int line, const std::string& what);

/// The shortest text that reads back as `value`.
std::string number_text(double value);
/// "1 triangle", "3,000 triangles".
std::string plural(long long n, const char* one, const char* many);
/// "out of range 0..7", or why no index can be in range.
std::string range_text(long long count, int base);
/// "'a', 'b', 'c'" (at most ten), for messages that list the meshes of a file.
std::string name_list(const std::vector<std::string>& names);
/// "coordinate 'x' is not a number" / "... is not a finite number".
std::string coordinate_problem(std::string_view token, Parsed parsed);

std::string_view trim(std::string_view text);

// --- reading

/// @throws FileError when a ReadOptions field is out of its range.
void check_options(const std::string& name, const ReadOptions& options);
/// Formats that hold one mesh: mesh_name / mesh_index can only name it.
void require_single_mesh(const std::string& name, const char* format, const ReadOptions& options);

/// Elements to reserve for `count` records when each takes at least
/// `min_bytes` of the `remaining` bytes: a larger count is a truncated (or
/// hostile) file, whose reading stops at the end of the data.
inline std::size_t bounded_reserve(long long count, std::size_t remaining, std::size_t min_bytes) {
  return static_cast<std::size_t>(std::min<long long>(count, static_cast<long long>(remaining / min_bytes)));
}

/// Ints appended in place (3 per triangle) that become an IndexMatrix
/// without a copy. The storage is an IndexMatrix's own, n × 1, grown and
/// at the end shrunk by conservativeResize, which reallocs (glibc remaps
/// large blocks, copying nothing); a std::vector copied into the matrix
/// held the simplices twice at the end of every read. Reserved room that
/// is never written is address space only.
class IndexRows {
 public:
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  int* data() { return buffer_.data(); }
  const int* data() const { return buffer_.data(); }
  int operator[](std::size_t i) const { return buffer_.data()[i]; }

  void reserve(std::size_t ints) {
    if (ints > capacity()) buffer_.conservativeResize(static_cast<Eigen::Index>(ints), 1);
  }
  void push_back(int value) {
    make_room(1);
    buffer_.data()[size_++] = value;
  }
  void append(const int* values, std::size_t n) {
    make_room(n);
    std::copy(values, values + n, buffer_.data() + size_);
    size_ += n;
  }
  void append_filled(std::size_t n, int value) {
    make_room(n);
    std::fill(buffer_.data() + size_, buffer_.data() + size_ + n, value);
    size_ += n;
  }

  /// The ints as rows of `columns`, leaving this empty (Faces::rows() is
  /// then 0: count them before).
  IndexMatrix take(int columns) {
    buffer_.conservativeResize(static_cast<Eigen::Index>(size_), 1);
    IndexMatrix rows = std::move(buffer_);
    rows.resize(static_cast<Eigen::Index>(size_ / static_cast<std::size_t>(columns)), columns);  // same size: kept
    buffer_ = IndexMatrix(0, 1);
    size_ = 0;
    return rows;
  }

 private:
  std::size_t capacity() const { return static_cast<std::size_t>(buffer_.rows()); }
  void make_room(std::size_t n) {
    if (size_ + n > capacity()) reserve(std::max({size_ + n, 2 * capacity(), std::size_t{1024}}));
  }

  IndexMatrix buffer_ = IndexMatrix(0, 1);  // one column: resizing rows is a realloc
  std::size_t size_ = 0;
};

// What can be wrong with one face's corners, by itself.
struct FaceCheck {
  enum Kind { Ok, TooFew, Repeated, Polygon } kind = Ok;
  std::size_t first = 0, second = 0;  // Repeated: positions of the two equal corners
};

// A polygon whose triangles wait for the positions: OBJ may name vertices
// defined later in the file, and PLY may put its vertices after its faces.
struct PendingPolygon {
  std::size_t triangle_row = 0;  // the row of its first triangle
  std::size_t first_corner = 0;  // in Faces' pool of polygon corners
  int corners = 0;
  long long number = 0;  // the face's number in the file
  long long where = 0;   // its line (text) or byte (binary data)
};

// The triangles of the faces read so far: triangles as they are; polygons,
// when the user asked for it, get rows in place (so triangles keep the
// order of their faces) that triangulate_polygons() fills by ear clipping
// once the positions are known.
class Faces {
 public:
  explicit Faces(bool triangulate) : triangulate_(triangulate) {}

  /// Adds a face of 0-based vertex rows, the file's face `number` at line
  /// or byte `where`, or returns what is wrong with it.
  FaceCheck add(const std::vector<int>& corners, long long number = 0, long long where = 0) {
    const std::size_t n = corners.size();
    if (n < 3) return {FaceCheck::TooFew};
    if (const FaceCheck repeat = find_repeat(corners); repeat.kind != FaceCheck::Ok) return repeat;
    if (n > 3 && !triangulate_) return {FaceCheck::Polygon};
    if (n == 3) {
      triangles.append(corners.data(), 3);
      return {};
    }
    pending_.push_back({rows(), polygon_corners_.size(), static_cast<int>(n), number, where});
    polygon_corners_.insert(polygon_corners_.end(), corners.begin(), corners.end());
    triangles.append_filled(3 * (n - 2), -1);
    ++polygons;
    return {};
  }

  /// A triangle that needs no checks (PLY's triangle strips check theirs).
  void add_triangle(int a, int b, int c) {
    const int row[3] = {a, b, c};
    triangles.append(row, 3);
  }

  std::size_t rows() const { return triangles.size() / 3; }

  /// Fills the rows of the polygons (ear_clipping.hpp) from the positions
  /// (row-major, `dimension` per vertex; every corner a valid row). Calls
  /// `fail(polygon, reason)`, which must throw, for a polygon that is not
  /// simple or has zero area; `base` numbers vertices in the reason.
  template <class Fail>
  void triangulate_polygons(const std::vector<double>& coordinates, int dimension, int base, Fail&& fail) {
    EarClipper clipper;
    for (const PendingPolygon& polygon : pending_) {
      const int* corners = polygon_corners_.data() + polygon.first_corner;
      const std::string problem = clipper.triangulate(corners, polygon.corners, coordinates.data(), dimension, base,
                                                      triangles.data() + 3 * polygon.triangle_row);
      if (!problem.empty()) fail(polygon, polygon_text(corners, polygon.corners, base) + ": " + problem);
    }
    pending_ = {};
    polygon_corners_ = {};
  }

  /// The warning of a triangulation, or empty.
  std::string triangulation_warning() const {
    if (polygons == 0) return {};
    return "triangulated " + plural(polygons, "polygon", "polygons") +
           " (faces of more than 3 corners) by ear clipping in their best-fit planes; the mesh has " +
           plural(static_cast<long long>(rows()), "triangle", "triangles") + ", numbered in the order of their faces";
  }

  IndexRows triangles;         // three rows per triangle
  long long polygons = 0;      // faces of more than three corners, triangulated

 private:
  // "polygon [1 2 3 4]", at most 12 vertices shown.
  static std::string polygon_text(const int* corners, int n, int base) {
    std::string text = "polygon [";
    for (int i = 0; i < n && i < 12; ++i) {
      text += (i ? " " : "") + std::to_string(static_cast<long long>(corners[i]) + base);
    }
    return text + (n > 12 ? " ... (" + std::to_string(n) + " corners)]" : "]");
  }

  FaceCheck find_repeat(const std::vector<int>& corners) {
    const std::size_t n = corners.size();
    if (n <= 16) {
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
          if (corners[i] == corners[j]) return {FaceCheck::Repeated, i, j};
        }
      }
      return {};
    }
    // Long polygons: sort (vertex, position) pairs; O(n log n).
    sorted_.clear();
    for (std::size_t i = 0; i < n; ++i) sorted_.emplace_back(corners[i], i);
    std::sort(sorted_.begin(), sorted_.end());
    for (std::size_t i = 1; i < n; ++i) {
      if (sorted_[i].first == sorted_[i - 1].first) {
        return {FaceCheck::Repeated, sorted_[i - 1].second, sorted_[i].second};
      }
    }
    return {};
  }

  bool triangulate_;
  std::vector<std::pair<int, std::size_t>> sorted_;
  std::vector<PendingPolygon> pending_;
  std::vector<int> polygon_corners_;
};

/// The reason of a FaceCheck, with vertex numbers of the file (`base`).
std::string describe(const FaceCheck& check, const std::vector<int>& corners, int base);

/// Row-major coordinates / rows as the matrices of a Mesh.
PositionMatrix positions_from(const std::vector<double>& coordinates, int dimension);
IndexMatrix simplices_from(const std::vector<int>& rows, int columns);
/// positions_from, giving back the pages of `coordinates` as they are
/// copied (from the end), and leaving it empty: the positions are not in
/// memory twice at the end of a read.
PositionMatrix positions_from_consuming(std::vector<double>& coordinates, int dimension);
/// The same without a copy: `rows` is left empty.
inline IndexMatrix simplices_from(IndexRows& rows, int columns) { return rows.take(columns); }

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "PLY and STL need IEEE float32 and float64");

/// The path and stream overloads of a reader of a text (or bytes) in
/// memory: a regular file mapped (mapped_file.hpp), another file or a
/// stream read whole, within bounds (`extent` judges a stream's start:
/// text_io.hpp), named in the messages.
using TextReader = Mesh (*)(std::string_view, const std::string&, const ReadOptions&);
inline Mesh read_path(TextReader read, const std::string& path, const ReadOptions& options,
                      ExtentOf extent = text_extent) {
  return read_mapped(path, extent, [&](std::string_view bytes) { return read(bytes, path, options); });
}
inline Mesh read_from(TextReader read, std::istream& in, const std::string& name, const ReadOptions& options,
                      ExtentOf extent = text_extent) {
  return read(read_stream(in, name, extent), name, options);
}

// --- writing

/// What every surface format needs of a mesh: at least one top simplex of
/// the dimensions it holds (triangles, and segments if `lines_too`),
/// indices in range, finite positions, and an ambient dimension in
/// [min_ambient, max_ambient]. @throws FileError naming `name`.
void check_mesh(const Mesh& mesh, const std::string& name, const char* format, bool lines_too, int min_ambient,
                int max_ambient);

/// A degree-0 field on the file's vertex rows: the complex's value at the
/// row's vertex, NaN where the complex leaves the row out.
Eigen::VectorXd values_on_rows(const Field& field, const Eigen::VectorXi& vertex_of_input, Index num_vertices,
                               const std::string& name);

/// x y z of a row, with z = 0 for 2D positions.
void write_position(BufferedWriter& w, const Mesh& mesh, Index row);

}  // namespace dec::io::detail
