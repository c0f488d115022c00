/// @file io/surface.cpp
/// OBJ, OFF, PLY and STL readers and writers (docs/io-surface.md).
///
/// The readers load the whole file and parse it with pointers (text_io.hpp),
/// as the Medit reader does; they keep the file's numbering. STL has none
/// to keep: its corners are merged while reading, by a hash table on their
/// exact positions (so 3·10^6 corners are never stored), then optionally
/// within a tolerance by merge_coincident_vertices (io/merge.hpp). Every reader checks syntax,
/// counts, index ranges, finite coordinates and the corners of each face;
/// combinatorial checks across faces are Mesh::complex()'s. A count read
/// from a file never reserves more than the rest of the file could hold.
///
/// Sections: shared pieces; OBJ; OFF; PLY; STL (with vertex merging);
/// writers; the public functions and the registry entries.

#include <dec/error.hpp>
#include <dec/io/merge.hpp>
#include <dec/io/surface.hpp>

#include "io_support.hpp"
#include "text_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dec::io {
namespace {

using detail::BufferedWriter;
using detail::equals_ignoring_case;
using detail::parse_double;
using detail::parse_integer;
using detail::Parsed;
using detail::quote;
using detail::Tokenizer;
using io::MergeReport;

// --- shared pieces ------------------------------------------------------------

[[noreturn]] void fail_in(const std::string& name, const std::string& what) { throw FileError(name + ": " + what); }

[[noreturn]] void fail_at(const std::string& name, int line, const std::string& what) {
  throw FileError(name + ":" + std::to_string(line) + ": " + what);
}

// 3000000 → "3,000,000": counts in warnings are read by people.
std::string count_text(long long n) {
  const std::string digits = std::to_string(n < 0 ? -n : n);
  std::string text = n < 0 ? "-" : "";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) text += ',';
    text += digits[i];
  }
  return text;
}

// The shortest text that reads back as `value`.
std::string number_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string plural(long long n, const char* one, const char* many) {
  return count_text(n) + " " + (n == 1 ? one : many);
}

// "out of range 0..7", or why no index can be in range.
std::string range_text(long long count, int base) {
  if (count == 0) return "out of range (the file has no vertices)";
  return "out of range " + std::to_string(base) + ".." + std::to_string(count - 1 + base);
}

// "'a', 'b', 'c'" (at most ten), for messages that list the meshes of a file.
std::string name_list(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < 10; ++i) text += (i ? ", " : "") + quote(names[i]);
  if (names.size() > 10) text += ", ...";
  return text;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && detail::is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && detail::is_space(text.back())) text.remove_suffix(1);
  return text;
}

void check_options(const std::string& name, const ReadOptions& options) {
  if (!std::isfinite(options.merge_tolerance) || options.merge_tolerance < 0) {
    fail_in(name, "ReadOptions::merge_tolerance " + number_text(options.merge_tolerance) + " must be finite and ≥ 0");
  }
  if (options.mesh_index < -1) {
    fail_in(name, "ReadOptions::mesh_index " + std::to_string(options.mesh_index) + " must be ≥ 0 (or −1 for all)");
  }
}

// Formats that hold one mesh: mesh_name / mesh_index can only name it.
void require_single_mesh(const std::string& name, const char* format, const ReadOptions& options) {
  if (!options.mesh_name.empty()) {
    fail_in(name, "no mesh named " + quote(options.mesh_name) + ": " + format + " holds one unnamed mesh");
  }
  if (options.mesh_index > 0) {
    fail_in(name, "mesh index " + std::to_string(options.mesh_index) + " out of range: " + format +
                      " holds one mesh (index 0)");
  }
}

// Elements to reserve for `count` records when each takes at least
// `min_bytes` of the `remaining` bytes: a larger count is a truncated (or
// hostile) file, whose reading stops at the end of the data.
std::size_t bounded_reserve(long long count, std::size_t remaining, std::size_t min_bytes) {
  return static_cast<std::size_t>(std::min<long long>(count, static_cast<long long>(remaining / min_bytes)));
}

// What can be wrong with one face's corners, by itself.
struct FaceCheck {
  enum Kind { Ok, TooFew, Repeated, Polygon } kind = Ok;
  std::size_t first = 0, second = 0;  // Repeated: positions of the two equal corners
};

// The triangles of the faces read so far: triangles as they are, polygons
// fan-triangulated from their first corner when the user asked for it.
class Faces {
 public:
  explicit Faces(bool triangulate) : triangulate_(triangulate) {}

  /// Adds a face of 0-based vertex rows, or returns what is wrong with it.
  FaceCheck add(const std::vector<int>& corners) {
    const std::size_t n = corners.size();
    if (n < 3) return {FaceCheck::TooFew};
    if (const FaceCheck repeat = find_repeat(corners); repeat.kind != FaceCheck::Ok) return repeat;
    if (n > 3 && !triangulate_) return {FaceCheck::Polygon};
    for (std::size_t i = 1; i + 1 < n; ++i) {
      triangles.push_back(corners[0]);
      triangles.push_back(corners[i]);
      triangles.push_back(corners[i + 1]);
    }
    if (n > 3) ++polygons;
    return {};
  }

  std::size_t rows() const { return triangles.size() / 3; }

  /// The warning of a triangulation, or empty.
  std::string triangulation_warning() const {
    if (polygons == 0) return {};
    return "fan-triangulated " + plural(polygons, "polygon", "polygons") + " (faces of more than 3 corners); " +
           "the mesh has " + plural(static_cast<long long>(rows()), "triangle", "triangles") +
           ", numbered in the order of their faces";
  }

  std::vector<int> triangles;  // three rows per triangle
  long long polygons = 0;      // faces of more than three corners, triangulated

 private:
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
};

// The reason of a FaceCheck, with vertex numbers of the file (`base`).
std::string describe(const FaceCheck& check, const std::vector<int>& corners, int base) {
  const std::size_t n = corners.size();
  switch (check.kind) {
    case FaceCheck::TooFew:
      return plural(static_cast<long long>(n), "corner", "corners") + " (a face needs at least 3)";
    case FaceCheck::Repeated:
      return "vertex " + std::to_string(static_cast<long long>(corners[check.first]) + base) + " is corner " +
             std::to_string(check.first + 1) + " and corner " + std::to_string(check.second + 1) +
             " (a repeated corner)";
    case FaceCheck::Polygon:
      return "a polygon of " + std::to_string(n) + " corners (ReadOptions::triangulate fan-triangulates polygons)";
    case FaceCheck::Ok:
      break;
  }
  return {};
}

PositionMatrix positions_from(const std::vector<double>& coordinates, int dimension) {
  const Eigen::Index rows = static_cast<Eigen::Index>(coordinates.size() / static_cast<std::size_t>(dimension));
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(coordinates.data(), rows, dimension);
}

IndexMatrix simplices_from(const std::vector<int>& rows, int columns) {
  return Eigen::Map<const IndexMatrix>(rows.data(), static_cast<Eigen::Index>(rows.size() / columns), columns);
}

std::string coordinate_problem(std::string_view token, Parsed parsed) {
  return "coordinate " + quote(token) + (parsed == Parsed::NotANumber ? " is not a number" : " is not a finite number");
}

// --- OBJ ------------------------------------------------------------------------

// Whether a line starts with the statement `o`: objects then come from
// `o`, and `g` only groups faces inside them.
bool has_object_statement(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i < text.size() && text[i] == 'o' && (i + 1 == text.size() || detail::is_space(text[i + 1]))) return true;
    const std::size_t newline = text.find('\n', i);
    if (newline == std::string_view::npos) break;
    i = newline + 1;
  }
  return false;
}

// OBJ's objects (`o`), or its groups (`g`) in a file without `o`, in the
// order an element first uses them, and which of them the options select.
class ObjObjects {
 public:
  ObjObjects(const ReadOptions& options, bool by_object)
      : options_(options), by_object_(by_object), current_{by_object ? std::string() : std::string("default")} {}

  bool by_object() const { return by_object_; }
  bool select_all() const { return options_.mesh_name.empty() && options_.mesh_index < 0; }

  void set(std::vector<std::string> names) {
    current_ = std::move(names);
    dirty_ = true;
  }

  /// Called for each face or line element: whether it is selected.
  bool element() {
    if (dirty_) {
      selected_ = select_all();
      for (const std::string& name : current_) {
        auto [it, added] = index_.emplace(name, static_cast<int>(names_.size()));
        if (added) names_.push_back(name);
        selected_ = selected_ || name_matches(name) || it->second == options_.mesh_index;
      }
      any_selected_ = any_selected_ || selected_;
      dirty_ = false;
    }
    return selected_;
  }

  /// @throws FileError when the options select an object the file lacks.
  void require_found(const std::string& file) const {
    if (select_all() || any_selected_) return;
    const std::string listing = names_.empty() ? std::string("the file has no ") + kind() + "s with elements"
                                               : std::string(kind()) + "s: " + name_list(display_names());
    if (!options_.mesh_name.empty()) {
      fail_in(file, std::string("no ") + kind() + " named " + quote(options_.mesh_name) + " (" + listing + ")");
    }
    fail_in(file, "mesh index " + std::to_string(options_.mesh_index) + " out of range: the file has " +
                      plural(static_cast<long long>(names_.size()), kind(), kind_plural()) +
                      (names_.empty() ? std::string() : " (" + name_list(display_names()) + ")"));
  }

  /// What the selection read, for the warnings; empty when all was read.
  std::string selection_warning() const {
    if (select_all()) return {};
    const std::string what = options_.mesh_name.empty()
                                 ? std::string(kind()) + " " + std::to_string(options_.mesh_index)
                                 : std::string(kind()) + " " + quote(options_.mesh_name);
    return "read " + what + " only, of " + plural(static_cast<long long>(names_.size()), kind(), kind_plural()) + " (" +
           name_list(display_names()) + "); the vertices of the others stay as unused rows";
  }

 private:
  const char* kind() const { return by_object_ ? "object" : "group"; }
  const char* kind_plural() const { return by_object_ ? "objects" : "groups"; }
  bool name_matches(const std::string& name) const { return !options_.mesh_name.empty() && name == options_.mesh_name; }

  std::vector<std::string> display_names() const {
    std::vector<std::string> names = names_;
    for (std::string& name : names) {
      if (name.empty()) name = "(unnamed)";
    }
    return names;
  }

  const ReadOptions& options_;
  bool by_object_;
  std::vector<std::string> current_;
  bool dirty_ = true;
  bool selected_ = false;
  bool any_selected_ = false;
  std::vector<std::string> names_;    // in order of first use
  std::map<std::string, int> index_;  // name → position in names_
};

// Statements without geometry for a mesh.
bool obj_ignored(std::string_view keyword) {
  static constexpr std::string_view ignored[] = {
      "vt",       "vn",         "vp",        "usemtl", "mtllib", "s",     "mg",    "lod",  "bevel", "c_interp",
      "d_interp", "shadow_obj", "trace_obj", "maplib", "usemap", "ctech", "stech", "call", "csh"};
  return std::find(std::begin(ignored), std::end(ignored), keyword) != std::end(ignored);
}

// Free-form geometry: curves and surfaces, which a simplicial mesh cannot
// take; ignored with a warning.
bool obj_free_form(std::string_view keyword) {
  static constexpr std::string_view free_form[] = {"cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",
                                                   "parm",   "trim", "hole", "scrv", "sp",   "end",   "con"};
  return std::find(std::begin(free_form), std::end(free_form), keyword) != std::end(free_form);
}

class ObjReader {
 public:
  ObjReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : tokens_(text), name_(name), faces_(options.triangulate), objects_(options, has_object_statement(text)) {}

  Mesh read() {
    for (std::string_view keyword = tokens_.next(); !keyword.empty(); keyword = tokens_.next()) {
      if (keyword == "v") {
        read_vertex();
      } else if (keyword == "f") {
        read_face();
      } else if (keyword == "l") {
        read_line_element();
      } else if (keyword == "p") {
        ++points_;
        tokens_.skip_line();
      } else if (keyword == "o") {
        std::string_view rest = tokens_.rest_of_line();
        rest = trim(rest.substr(0, rest.find('#')));
        if (objects_.by_object()) objects_.set({std::string(rest)});
      } else if (keyword == "g") {
        read_groups();
      } else if (obj_ignored(keyword)) {
        tokens_.skip_line();
      } else if (obj_free_form(keyword)) {
        free_form_ += keyword == "curv" || keyword == "curv2" || keyword == "surf";
        tokens_.skip_line();
      } else {
        fail("unknown statement " + quote(keyword));
      }
    }
    return finish();
  }

 private:
  enum class Element { Face, Line };

  [[noreturn]] void fail(const std::string& what) const { fail_at(name_, tokens_.line(), what); }

  long long vertex_count() const { return static_cast<long long>(coordinates_.size() / 3); }

  static std::string element_text(Element kind, long long number) {
    return (kind == Element::Face ? "face " : "line element ") + std::to_string(number);
  }
  std::string current_element() const {
    return element_kind_ == Element::Face ? element_text(Element::Face, face_count_)
                                          : element_text(Element::Line, line_count_);
  }

  void read_vertex() {
    if (vertex_count() >= std::numeric_limits<int>::max()) fail("more vertices than an int can number");
    double values[7];
    int n = 0;
    for (std::string_view token = tokens_.next_in_line(); !token.empty(); token = tokens_.next_in_line()) {
      if (n == 7) {
        fail("vertex " + std::to_string(vertex_count() + 1) +
             ": more than 7 numbers (expected x y z [w], or x y z r g b)");
      }
      const Parsed parsed = parse_double(token, values[n]);
      if (parsed != Parsed::Ok) {
        fail("vertex " + std::to_string(vertex_count() + 1) + ": " + coordinate_problem(token, parsed));
      }
      ++n;
    }
    if (n < 3 || n == 5) {
      fail("vertex " + std::to_string(vertex_count() + 1) + ": " + plural(n, "number", "numbers") +
           " (expected x y z [w], or x y z r g b)");
    }
    if (n == 4 && values[3] != 1.0) ++weighted_;
    if (n >= 6) ++coloured_;
    coordinates_.insert(coordinates_.end(), values, values + 3);
  }

  // A corner `v`, `v/vt`, `v/vt/vn` or `v//vn`: the 0-based vertex row.
  int corner(std::string_view token) {
    const std::size_t slash = token.find('/');
    const std::string_view vertex = token.substr(0, slash);
    if (slash != std::string_view::npos) {
      const std::string_view rest = token.substr(slash + 1);
      const std::size_t second = rest.find('/');
      const std::string_view texture = rest.substr(0, second);
      const std::string_view normal = second == std::string_view::npos ? std::string_view() : rest.substr(second + 1);
      long long unused = 0;
      const bool texture_ok =
          texture.empty() ? second != std::string_view::npos : parse_integer(texture, unused) == Parsed::Ok;
      const bool normal_ok = second == std::string_view::npos || parse_integer(normal, unused) == Parsed::Ok;
      if (!texture_ok || !normal_ok) {
        fail(current_element() + ": corner " + quote(token) + " is not v, v/vt, v/vt/vn or v//vn");
      }
    }
    long long index = 0;
    const Parsed parsed = parse_integer(vertex, index);
    if (parsed == Parsed::NotANumber) {
      fail(current_element() + ": vertex index " + quote(vertex) + " is not an integer");
    }
    const long long count = vertex_count();
    if (parsed == Parsed::OutOfRange || index > std::numeric_limits<int>::max() ||
        index < -static_cast<long long>(std::numeric_limits<int>::max())) {
      fail(current_element() + ": vertex index " + quote(vertex) + " is out of range");
    }
    if (index > 0) {
      // A later vertex may be named; checked at the end of the file.
      if (index > max_index_.value) max_index_ = {index, tokens_.line(), element_kind_, current_number()};
      return static_cast<int>(index - 1);
    }
    if (index < 0) {
      if (-index > count) {
        fail(current_element() + ": relative vertex index " + std::to_string(index) + " goes back before vertex 1 (" +
             plural(count, "vertex", "vertices") + " so far)");
      }
      return static_cast<int>(count + index);
    }
    fail(current_element() + ": vertex index 0 (OBJ numbers vertices from 1)");
  }

  long long current_number() const { return element_kind_ == Element::Face ? face_count_ : line_count_; }

  void read_corners() {
    corners_.clear();
    for (std::string_view token = tokens_.next_in_line(); !token.empty(); token = tokens_.next_in_line()) {
      corners_.push_back(corner(token));
    }
  }

  void read_face() {
    ++face_count_;
    element_kind_ = Element::Face;
    read_corners();
    if (!objects_.element()) return;
    if (const FaceCheck check = faces_.add(corners_); check.kind != FaceCheck::Ok) {
      fail(current_element() + ": " + describe(check, corners_, 1));
    }
  }

  // `l v1 v2 …`: a polyline, kept as its segments.
  void read_line_element() {
    ++line_count_;
    element_kind_ = Element::Line;
    read_corners();
    if (corners_.size() < 2) {
      fail(current_element() + ": " + plural(static_cast<long long>(corners_.size()), "vertex", "vertices") +
           " (a line needs at least 2)");
    }
    if (!objects_.element()) return;
    for (std::size_t i = 0; i + 1 < corners_.size(); ++i) {
      if (corners_[i] == corners_[i + 1]) {
        fail(current_element() + ": vertex " + std::to_string(corners_[i] + 1) +
             " twice in a row (a zero-length segment)");
      }
      segments_.push_back(corners_[i]);
      segments_.push_back(corners_[i + 1]);
    }
    ++selected_lines_;
    if (corners_.size() > 2) ++polylines_;
  }

  void read_groups() {
    std::vector<std::string> names;
    for (std::string_view token = tokens_.next_in_line(); !token.empty(); token = tokens_.next_in_line()) {
      names.emplace_back(token);
    }
    if (names.empty()) names.emplace_back("default");
    if (!objects_.by_object()) objects_.set(std::move(names));
  }

  Mesh finish() {
    if (max_index_.value > vertex_count()) {
      fail_at(name_, max_index_.line,
              element_text(max_index_.kind, max_index_.number) + ": vertex index " + std::to_string(max_index_.value) +
                  " " + range_text(vertex_count(), 1));
    }
    objects_.require_found(name_);
    Mesh mesh;
    if (const std::string warning = objects_.selection_warning(); !warning.empty()) mesh.warnings.push_back(warning);
    if (weighted_ > 0) {
      mesh.warnings.push_back(plural(weighted_, "vertex has", "vertices have") +
                              " a weight w ≠ 1, ignored (positions are x y z, not divided by w)");
    }
    if (coloured_ > 0) {
      mesh.warnings.push_back("vertex colours ignored (" + plural(coloured_, "vertex", "vertices") + ")");
    }
    if (points_ > 0) mesh.warnings.push_back("ignored " + plural(points_, "point element", "point elements") + " (p)");
    if (free_form_ > 0) {
      mesh.warnings.push_back("ignored " +
                              plural(free_form_, "free-form curve or surface", "free-form curves and surfaces") +
                              " (curv, curv2, surf): not simplicial");
    }
    if (faces_.rows() > 0) {
      mesh.simplices = simplices_from(faces_.triangles, 3);
      mesh.element_name = faces_.polygons > 0 ? "triangle" : "face";
      if (selected_lines_ > 0) {
        mesh.warnings.push_back("ignored " + plural(selected_lines_, "line element", "line elements") +
                                " (l): the file has faces, and a mesh has one top dimension");
      }
      if (const std::string warning = faces_.triangulation_warning(); !warning.empty()) {
        mesh.warnings.push_back(warning);
      }
    } else if (!segments_.empty()) {
      mesh.simplices = simplices_from(segments_, 2);
      mesh.element_name = "segment";
      if (polylines_ > 0) {
        mesh.warnings.push_back("split " + plural(polylines_, "polyline", "polylines") +
                                " (l with more than 2 vertices) into " +
                                plural(static_cast<long long>(segments_.size() / 2), "segment", "segments") +
                                ", numbered in the order of their lines");
      }
    } else {
      fail_in(name_, objects_.select_all() ? "no faces or lines: empty mesh"
                                           : "the selected mesh has no faces or lines: empty mesh");
    }
    mesh.vertices = positions_from(coordinates_, 3);
    mesh.source = name_;
    mesh.index_base = 1;
    return mesh;
  }

  // The largest positive vertex index and where it was.
  struct PendingIndex {
    long long value = 0;
    int line = 0;
    Element kind = Element::Face;
    long long number = 0;
  };

  Tokenizer tokens_;
  const std::string& name_;
  Faces faces_;
  ObjObjects objects_;
  std::vector<double> coordinates_;
  std::vector<int> corners_;
  std::vector<int> segments_;
  Element element_kind_ = Element::Face;
  long long face_count_ = 0, line_count_ = 0;  // elements of each kind so far, in the whole file
  long long selected_lines_ = 0, polylines_ = 0;
  long long weighted_ = 0, coloured_ = 0, points_ = 0, free_form_ = 0;
  PendingIndex max_index_;
};

// --- OFF --------------------------------------------------------------------------

// What an OFF keyword `[ST][C][N][4][n]OFF` announces.
struct OffHeader {
  bool texture = false, colour = false, normal = false, four = false, n = false;
};

std::optional<OffHeader> parse_off_keyword(std::string_view token) {
  constexpr std::string_view suffix = "OFF";
  if (token.size() < suffix.size() || token.substr(token.size() - suffix.size()) != suffix) return std::nullopt;
  std::string_view prefix = token.substr(0, token.size() - suffix.size());
  OffHeader header;
  auto take = [&prefix](std::string_view letters) {
    if (prefix.substr(0, letters.size()) != letters) return false;
    prefix.remove_prefix(letters.size());
    return true;
  };
  header.texture = take("ST");
  header.colour = take("C");
  header.normal = take("N");
  header.four = take("4");
  header.n = take("n");
  if (!prefix.empty()) return std::nullopt;
  return header;
}

class OffReader {
 public:
  OffReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : tokens_(text), name_(name), faces_(options.triangulate) {}

  Mesh read() {
    read_header();
    read_vertices();
    read_faces();
    if (const std::string_view token = tokens_.next(); !token.empty()) {
      fail("data after the last of the " + count_text(num_faces_) + " faces (" + quote(token) +
           "): the counts line announces fewer faces than the file has");
    }
    Mesh mesh;
    if (extra_vertex_columns_ > 0) {
      const char* what = header_.colour || header_.normal || header_.texture
                             ? "vertex colours, normals or texture coordinates"
                             : "extra vertex columns";
      mesh.warnings.push_back(std::string(what) + " ignored (" + plural(extra_vertex_columns_, "vertex", "vertices") +
                              ")");
    }
    if (extra_face_columns_ > 0) {
      mesh.warnings.push_back("face colours ignored (" + plural(extra_face_columns_, "face", "faces") + ")");
    }
    if (const std::string warning = faces_.triangulation_warning(); !warning.empty()) mesh.warnings.push_back(warning);
    mesh.vertices = positions_from(coordinates_, dimension_);
    mesh.simplices = simplices_from(faces_.triangles, 3);
    mesh.source = name_;
    mesh.element_name = faces_.polygons > 0 ? "triangle" : "face";
    mesh.index_base = 0;
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_at(name_, tokens_.line(), what); }

  long long read_count(std::string_view token, const char* what) {
    long long count = 0;
    const Parsed parsed = parse_integer(token, count);
    if (parsed == Parsed::NotANumber) {
      fail(std::string("counts line: ") + what + " count " + quote(token) + " is not an integer");
    }
    if (count < 0) fail(std::string("counts line: ") + what + " count " + std::string(token) + " is negative");
    if (parsed == Parsed::OutOfRange || count > std::numeric_limits<int>::max()) {
      fail(std::string("counts line: ") + what + " count " + quote(token) + " is too large");
    }
    return count;
  }

  void read_header() {
    const std::string_view keyword = tokens_.next();
    if (keyword.empty()) fail("empty file: expected an OFF header");
    const std::optional<OffHeader> header = parse_off_keyword(keyword);
    if (!header) {
      fail("not an OFF file: it starts with " + quote(keyword) + " (expected OFF, COFF, NOFF, STOFF, 4OFF, nOFF, ...)");
    }
    header_ = *header;
    std::string_view token = tokens_.next_in_line();
    if (token == "BINARY") fail("binary OFF is not supported (write it as ascii OFF)");
    auto next = [&] {
      const std::string_view t = token.empty() ? tokens_.next() : token;
      token = {};
      return t;
    };
    dimension_ = 3;
    if (header_.n) {
      const std::string_view text = next();
      long long dimension = 0;
      if (parse_integer(text, dimension) != Parsed::Ok || dimension < 1 || dimension > 64) {
        fail("nOFF dimension " + quote(text) + " is not an integer in 1..64");
      }
      dimension_ = static_cast<int>(dimension);
    }
    if (header_.four) ++dimension_;
    const std::string_view vertices = next();
    if (vertices.empty()) fail("unexpected end of file: expected the counts line 'vertices faces edges'");
    num_vertices_ = read_count(vertices, "vertex");
    const std::string_view faces = tokens_.next_in_line();
    if (faces.empty()) fail("counts line: expected 'vertices faces edges', found only the vertex count");
    num_faces_ = read_count(faces, "face");
    if (const std::string_view edges = tokens_.next_in_line(); !edges.empty()) read_count(edges, "edge");
    if (const std::string_view extra = tokens_.next_in_line(); !extra.empty()) {
      fail("counts line: unexpected " + quote(extra) + " after 'vertices faces edges'");
    }
    if (num_faces_ == 0) fail("counts line: 0 faces: empty mesh");
  }

  void read_vertices() {
    coordinates_.reserve(bounded_reserve(num_vertices_, tokens_.remaining(), 2 * static_cast<std::size_t>(dimension_)) *
                         static_cast<std::size_t>(dimension_));
    for (long long i = 0; i < num_vertices_; ++i) {
      for (int c = 0; c < dimension_; ++c) {
        const std::string_view token = c == 0 ? tokens_.next() : tokens_.next_in_line();
        if (token.empty() && c == 0) {
          fail("unexpected end of file in the vertices (read " + count_text(i) + " of " + count_text(num_vertices_) +
               ")");
        }
        if (token.empty()) {
          fail("vertex " + std::to_string(i) + ": " + plural(c, "coordinate", "coordinates") + " (expected " +
               std::to_string(dimension_) + ")");
        }
        double value = 0;
        const Parsed parsed = parse_double(token, value);
        if (parsed != Parsed::Ok) fail("vertex " + std::to_string(i) + ": " + coordinate_problem(token, parsed));
        coordinates_.push_back(value);
      }
      bool extra = false;
      while (!tokens_.next_in_line().empty()) extra = true;
      extra_vertex_columns_ += extra;
    }
  }

  void read_faces() {
    faces_.triangles.reserve(3 * bounded_reserve(num_faces_, tokens_.remaining(), 8));
    for (long long f = 0; f < num_faces_; ++f) {
      const std::string_view size = tokens_.next();
      if (size.empty()) {
        fail("unexpected end of file in the faces (read " + count_text(f) + " of " + count_text(num_faces_) + ")");
      }
      long long corners = 0;
      const Parsed parsed = parse_integer(size, corners);
      const std::string face = "face " + std::to_string(f);
      if (parsed == Parsed::NotANumber) fail(face + ": corner count " + quote(size) + " is not an integer");
      if (parsed == Parsed::OutOfRange || corners < 0 || corners > num_vertices_) {
        fail(face + ": corner count " + quote(size) + " is out of range 0.." + std::to_string(num_vertices_) +
             " (the file has " + plural(num_vertices_, "vertex", "vertices") + ")");
      }
      corners_.clear();
      for (long long j = 0; j < corners; ++j) {
        const std::string_view token = tokens_.next_in_line();
        if (token.empty()) {
          fail(face + ": " + std::to_string(j) + " of its " + std::to_string(corners) + " vertex indices on its line");
        }
        long long index = 0;
        const Parsed p = parse_integer(token, index);
        if (p == Parsed::NotANumber) fail(face + ": vertex index " + quote(token) + " is not an integer");
        if (p == Parsed::OutOfRange || index < 0 || index >= num_vertices_) {
          fail(face + ": vertex index " + quote(token) + " " + range_text(num_vertices_, 0));
        }
        corners_.push_back(static_cast<int>(index));
      }
      bool extra = false;
      while (!tokens_.next_in_line().empty()) extra = true;
      extra_face_columns_ += extra;
      if (const FaceCheck check = faces_.add(corners_); check.kind != FaceCheck::Ok) {
        fail(face + ": " + describe(check, corners_, 0));
      }
    }
  }

  Tokenizer tokens_;
  const std::string& name_;
  Faces faces_;
  OffHeader header_;
  int dimension_ = 3;
  long long num_vertices_ = 0, num_faces_ = 0;
  std::vector<double> coordinates_;
  std::vector<int> corners_;
  long long extra_vertex_columns_ = 0, extra_face_columns_ = 0;
};

// --- PLY --------------------------------------------------------------------------

enum class PlyType : unsigned char { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> ply_type(std::string_view name) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [text, type] : names) {
    if (text == name) return type;
  }
  return std::nullopt;
}

std::size_t size_of(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool is_integer(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  enum class Role { Skip, X, Y, Z, Corners };
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;  // lists
  PlyType type = PlyType::Float32;      // the value, or a list's items
  Role role = Role::Skip;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// The values of an ascii PLY body, token by token.
class PlyAsciiData {
 public:
  PlyAsciiData(Tokenizer& tokens, const std::string& name) : tokens_(tokens), name_(name) {}

  void at(const PlyElement& element, long long index) {
    element_ = &element;
    index_ = index;
  }
  [[noreturn]] void fail(const std::string& what) const {
    fail_at(name_, tokens_.line(), element_->name + " " + std::to_string(index_) + ": " + what);
  }
  std::size_t remaining() const { return tokens_.remaining(); }
  static constexpr std::size_t min_value_bytes = 2;  // a digit and a separator

  double coordinate(const PlyProperty& property) {
    const std::string_view token = next(property);
    double value = 0;
    const Parsed parsed = parse_double(token, value);
    if (parsed != Parsed::Ok) fail("property " + property.name + ": " + coordinate_problem(token, parsed));
    return value;
  }

  long long integer(PlyType, const PlyProperty& property, const char* what) {
    const std::string_view token = next(property);
    long long value = 0;
    const Parsed parsed = parse_integer(token, value);
    if (parsed == Parsed::NotANumber) fail(property.name + ": " + what + " " + quote(token) + " is not an integer");
    if (parsed == Parsed::OutOfRange) fail(property.name + ": " + what + " " + quote(token) + " is out of range");
    return value;
  }

  void skip(const PlyProperty& property) {
    const std::string_view token = next(property);
    double value = 0;
    if (parse_double(token, value) == Parsed::NotANumber) {
      fail("property " + property.name + ": " + quote(token) + " is not a number");
    }
  }
  void skip_items(const PlyProperty& property, long long count) {
    for (long long i = 0; i < count; ++i) skip(property);
  }
  bool skip_element(const PlyElement&) { return false; }  // tokens have no fixed size

  void finish() {
    if (const std::string_view token = tokens_.next(); !token.empty()) {
      fail_at(name_, tokens_.line(),
              "data after the last element (" + quote(token) + "): the header announces fewer elements");
    }
  }

 private:
  std::string_view next(const PlyProperty& property) {
    const std::string_view token = tokens_.next();
    if (token.empty()) {
      fail("unexpected end of file in property " + property.name + " (the header announces " +
           count_text(element_->count) + " " + element_->name + " elements)");
    }
    return token;
  }

  Tokenizer& tokens_;
  const std::string& name_;
  const PlyElement* element_ = nullptr;
  long long index_ = 0;
};

// The values of a binary PLY body.
class PlyBinaryData {
 public:
  PlyBinaryData(std::string_view text, std::size_t offset, bool big_endian, const std::string& name)
      : begin_(reinterpret_cast<const unsigned char*>(text.data())),
        p_(begin_ + offset),
        end_(begin_ + text.size()),
        swap_(big_endian == host_is_little_endian()),
        format_(big_endian ? "binary_big_endian" : "binary_little_endian"),
        name_(name) {}

  void at(const PlyElement& element, long long index) {
    element_ = &element;
    index_ = index;
  }
  [[noreturn]] void fail(const std::string& what) const {
    fail_in(name_,
            element_->name + " " + std::to_string(index_) + " (byte " + std::to_string(p_ - begin_) + "): " + what);
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  static constexpr std::size_t min_value_bytes = 1;

  double coordinate(const PlyProperty& property) {
    const double value = number(property.type, property);
    if (!std::isfinite(value)) {
      fail("property " + property.name + " is " + number_text(value) + ", not a finite number");
    }
    return value;
  }

  long long integer(PlyType type, const PlyProperty& property, const char*) {
    switch (type) {
      case PlyType::Int8:
        return load<std::int8_t>(property);
      case PlyType::UInt8:
        return load<std::uint8_t>(property);
      case PlyType::Int16:
        return load<std::int16_t>(property);
      case PlyType::UInt16:
        return load<std::uint16_t>(property);
      case PlyType::Int32:
        return load<std::int32_t>(property);
      case PlyType::UInt32:
        return load<std::uint32_t>(property);
      case PlyType::Float32:
      case PlyType::Float64:
        break;  // the header admits integer types only here
    }
    return 0;
  }

  void skip(const PlyProperty& property) { advance(size_of(property.type), property); }
  void skip_items(const PlyProperty& property, long long count) {
    if (static_cast<unsigned long long>(count) > remaining() / size_of(property.type)) truncated(property);
    p_ += static_cast<std::size_t>(count) * size_of(property.type);
  }

  /// Skips a whole element of fixed-size records at once; false if it has lists.
  bool skip_element(const PlyElement& element) {
    std::size_t record = 0;
    for (const PlyProperty& property : element.properties) {
      if (property.is_list) return false;
      record += size_of(property.type);
    }
    const std::size_t fit = remaining() / record;
    if (static_cast<unsigned long long>(element.count) > fit) {
      at(element, static_cast<long long>(fit));
      p_ += fit * record;
      truncated(element.properties.front());
    }
    p_ += static_cast<std::size_t>(element.count) * record;
    return true;
  }

  void finish() {
    const std::size_t left = remaining();
    if (std::any_of(p_, end_, [](unsigned char c) { return !detail::is_space(static_cast<char>(c)); })) {
      fail_in(name_, plural(static_cast<long long>(left), "byte", "bytes") +
                         " after the last element: the header announces fewer elements than the file holds");
    }
  }

 private:
  [[noreturn]] void truncated(const PlyProperty& property) const {
    fail(std::string("unexpected end of file in property ") + property.name + " (" + format_ + " data ends at byte " +
         std::to_string(end_ - begin_) + "; the header announces " + count_text(element_->count) + " " +
         element_->name + " elements)");
  }

  void advance(std::size_t bytes, const PlyProperty& property) {
    if (remaining() < bytes) truncated(property);
    p_ += bytes;
  }

  template <class T>
  T load(const PlyProperty& property) {
    if (remaining() < sizeof(T)) truncated(property);
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p_, sizeof(T));
    if (swap_) std::reverse(bytes, bytes + sizeof(T));
    p_ += sizeof(T);
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  double number(PlyType type, const PlyProperty& property) {
    if (type == PlyType::Float32) return load<float>(property);
    if (type == PlyType::Float64) return load<double>(property);
    return static_cast<double>(integer(type, property, nullptr));
  }

  const unsigned char* begin_;
  const unsigned char* p_;
  const unsigned char* end_;
  bool swap_;
  const char* format_;
  const std::string& name_;
  const PlyElement* element_ = nullptr;
  long long index_ = 0;
};

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "PLY and STL need IEEE float32 and float64");

class PlyReader {
 public:
  PlyReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : text_(text), tokens_(text, '\0'), name_(name), faces_(options.triangulate) {}

  Mesh read() {
    read_header();
    if (format_ == PlyFormat::Ascii) {
      PlyAsciiData data(tokens_, name_);
      read_body(data);
    } else {
      PlyBinaryData data(text_, static_cast<std::size_t>(tokens_.position() - text_.data()),
                         format_ == PlyFormat::BinaryBigEndian, name_);
      read_body(data);
    }
    Mesh mesh;
    if (!skipped_.empty()) mesh.warnings.push_back("ignored " + skipped_);
    if (const std::string warning = faces_.triangulation_warning(); !warning.empty()) mesh.warnings.push_back(warning);
    mesh.vertices = positions_from(coordinates_, 3);
    mesh.simplices = simplices_from(faces_.triangles, 3);
    mesh.source = name_;
    mesh.element_name = faces_.polygons > 0 ? "triangle" : "face";
    mesh.index_base = 0;
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_at(name_, tokens_.line(), what); }

  // The rest of a header line must be empty.
  void end_of_line(const char* statement) {
    if (const std::string_view extra = tokens_.next_in_line(); !extra.empty()) {
      fail(std::string(statement) + ": unexpected " + quote(extra));
    }
  }

  std::string_view word(const char* statement, const char* what) {
    const std::string_view token = tokens_.next_in_line();
    if (token.empty()) fail(std::string(statement) + ": missing " + what);
    return token;
  }

  PlyType type_word(const char* what) {
    const std::string_view token = word("property", what);
    const std::optional<PlyType> type = ply_type(token);
    if (!type) {
      fail("property: unknown type " + quote(token) +
           " (char, uchar, short, ushort, int, uint, float, double, int8 ... float64)");
    }
    return *type;
  }

  void read_header() {
    const std::string_view magic = tokens_.next();
    if (magic != "ply" || tokens_.line() != 1) fail("not a PLY file: it does not start with 'ply'");
    end_of_line("ply");
    bool has_format = false;
    for (;;) {
      const std::string_view keyword = tokens_.next();
      if (keyword.empty()) fail("unexpected end of file in the header (no end_header)");
      if (keyword == "comment" || keyword == "obj_info") {
        tokens_.skip_line();
      } else if (keyword == "format") {
        const std::string_view format = word("format", "the format");
        if (format == "ascii") {
          format_ = PlyFormat::Ascii;
        } else if (format == "binary_little_endian") {
          format_ = PlyFormat::BinaryLittleEndian;
        } else if (format == "binary_big_endian") {
          format_ = PlyFormat::BinaryBigEndian;
        } else {
          fail("format " + quote(format) + " is not ascii, binary_little_endian or binary_big_endian");
        }
        const std::string_view version = word("format", "the version");
        double number = 0;
        if (parse_double(version, number) != Parsed::Ok || number != 1.0) {
          fail("format version " + quote(version) + " is not 1.0");
        }
        end_of_line("format");
        has_format = true;
      } else if (keyword == "element") {
        read_element_statement();
      } else if (keyword == "property") {
        read_property_statement();
      } else if (keyword == "end_header") {
        end_of_line("end_header");
        tokens_.skip_line();
        break;
      } else {
        fail("unknown header line " + quote(keyword) + " (expected format, element, property, comment or end_header)");
      }
    }
    if (!has_format) fail("the header has no format line");
    assign_roles();
  }

  void read_element_statement() {
    PlyElement element;
    element.name = std::string(word("element", "the name"));
    const std::string_view count = word("element", "the count");
    const Parsed parsed = parse_integer(count, element.count);
    if (parsed == Parsed::NotANumber || element.count < 0) {
      fail("element " + element.name + ": count " + quote(count) + " is not an integer ≥ 0");
    }
    if (parsed == Parsed::OutOfRange || element.count > std::numeric_limits<int>::max()) {
      fail("element " + element.name + ": count " + quote(count) + " is too large");
    }
    end_of_line("element");
    for (const PlyElement& other : elements_) {
      if (other.name == element.name) fail("a second element " + quote(element.name));
    }
    elements_.push_back(std::move(element));
  }

  void read_property_statement() {
    if (elements_.empty()) fail("property before the first element");
    PlyProperty property;
    const std::string_view first = word("property", "the type");
    if (first == "list") {
      property.is_list = true;
      property.count_type = type_word("the list count type");
      property.type = type_word("the list item type");
      if (!is_integer(property.count_type)) fail("property list: the count type must be an integer type");
    } else {
      const std::optional<PlyType> type = ply_type(first);
      if (!type) {
        fail("property: unknown type " + quote(first) +
             " (char, uchar, short, ushort, int, uint, float, double, int8 ... float64)");
      }
      property.type = *type;
    }
    property.name = std::string(word("property", "the name"));
    end_of_line("property");
    PlyElement& element = elements_.back();
    for (const PlyProperty& other : element.properties) {
      if (other.name == property.name) fail("element " + element.name + ": a second property " + quote(property.name));
    }
    element.properties.push_back(std::move(property));
  }

  PlyElement* find_element(const char* name) {
    for (PlyElement& element : elements_) {
      if (element.name == name) return &element;
    }
    return nullptr;
  }

  // Which properties are read, and the warning for what is not.
  void assign_roles() {
    vertex_ = find_element("vertex");
    face_ = find_element("face");
    if (vertex_ == nullptr) fail_in(name_, "the header has no element vertex");
    if (face_ == nullptr) fail_in(name_, "the header has no element face (the mesh would be empty)");
    std::string ignored_properties, ignored_elements;
    bool has_axis[3] = {false, false, false};
    for (PlyElement& element : elements_) {
      std::string skipped;
      for (PlyProperty& property : element.properties) {
        const bool axis = property.name == "x" || property.name == "y" || property.name == "z";
        if (&element == vertex_ && !property.is_list && axis) {
          constexpr PlyProperty::Role roles[] = {PlyProperty::Role::X, PlyProperty::Role::Y, PlyProperty::Role::Z};
          property.role = roles[property.name[0] - 'x'];
          has_axis[property.name[0] - 'x'] = true;
        } else if (&element == face_ && (property.name == "vertex_indices" || property.name == "vertex_index")) {
          if (!property.is_list || !is_integer(property.type)) {
            fail_in(name_, "element face: " + property.name + " is not a list of integers");
          }
          if (has_corners_) fail_in(name_, "element face has both vertex_indices and vertex_index");
          property.role = PlyProperty::Role::Corners;
          has_corners_ = true;
        } else {
          skipped += " " + property.name;
        }
      }
      if (&element != vertex_ && &element != face_) {
        if (element.count > 0) {
          ignored_elements +=
              (ignored_elements.empty() ? "" : ", ") + element.name + " (" + count_text(element.count) + ")";
        }
      } else if (!skipped.empty() && element.count > 0) {
        ignored_properties += (ignored_properties.empty() ? "" : "; ") + element.name + skipped;
      }
    }
    for (int c = 0; c < 3; ++c) {
      if (!has_axis[c]) fail_in(name_, std::string("element vertex has no scalar property ") + "xyz"[c]);
    }
    if (!has_corners_) fail_in(name_, "element face has no list property vertex_indices (or vertex_index)");
    if (face_->count == 0) fail_in(name_, "element face has count 0: empty mesh");
    if (!ignored_properties.empty()) skipped_ = "properties: " + ignored_properties;
    if (!ignored_elements.empty()) {
      skipped_ += (skipped_.empty() ? "" : "; ") + std::string("elements: ") + ignored_elements;
    }
  }

  template <class Data>
  long long list_count(Data& data, const PlyProperty& property) {
    const long long count = data.integer(property.count_type, property, "list count");
    if (count < 0) data.fail(property.name + ": list count " + std::to_string(count) + " is negative");
    return count;
  }

  template <class Data>
  void read_corners(Data& data, const PlyProperty& property) {
    const long long count = list_count(data, property);
    const long long num_vertices = vertex_->count;
    if (count > num_vertices) {
      data.fail(property.name + ": " + plural(count, "corner", "corners") + ", more than the file's " +
                plural(num_vertices, "vertex", "vertices") + " (a corner repeats)");
    }
    corners_.clear();
    for (long long j = 0; j < count; ++j) {
      const long long index = data.integer(property.type, property, "vertex index");
      if (index < 0 || index >= num_vertices) {
        data.fail("vertex index " + std::to_string(index) + " " + range_text(num_vertices, 0));
      }
      corners_.push_back(static_cast<int>(index));
    }
  }

  template <class Data>
  void read_body(Data& data) {
    for (const PlyElement& element : elements_) {
      if (element.properties.empty() || element.count == 0) continue;
      const bool vertex = &element == vertex_, face = &element == face_;
      if (!vertex && !face && data.skip_element(element)) continue;
      const std::size_t min_record = element.properties.size() * Data::min_value_bytes;
      if (vertex) coordinates_.reserve(3 * bounded_reserve(element.count, data.remaining(), min_record));
      if (face) faces_.triangles.reserve(3 * bounded_reserve(element.count, data.remaining(), min_record));
      for (long long i = 0; i < element.count; ++i) {
        data.at(element, i);
        double xyz[3] = {0, 0, 0};
        for (const PlyProperty& property : element.properties) {
          switch (property.role) {
            case PlyProperty::Role::X:
              xyz[0] = data.coordinate(property);
              break;
            case PlyProperty::Role::Y:
              xyz[1] = data.coordinate(property);
              break;
            case PlyProperty::Role::Z:
              xyz[2] = data.coordinate(property);
              break;
            case PlyProperty::Role::Corners:
              read_corners(data, property);
              break;
            case PlyProperty::Role::Skip:
              if (property.is_list) {
                data.skip_items(property, list_count(data, property));
              } else {
                data.skip(property);
              }
              break;
          }
        }
        if (vertex) coordinates_.insert(coordinates_.end(), xyz, xyz + 3);
        if (face) {
          if (const FaceCheck check = faces_.add(corners_); check.kind != FaceCheck::Ok) {
            data.fail(describe(check, corners_, 0));
          }
        }
      }
    }
    data.finish();
  }

  std::string_view text_;
  Tokenizer tokens_;
  const std::string& name_;
  Faces faces_;
  PlyFormat format_ = PlyFormat::Ascii;
  std::vector<PlyElement> elements_;
  PlyElement* vertex_ = nullptr;
  PlyElement* face_ = nullptr;
  bool has_corners_ = false;
  std::string skipped_;
  std::vector<double> coordinates_;
  std::vector<int> corners_;
};

// --- STL --------------------------------------------------------------------------

// Corners → vertices at exactly equal positions (−0 = +0), numbered by
// first appearance: an open-addressing hash table of vertex ids on the
// bits of the coordinates, O(1) per corner.
class ExactMerge {
 public:
  int insert(const double (&p)[3]) {
    if (2 * static_cast<std::size_t>(count() + 1) > table_.size()) grow();
    for (std::size_t slot = hash(p) & mask_;; slot = (slot + 1) & mask_) {
      const int id = table_[slot];
      if (id < 0) {
        table_[slot] = count();
        coordinates.insert(coordinates.end(), p, p + 3);
        return table_[slot];
      }
      const double* q = &coordinates[3 * static_cast<std::size_t>(id)];
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return id;
    }
  }

  int count() const { return static_cast<int>(coordinates.size() / 3); }

  /// For `corners` corners: room for as many vertices (address space only
  /// until used), and a table for the usual closed surface (a vertex per
  /// six corners) that grows if the mesh has more.
  void reserve(std::size_t corners) {
    coordinates.reserve(3 * corners);
    std::size_t size = 1024;
    while (size < corners / 3) size *= 2;
    if (size > table_.size()) resize_table(size);
  }

  std::vector<double> coordinates;  // 3 per vertex

 private:
  static std::uint64_t bits(double value) {
    if (value == 0) value = 0;  // −0 and +0 are one position
    std::uint64_t b;
    std::memcpy(&b, &value, sizeof b);
    return b;
  }
  static std::uint64_t mix(std::uint64_t h) {  // MurmurHash3's 64-bit finalizer
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    return h ^ (h >> 33);
  }
  static std::uint64_t hash(const double* p) { return mix(bits(p[0]) ^ mix(bits(p[1]) ^ mix(bits(p[2])))); }

  void grow() { resize_table(std::max<std::size_t>(1024, 2 * table_.size())); }

  void resize_table(std::size_t size) {
    table_.assign(size, -1);
    mask_ = size - 1;
    for (int id = 0; id < count(); ++id) {
      std::size_t slot = hash(&coordinates[3 * static_cast<std::size_t>(id)]) & mask_;
      while (table_[slot] >= 0) slot = (slot + 1) & mask_;
      table_[slot] = id;
    }
  }

  std::vector<int> table_;
  std::size_t mask_ = 0;
};

// The facets read (selected) from an STL file, their corners merged exactly.
struct StlFacets {
  ExactMerge vertices;
  std::vector<int> triangles;  // 3 exact-vertex ids per facet
  // Ascii only: each facet's line and its number in the file (the
  // selection of solids makes rows and numbers differ).
  std::vector<int> lines;
  std::vector<long long> numbers;
  std::vector<std::string> warnings;
};

std::string position_text(const double* p) {
  return "(" + number_text(p[0]) + ", " + number_text(p[1]) + ", " + number_text(p[2]) + ")";
}

// The mesh of the facets read: the exact merge done while reading, then,
// with a tolerance, merge_coincident_vertices (io/merge.hpp) on its
// vertices; a facet whose corners merged is an error naming it.
Mesh finish_stl(StlFacets& facets, const std::string& name, const ReadOptions& options) {
  if (facets.triangles.empty()) fail_in(name, "no facets: empty mesh");
  Mesh mesh;
  mesh.warnings = std::move(facets.warnings);
  const std::vector<double>& exact_positions = facets.vertices.coordinates;
  const int exact = facets.vertices.count();
  mesh.warnings.push_back("merged " + count_text(static_cast<long long>(facets.triangles.size())) + " corners into " +
                          count_text(exact) + " vertices at exactly equal positions");
  mesh.vertices = positions_from(exact_positions, 3);
  mesh.simplices = simplices_from(facets.triangles, 3);
  if (options.merge_tolerance > 0 && exact > 1) {
    const double diagonal = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
    if (!std::isfinite(diagonal)) {
      fail_in(name, "merge_tolerance: the bounding-box diagonal of the facets overflows a double");
    }
    const MergeReport report = merge_coincident_vertices(mesh.vertices, mesh.simplices, options.merge_tolerance);
    mesh.warnings.push_back("merged " + count_text(report.vertices_before) + " vertices into " +
                            count_text(report.vertices_after) + " closer than merge_tolerance " +
                            number_text(options.merge_tolerance) + " × the bounding-box diagonal " +
                            number_text(diagonal) + " = " + number_text(options.merge_tolerance * diagonal));
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    const int* exact_ids = &facets.triangles[3 * static_cast<std::size_t>(t)];
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      if (mesh.simplices(t, a) != mesh.simplices(t, b)) continue;
      const long long number = facets.numbers.empty() ? t : facets.numbers[static_cast<std::size_t>(t)];
      std::string what = "facet " + std::to_string(number) + ": corners " + std::to_string(std::min(a, b) + 1) +
                         " and " + std::to_string(std::max(a, b) + 1);
      if (exact_ids[a] == exact_ids[b]) {
        what += " are at the same position " +
                position_text(&exact_positions[3 * static_cast<std::size_t>(exact_ids[a])]) + " (a zero-area facet)";
      } else {
        what += " merge within merge_tolerance (a zero-area facet after merging)";
      }
      if (!facets.lines.empty()) fail_at(name, facets.lines[static_cast<std::size_t>(t)], what);
      fail_in(name, what);
    }
  }
  mesh.source = name;
  mesh.element_name = "facet";
  mesh.index_base = 0;
  mesh.renumbered = true;
  return mesh;
}

std::uint32_t little_endian_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

float little_endian_float(const unsigned char* p) {
  const std::uint32_t bits = little_endian_u32(p);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

Mesh read_binary_stl(std::string_view bytes, const std::string& name, const ReadOptions& options, std::uint32_t count) {
  require_single_mesh(name, "binary STL", options);
  if (count == 0) fail_in(name, "binary STL with 0 triangles: empty mesh");
  if (count > static_cast<std::uint32_t>(std::numeric_limits<int>::max() / 3)) {
    fail_in(name, "binary STL: " + count_text(count) + " triangles are more than an int can number");
  }
  StlFacets facets;
  facets.triangles.reserve(3 * static_cast<std::size_t>(count));
  facets.vertices.reserve(3 * static_cast<std::size_t>(count));
  const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 84;
  for (std::uint32_t t = 0; t < count; ++t, p += 50) {
    for (int k = 0; k < 3; ++k) {
      double corner[3];
      for (int c = 0; c < 3; ++c) corner[c] = little_endian_float(p + 12 + 12 * k + 4 * c);
      if (!std::isfinite(corner[0]) || !std::isfinite(corner[1]) || !std::isfinite(corner[2])) {
        fail_in(name, "facet " + std::to_string(t) + " (byte " + std::to_string(84 + 50ULL * t) + "): corner " +
                          std::to_string(k + 1) + " " + position_text(corner) + " has a coordinate that is not finite");
      }
      facets.triangles.push_back(facets.vertices.insert(corner));
    }
  }
  return finish_stl(facets, name, options);
}

class StlAsciiReader {
 public:
  StlAsciiReader(std::string_view text, const std::string& name, const ReadOptions& options)
      : tokens_(text, '\0'), name_(name), options_(options) {}

  Mesh read() {
    for (std::string_view token = tokens_.next(); !token.empty(); token = tokens_.next()) {
      if (!equals_ignoring_case(token, "solid")) fail("expected 'solid', found " + quote(token));
      read_solid();
    }
    const bool all = options_.mesh_name.empty() && options_.mesh_index < 0;
    if (!all && !any_selected_) {
      const std::string listing = "the file has " + plural(static_cast<long long>(solids_.size()), "solid", "solids") +
                                  (solids_.empty() ? std::string() : " (" + name_list(solids_) + ")");
      if (!options_.mesh_name.empty()) fail_in(name_, "no solid named " + quote(options_.mesh_name) + ": " + listing);
      fail_in(name_, "mesh index " + std::to_string(options_.mesh_index) + " out of range: " + listing);
    }
    if (!all) {
      facets_.warnings.push_back(
          "read solid " +
          (options_.mesh_name.empty() ? std::to_string(options_.mesh_index) : quote(options_.mesh_name)) +
          " only, of " + plural(static_cast<long long>(solids_.size()), "solid", "solids") + " (" + name_list(solids_) +
          ")");
    }
    return finish_stl(facets_, name_, options_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_at(name_, tokens_.line(), what); }

  void read_solid() {
    std::string_view solid = trim(tokens_.rest_of_line());
    const int index = static_cast<int>(solids_.size());
    solids_.emplace_back(solid);
    const bool selected = (options_.mesh_name.empty() && options_.mesh_index < 0) ||
                          (!options_.mesh_name.empty() && solids_.back() == options_.mesh_name) ||
                          index == options_.mesh_index;
    any_selected_ = any_selected_ || selected;
    for (;;) {
      const std::string_view token = tokens_.next();
      if (token.empty()) fail("unexpected end of file in solid " + quote(solids_.back()) + " (no endsolid)");
      if (equals_ignoring_case(token, "endsolid")) {
        tokens_.rest_of_line();  // the name, which writers do not always repeat faithfully
        return;
      }
      if (!equals_ignoring_case(token, "facet")) fail("expected 'facet' or 'endsolid', found " + quote(token));
      read_facet(selected);
    }
  }

  void expect(const char* keyword) {
    const std::string_view token = tokens_.next();
    if (token.empty()) fail(facet() + ": unexpected end of file (expected '" + keyword + "')");
    if (!equals_ignoring_case(token, keyword)) fail(facet() + ": expected '" + keyword + "', found " + quote(token));
  }

  double number(const char* what, bool finite) {
    const std::string_view token = tokens_.next();
    if (token.empty()) fail(facet() + ": unexpected end of file in " + what);
    double value = 0;
    const Parsed parsed = parse_double(token, value);
    if (parsed == Parsed::NotANumber || (finite && parsed != Parsed::Ok)) {
      fail(facet() + ": " + what + " " + coordinate_problem(token, parsed));
    }
    return value;
  }

  std::string facet() const { return "facet " + std::to_string(number_); }

  void read_facet(bool selected) {
    const int line = tokens_.line();
    expect("normal");
    for (int c = 0; c < 3; ++c) number("normal", false);  // ignored; writers put nan on degenerate facets
    expect("outer");
    expect("loop");
    int ids[3];
    for (int k = 0; k < 3; ++k) {
      expect("vertex");
      double corner[3];
      for (int c = 0; c < 3; ++c) corner[c] = number("vertex", true);
      if (selected) ids[k] = facets_.vertices.insert(corner);
    }
    const std::string_view end = tokens_.next();
    if (equals_ignoring_case(end, "vertex")) {
      fail(facet() + ": a loop of more than 3 vertices (STL facets are triangles)");
    }
    if (!equals_ignoring_case(end, "endloop")) {
      fail(facet() + ": expected 'endloop', found " + (end.empty() ? std::string("the end of the file") : quote(end)));
    }
    expect("endfacet");
    if (selected) {
      facets_.triangles.insert(facets_.triangles.end(), ids, ids + 3);
      facets_.lines.push_back(line);
      facets_.numbers.push_back(number_);
    }
    ++number_;
  }

  Tokenizer tokens_;
  const std::string& name_;
  const ReadOptions& options_;
  StlFacets facets_;
  std::vector<std::string> solids_;
  bool any_selected_ = false;
  long long number_ = 0;  // facets so far in the file
};

// "solid" at the start (after blanks), as ascii STL begins. Binary headers
// may begin so too: the size rule decides first.
bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && detail::is_space(bytes[i])) ++i;
  return bytes.size() >= i + 5 && equals_ignoring_case(bytes.substr(i, 5), "solid") &&
         (bytes.size() == i + 5 || detail::is_space(bytes[i + 5]));
}

bool has_binary_bytes(std::string_view bytes) {
  return std::any_of(bytes.begin(), bytes.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u == 0 || u >= 0x80 || (u < 0x20 && !detail::is_space(c));
  });
}

Mesh read_stl_bytes(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t count = bytes.size() >= 84 ? little_endian_u32(data + 80) : 0;
  const unsigned long long binary_size = 84 + 50ULL * count;
  if (bytes.size() >= 84 && binary_size == bytes.size()) return read_binary_stl(bytes, name, options, count);
  if (starts_with_solid(bytes)) {
    try {
      return StlAsciiReader(bytes, name, options).read();
    } catch (const FileError& e) {
      if (bytes.size() < 84 || !has_binary_bytes(bytes)) throw;
      throw FileError(std::string(e.what()) +
                      " (read as ascii STL since it starts with 'solid'; as binary STL its size " +
                      count_text(static_cast<long long>(bytes.size())) + " would need to be 84 + 50 × " +
                      count_text(count) + " = " + count_text(static_cast<long long>(binary_size)) + " bytes)");
    }
  }
  if (bytes.empty()) fail_in(name, "empty file: not an STL file");
  if (bytes.size() < 84) {
    fail_in(name, "not an STL file: no 'solid' at the start, and too short for binary STL (84 bytes at least)");
  }
  fail_in(name, "binary STL: the header announces " + count_text(count) + " triangles, which take 84 + 50 × " +
                    count_text(count) + " = " + count_text(static_cast<long long>(binary_size)) +
                    " bytes, but the file has " + count_text(static_cast<long long>(bytes.size())) +
                    " (truncated, or not an STL file)");
}

// --- writers ------------------------------------------------------------------------

[[noreturn]] void fail_write(const std::string& name, const std::string& what) { throw FileError(name + ": " + what); }

// What every surface format needs of a mesh: at least one top simplex of
// the dimensions it holds, indices in range, finite positions, and an
// ambient dimension in [min_ambient, max_ambient].
void check_mesh(const Mesh& mesh, const std::string& name, const char* format, bool lines_too, int min_ambient,
                int max_ambient) {
  const Index rows = static_cast<Index>(mesh.vertices.rows());
  const int ambient = static_cast<int>(mesh.vertices.cols());
  if (mesh.simplices.rows() == 0) fail_write(name, "no top simplices to write: the reader would refuse an empty mesh");
  if (ambient < min_ambient || ambient > max_ambient) {
    const std::string holds = min_ambient == max_ambient
                                  ? std::to_string(min_ambient) + "D"
                                  : std::to_string(min_ambient) + "D to " + std::to_string(max_ambient) + "D";
    fail_write(name, std::string(format) + " stores " + holds + " positions, not " + std::to_string(ambient) + "D");
  }
  const int n = mesh.dimension();
  if (n != 2 && !(lines_too && n == 1)) {
    fail_write(name, std::string(format) + " stores triangles" + (lines_too ? " or line segments" : "") + ", not " +
                         std::to_string(n) + "-simplices");
  }
  for (Index i = 0; i < rows; ++i) {
    if (!mesh.vertices.row(i).allFinite()) {
      fail_write(name, "vertex " + std::to_string(i + mesh.index_base) + " has a coordinate that is not finite");
    }
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    for (Index j = 0; j < mesh.simplices.cols(); ++j) {
      const int v = mesh.simplices(t, j);
      if (v < 0 || v >= rows) {
        fail_write(name, mesh.element_name + " " + std::to_string(t + mesh.index_base) + ": vertex " +
                             std::to_string(v) + " is not a row of the " + std::to_string(rows) + " vertices");
      }
    }
  }
}

// A degree-0 field on the file's vertex rows: the complex's value at the
// row's vertex, NaN where the complex leaves the row out.
Eigen::VectorXd values_on_rows(const Field& field, const Eigen::VectorXi& vertex_of_input, Index num_vertices,
                               const std::string& name) {
  if (field.values.size() != num_vertices) {
    fail_write(name, "field " + quote(field.name) + " of degree 0 has " + std::to_string(field.values.size()) +
                         " values; the complex has " + std::to_string(num_vertices) + " vertices");
  }
  Eigen::VectorXd rows(vertex_of_input.size());
  for (Eigen::Index r = 0; r < vertex_of_input.size(); ++r) {
    rows[r] = vertex_of_input[r] >= 0 ? field.values[vertex_of_input[r]] : std::numeric_limits<double>::quiet_NaN();
  }
  return rows;
}

// Opens `path`, has `write` fill it, and reports a failure naming the file.
template <class Write>
void write_to_file(const std::string& path, Write&& write) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FileError("cannot open '" + path + "' for writing: " + std::strerror(errno));
  write(out);
  out.close();
  if (!out) throw FileError("cannot write '" + path + "': " + std::strerror(errno));
}

template <class Write>
void write_to_stream(std::ostream& out, const std::string& name, Write&& write) {
  write(out);
  if (!out) throw FileError(name + ": write failed");
}

// x y z of a row, with z = 0 for 2D positions.
void write_position(BufferedWriter& w, const Mesh& mesh, Index row) {
  for (Index c = 0; c < 3; ++c) {
    if (c) w.text(" ");
    w.number(c < mesh.vertices.cols() ? mesh.vertices(row, c) : 0.0);
  }
}

// --- OBJ writer

// The checked plan of an OBJ file: its one degree-0 field on the rows, if any.
struct ObjPlan {
  const Field* field = nullptr;
  Eigen::VectorXd field_rows;
};

ObjPlan plan_obj(const Mesh& mesh, const WriteOptions& options, const std::string& name) {
  check_mesh(mesh, name, "OBJ", true, 2, 3);
  ObjPlan plan;
  for (const Field& field : options.fields) {
    if (field.degree != 0) {
      fail_write(name, "OBJ holds one field of degree 0 (as the vt u-coordinate), not field " + quote(field.name) +
                           " of degree " + std::to_string(field.degree) + " (write PLY or VTU)");
    }
    if (plan.field != nullptr) {
      fail_write(name, "OBJ holds one field of degree 0 (as the vt u-coordinate): field " + quote(field.name) +
                           " is a second one (write PLY or VTU)");
    }
    plan.field = &field;
  }
  if (plan.field != nullptr) {
    const SimplicialComplex complex = mesh.complex();
    plan.field_rows = values_on_rows(*plan.field, complex.vertex_of_input(), complex.num_vertices(), name);
  }
  return plan;
}

void write_obj_checked(std::ostream& out, const Mesh& mesh, const ObjPlan& plan) {
  BufferedWriter w(out);
  w.text("# OBJ written by dec: ");
  w.number(static_cast<long long>(mesh.vertices.rows()));
  w.text(mesh.dimension() == 2 ? " vertices, triangles as f\n" : " vertices, segments as l\n");
  if (plan.field != nullptr) {
    w.text("# vt u-coordinate = field ");
    w.text(quote(plan.field->name));
    w.text(" (degree 0, one value per vertex; nan where no element uses the vertex)\n");
  }
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    w.text("v ");
    write_position(w, mesh, i);
    w.text("\n");
  }
  for (Eigen::Index i = 0; i < plan.field_rows.size(); ++i) {
    w.text("vt ");
    w.number(plan.field_rows[i]);
    w.text(" 0\n");
  }
  const char* keyword = mesh.dimension() == 2 ? "f" : "l";
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    w.text(keyword);
    for (Index j = 0; j < mesh.simplices.cols(); ++j) {
      const long long v = static_cast<long long>(mesh.simplices(t, j)) + 1;
      w.text(" ");
      w.number(v);
      if (plan.field != nullptr) {
        w.text("/");
        w.number(v);
      }
    }
    w.text("\n");
  }
  w.flush();
}

// --- OFF writer

void write_off_checked(std::ostream& out, const Mesh& mesh) {
  BufferedWriter w(out);
  const Index ambient = static_cast<Index>(mesh.vertices.cols());
  if (ambient == 4) {
    w.text("4OFF\n");
  } else if (ambient > 3 || ambient == 1) {
    w.text("nOFF\n");
    w.number(static_cast<long long>(ambient));
    w.text("\n");
  } else {
    w.text("OFF\n");
  }
  w.number(static_cast<long long>(mesh.vertices.rows()));
  w.text(" ");
  w.number(static_cast<long long>(mesh.simplices.rows()));
  w.text(" 0\n");
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    if (ambient == 2) {
      write_position(w, mesh, i);
    } else {
      for (Index c = 0; c < ambient; ++c) {
        if (c) w.text(" ");
        w.number(mesh.vertices(i, c));
      }
    }
    w.text("\n");
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    w.text("3");
    for (Index j = 0; j < 3; ++j) {
      w.text(" ");
      w.number(static_cast<long long>(mesh.simplices(t, j)));
    }
    w.text("\n");
  }
  w.flush();
}

// --- PLY writer

struct PlyPlan {
  std::vector<std::pair<std::string, Eigen::VectorXd>> vertex_fields;  // on the rows
  std::vector<std::pair<std::string, const Eigen::VectorXd*>> face_fields;
};

bool is_ply_word(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u > 0x20 && u < 0x7f;
  });
}

PlyPlan plan_ply(const Mesh& mesh, const WriteOptions& options, const std::string& name) {
  check_mesh(mesh, name, "PLY", false, 2, 3);
  PlyPlan plan;
  const int n = mesh.dimension();
  std::optional<SimplicialComplex> complex;
  std::vector<std::string> vertex_names = {"x", "y", "z"}, face_names = {"vertex_indices"};
  for (const Field& field : options.fields) {
    if (field.degree != 0 && field.degree != n) {
      fail_write(name, "PLY holds fields of degree 0 (vertex properties) and " + std::to_string(n) +
                           " (face properties), not field " + quote(field.name) + " of degree " +
                           std::to_string(field.degree) + " (write VTU)");
    }
    std::vector<std::string>& names = field.degree == 0 ? vertex_names : face_names;
    if (!is_ply_word(field.name)) {
      fail_write(name, "field " + quote(field.name) + ": a PLY property name is one word of printable characters");
    }
    if (std::find(names.begin(), names.end(), field.name) != names.end()) {
      fail_write(name, "field " + quote(field.name) + ": the PLY " + (field.degree == 0 ? "vertex" : "face") +
                           " element already has a property of that name");
    }
    names.push_back(field.name);
    if (field.degree == 0) {
      if (!complex) complex.emplace(mesh.complex());
      plan.vertex_fields.emplace_back(field.name,
                                      values_on_rows(field, complex->vertex_of_input(), complex->num_vertices(), name));
    } else {
      if (field.values.size() != mesh.simplices.rows()) {
        fail_write(name, "field " + quote(field.name) + " of degree " + std::to_string(n) + " has " +
                             std::to_string(field.values.size()) + " values; the mesh has " +
                             std::to_string(mesh.simplices.rows()) + " top simplices");
      }
      plan.face_fields.emplace_back(field.name, &field.values);
    }
  }
  return plan;
}

// Little-endian bytes of a value, whatever the host.
template <class T>
void put_little_endian(BufferedWriter& w, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!host_is_little_endian()) std::reverse(bytes, bytes + sizeof(T));
  w.bytes(bytes, sizeof(T));
}

void write_ply_checked(std::ostream& out, const Mesh& mesh, const PlyPlan& plan, bool binary) {
  BufferedWriter w(out);
  w.text(binary ? "ply\nformat binary_little_endian 1.0\n" : "ply\nformat ascii 1.0\n");
  w.text("comment written by dec\nelement vertex ");
  w.number(static_cast<long long>(mesh.vertices.rows()));
  w.text("\nproperty double x\nproperty double y\nproperty double z\n");
  for (const auto& field : plan.vertex_fields) {
    w.text("property double ");
    w.text(field.first);
    w.text("\n");
  }
  w.text("element face ");
  w.number(static_cast<long long>(mesh.simplices.rows()));
  w.text("\nproperty list uchar int vertex_indices\n");
  for (const auto& field : plan.face_fields) {
    w.text("property double ");
    w.text(field.first);
    w.text("\n");
  }
  w.text("end_header\n");
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    if (binary) {
      for (Index c = 0; c < 3; ++c) put_little_endian(w, c < mesh.vertices.cols() ? mesh.vertices(i, c) : 0.0);
      for (const auto& field : plan.vertex_fields) put_little_endian(w, field.second[i]);
    } else {
      write_position(w, mesh, i);
      for (const auto& field : plan.vertex_fields) {
        w.text(" ");
        w.number(field.second[i]);
      }
      w.text("\n");
    }
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    if (binary) {
      put_little_endian(w, static_cast<std::uint8_t>(3));
      for (Index j = 0; j < 3; ++j) put_little_endian(w, static_cast<std::int32_t>(mesh.simplices(t, j)));
      for (const auto& field : plan.face_fields) put_little_endian(w, (*field.second)[t]);
    } else {
      w.text("3");
      for (Index j = 0; j < 3; ++j) {
        w.text(" ");
        w.number(static_cast<long long>(mesh.simplices(t, j)));
      }
      for (const auto& field : plan.face_fields) {
        w.text(" ");
        w.number((*field.second)[t]);
      }
      w.text("\n");
    }
  }
  w.flush();
}

// --- STL writer

void check_stl(const Mesh& mesh, const WriteOptions& options, const std::string& name) {
  detail::require_no_fields(name, "STL", options);
  check_mesh(mesh, name, "STL", false, 2, 3);
  if (!options.binary) return;
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    for (Index c = 0; c < mesh.vertices.cols(); ++c) {
      if (std::fabs(mesh.vertices(i, c)) > FLT_MAX) {
        fail_write(name, "vertex " + std::to_string(i + mesh.index_base) + ": coordinate " +
                             number_text(mesh.vertices(i, c)) + " does not fit binary STL's float32 (write ascii STL)");
      }
    }
  }
}

// The unit right-hand normal of a triangle, 0 when it is degenerate.
Eigen::Vector3d facet_normal(const Mesh& mesh, Index t) {
  Eigen::Vector3d p[3];
  for (int k = 0; k < 3; ++k) {
    for (Index c = 0; c < 3; ++c) p[k][c] = c < mesh.vertices.cols() ? mesh.vertices(mesh.simplices(t, k), c) : 0.0;
  }
  const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0];
  const Eigen::Vector3d normal(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
  const double length = normal.norm();
  return length > 0 && std::isfinite(length) ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::Zero();
}

void write_stl_checked(std::ostream& out, const Mesh& mesh, bool binary) {
  BufferedWriter w(out);
  if (binary) {
    // Not "solid…": readers that look at the first bytes must not take it for ascii.
    char header[80];
    std::memset(header, ' ', sizeof header);
    const char title[] = "binary STL written by dec";
    std::memcpy(header, title, sizeof title - 1);
    w.bytes(header, sizeof header);
    put_little_endian(w, static_cast<std::uint32_t>(mesh.simplices.rows()));
  } else {
    w.text("solid dec\n");
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    const Eigen::Vector3d normal = facet_normal(mesh, t);
    if (binary) {
      for (int c = 0; c < 3; ++c) put_little_endian(w, static_cast<float>(normal[c]));
      for (int k = 0; k < 3; ++k) {
        for (Index c = 0; c < 3; ++c) {
          put_little_endian(
              w, static_cast<float>(c < mesh.vertices.cols() ? mesh.vertices(mesh.simplices(t, k), c) : 0.0));
        }
      }
      put_little_endian(w, static_cast<std::uint16_t>(0));
    } else {
      w.text(" facet normal ");
      for (int c = 0; c < 3; ++c) {
        if (c) w.text(" ");
        w.number(normal[c]);
      }
      w.text("\n  outer loop\n");
      for (int k = 0; k < 3; ++k) {
        w.text("   vertex ");
        write_position(w, mesh, mesh.simplices(t, k));
        w.text("\n");
      }
      w.text("  endloop\n endfacet\n");
    }
  }
  if (!binary) w.text("endsolid dec\n");
  w.flush();
}

}  // namespace

// --- public functions ----------------------------------------------------------------

Mesh read_obj(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  return ObjReader(text, name, options).read();
}
Mesh read_obj(const std::string& path, const ReadOptions& options) {
  return read_obj(detail::read_file(path), path, options);
}
Mesh read_obj(std::istream& in, const std::string& name, const ReadOptions& options) {
  return read_obj(detail::read_stream(in, name), name, options);
}

Mesh read_off(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  require_single_mesh(name, "OFF", options);
  return OffReader(text, name, options).read();
}
Mesh read_off(const std::string& path, const ReadOptions& options) {
  return read_off(detail::read_file(path), path, options);
}
Mesh read_off(std::istream& in, const std::string& name, const ReadOptions& options) {
  return read_off(detail::read_stream(in, name), name, options);
}

Mesh read_ply(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  require_single_mesh(name, "PLY", options);
  return PlyReader(text, name, options).read();
}
Mesh read_ply(const std::string& path, const ReadOptions& options) {
  return read_ply(detail::read_file(path), path, options);
}
Mesh read_ply(std::istream& in, const std::string& name, const ReadOptions& options) {
  return read_ply(detail::read_stream(in, name), name, options);
}

Mesh read_stl(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  return read_stl_bytes(bytes, name, options);
}
Mesh read_stl(const std::string& path, const ReadOptions& options) {
  return read_stl_bytes(detail::read_file(path), path, options);
}
Mesh read_stl(std::istream& in, const std::string& name, const ReadOptions& options) {
  return read_stl_bytes(detail::read_stream(in, name), name, options);
}

void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const ObjPlan plan = plan_obj(mesh, options, path);
  write_to_file(path, [&](std::ostream& out) { write_obj_checked(out, mesh, plan); });
}
void write_obj(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "OBJ output";
  const ObjPlan plan = plan_obj(mesh, options, name);
  write_to_stream(out, name, [&](std::ostream& o) { write_obj_checked(o, mesh, plan); });
}

void write_off(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  detail::require_no_fields(path, "OFF", options);
  check_mesh(mesh, path, "OFF", false, 1, 64);
  write_to_file(path, [&](std::ostream& out) { write_off_checked(out, mesh); });
}
void write_off(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "OFF output";
  detail::require_no_fields(name, "OFF", options);
  check_mesh(mesh, name, "OFF", false, 1, 64);
  write_to_stream(out, name, [&](std::ostream& o) { write_off_checked(o, mesh); });
}

void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const PlyPlan plan = plan_ply(mesh, options, path);
  write_to_file(path, [&](std::ostream& out) { write_ply_checked(out, mesh, plan, options.binary); });
}
void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "PLY output";
  const PlyPlan plan = plan_ply(mesh, options, name);
  write_to_stream(out, name, [&](std::ostream& o) { write_ply_checked(o, mesh, plan, options.binary); });
}

void write_stl(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  check_stl(mesh, options, path);
  write_to_file(path, [&](std::ostream& out) { write_stl_checked(out, mesh, options.binary); });
}
void write_stl(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "STL output";
  check_stl(mesh, options, name);
  write_to_stream(out, name, [&](std::ostream& o) { write_stl_checked(o, mesh, options.binary); });
}

namespace detail {

std::vector<FormatEntry> surface_formats() {
  // Lambdas pick the path overloads.
  return {
      {"obj",
       {"obj"},
       [](const std::string& path, const ReadOptions& options) { return read_obj(path, options); },
       [](const std::string& path, const Mesh& mesh, const WriteOptions& options) { write_obj(path, mesh, options); }},
      {"off",
       {"off"},
       [](const std::string& path, const ReadOptions& options) { return read_off(path, options); },
       [](const std::string& path, const Mesh& mesh, const WriteOptions& options) { write_off(path, mesh, options); }},
      {"ply",
       {"ply"},
       [](const std::string& path, const ReadOptions& options) { return read_ply(path, options); },
       [](const std::string& path, const Mesh& mesh, const WriteOptions& options) { write_ply(path, mesh, options); }},
      {"stl",
       {"stl"},
       [](const std::string& path, const ReadOptions& options) { return read_stl(path, options); },
       [](const std::string& path, const Mesh& mesh, const WriteOptions& options) { write_stl(path, mesh, options); }},
  };
}

}  // namespace detail

}  // namespace dec::io
