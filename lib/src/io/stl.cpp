/// @file io/stl.cpp
/// STL reader and writer (docs/io-surface.md), ascii and binary. STL
/// shares no vertices: the corners are merged while reading, by an
/// ExactPositionIndex on their exact positions (so 3·10^6 corners are
/// never stored), then optionally within a tolerance by
/// merge_coincident_vertices (io/merge.hpp).
/// The shared pieces are surface_support.hpp's.

#include <dec/error.hpp>
#include <dec/io/merge.hpp>
#include <dec/io/surface.hpp>

#include "position_index.hpp"
#include "io_support.hpp"
#include "surface_support.hpp"
#include "../count_text.hpp"
#include "text_io.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dec::io {

// Written in terms of the shared pieces (surface_support.hpp, text_io.hpp).
using namespace detail;
using dec::detail::with_commas;

namespace {

// The facets read (selected) from an STL file, their corners merged exactly.
struct StlFacets {
  detail::ExactPositionIndex vertices{3};
  IndexRows triangles;  // 3 exact-vertex ids per facet
  // Ascii only: each facet's line and its number in the file (the
  // selection of solids makes rows and numbers differ), for the message
  // of a facet whose corners merge. Kept for every facet only with a
  // merge tolerance: without one, the first facet with two equal corners
  // is the only one a message can name, and ascii reading keeps its line
  // and number alone (12 bytes a facet less).
  bool ascii = false;
  std::vector<int> lines;
  std::vector<long long> numbers;
  long long repeat_row = -1;  // the first facet with exactly equal corners, if not kept above
  int repeat_line = 0;
  long long repeat_number = 0;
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
  const int exact = facets.vertices.size();
  mesh.warnings.push_back("merged " + with_commas(static_cast<long long>(facets.triangles.size())) + " corners into " +
                          with_commas(exact) + " vertices at exactly equal positions");
  const bool merging = options.merge_tolerance > 0 && exact > 1;
  // Each array is freed as soon as the mesh holds it: a read ends with the
  // mesh's arrays and little more in memory.
  facets.vertices.release_table();
  // Without a merge, the rows of mesh.vertices are the exact ids, and the
  // positions are given back as they are copied.
  if (merging) {
    mesh.vertices = positions_from(facets.vertices.positions(), 3);
  } else {
    mesh.vertices = positions_from_consuming(facets.vertices.positions(), 3);
  }
  mesh.simplices = facets.triangles.take(3);
  IndexMatrix exact_ids;  // with a merge: the exact ids it replaces
  if (merging) {
    exact_ids = mesh.simplices;
    const double diagonal = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
    if (!std::isfinite(diagonal)) {
      fail_in(name, "merge_tolerance: the bounding-box diagonal of the facets overflows a double");
    }
    const MergeReport report = merge_coincident_vertices(mesh.vertices, mesh.simplices, options.merge_tolerance);
    const auto short_number = [](double x) {  // a message's figures to 6 digits
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", x);
      return std::string(text);
    };
    mesh.warnings.push_back("merged " + with_commas(report.vertices_before) + " vertices into " +
                            with_commas(report.vertices_after) + " closer than merge_tolerance " +
                            number_text(options.merge_tolerance) + " × the bounding-box diagonal " +
                            short_number(diagonal) + " = " + short_number(options.merge_tolerance * diagonal));
  }
  const IndexMatrix& exact_rows = merging ? exact_ids : mesh.simplices;
  const auto exact_position = [&](int id) {
    if (merging) return position_text(&facets.vertices.positions()[3 * static_cast<std::size_t>(id)]);
    const double p[3] = {mesh.vertices(id, 0), mesh.vertices(id, 1), mesh.vertices(id, 2)};
    return position_text(p);
  };
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      if (mesh.simplices(t, a) != mesh.simplices(t, b)) continue;
      const bool kept = !facets.numbers.empty();
      const bool repeat = !kept && facets.ascii && t == facets.repeat_row;
      const long long number = kept     ? facets.numbers[static_cast<std::size_t>(t)]
                               : repeat ? facets.repeat_number
                                        : static_cast<long long>(t);
      std::string what = "facet " + std::to_string(number) + ": corners " + std::to_string(std::min(a, b) + 1) +
                         " and " + std::to_string(std::max(a, b) + 1);
      if (exact_rows(t, a) == exact_rows(t, b)) {
        what += " are at the same position " + exact_position(exact_rows(t, a)) + " (a zero-area facet)";
      } else {
        what += " merge within merge_tolerance (a zero-area facet after merging)";
      }
      if (kept) fail_at(name, facets.lines[static_cast<std::size_t>(t)], what);
      if (repeat) fail_at(name, facets.repeat_line, what);
      fail_in(name, what);
    }
  }
  mesh.source = name;
  mesh.element_name = "facet";
  mesh.index_base = 0;
  mesh.renumbered = true;
  return mesh;
}

// Facets between calls of release_read(), which gives back the pages of a
// mapped file parsed so far (mapped_file.hpp).
constexpr unsigned release_mask = (1u << 12) - 1;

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
    fail_in(name, "binary STL: " + with_commas(count) + " triangles are more than an int can number");
  }
  StlFacets facets;
  facets.triangles.reserve(3 * static_cast<std::size_t>(count));
  // Room for every corner (address space only until used), a table for
  // the usual closed surface (a vertex per six corners).
  facets.vertices.reserve(3 * static_cast<std::size_t>(count), static_cast<std::size_t>(count) / 2);
  const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 84;
  for (std::uint32_t t = 0; t < count; ++t, p += 50) {
    if ((t & release_mask) == 0) release_read(reinterpret_cast<const char*>(p));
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
      : tokens_(text, '\0'), name_(name), options_(options) {
    facets_.ascii = true;
    keep_lines_ = options.merge_tolerance > 0;
    // Room (address space until used) for as many facets as the text could
    // hold: 21 tokens and their separators, 86 bytes at least. The hash
    // table is not reserved: it is written as it is allocated.
    const std::size_t facets = text.size() / 86;
    facets_.triangles.reserve(3 * facets);
    facets_.vertices.reserve(3 * facets, 0);
  }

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
      if ((number_ & release_mask) == 0) release_read(tokens_.position());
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
      facets_.triangles.append(ids, 3);
      if (keep_lines_) {
        facets_.lines.push_back(line);
        facets_.numbers.push_back(number_);
      } else if (facets_.repeat_row < 0 && (ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0])) {
        facets_.repeat_row = static_cast<long long>(facets_.triangles.size() / 3 - 1);
        facets_.repeat_line = line;
        facets_.repeat_number = number_;
      }
    }
    ++number_;
  }

  Tokenizer tokens_;
  const std::string& name_;
  const ReadOptions& options_;
  StlFacets facets_;
  std::vector<std::string> solids_;
  bool any_selected_ = false;
  bool keep_lines_ = false;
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

// A stream's length from its start (text_io.hpp, Extent): a binary STL
// declares it, 84 + 50 × its triangle count; an ascii one does not (nor
// a binary one whose header begins with "solid": the size rule decides).
Extent stl_extent(std::string_view start) {
  if (start.size() < 84 || starts_with_solid(start)) return {};
  const std::uint32_t count = little_endian_u32(reinterpret_cast<const unsigned char*>(start.data()) + 80);
  const unsigned long long bytes = 84 + 50ULL * count;
  Extent e;
  e.bytes = static_cast<std::size_t>(std::min<unsigned long long>(bytes, Extent::unknown - 1));
  e.declared = "a binary STL of " + with_commas(count) + " triangles: 84 + 50 × " + with_commas(count) + " bytes";
  return e;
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
                      with_commas(static_cast<long long>(bytes.size())) + " would need to be 84 + 50 × " +
                      with_commas(count) + " = " + with_commas(static_cast<long long>(binary_size)) + " bytes)");
    }
  }
  if (bytes.empty()) fail_in(name, "empty file: not an STL file");
  if (bytes.size() < 84) {
    fail_in(name, "not an STL file: no 'solid' at the start, and too short for binary STL (84 bytes at least)");
  }
  fail_in(name, "binary STL: the header announces " + with_commas(count) + " triangles, which take 84 + 50 × " +
                    with_commas(count) + " = " + with_commas(static_cast<long long>(binary_size)) +
                    " bytes, but the file has " + with_commas(static_cast<long long>(bytes.size())) +
                    " (truncated, or not an STL file)");
}

// --- writer

void check_stl(const Mesh& mesh, const WriteOptions& options, const std::string& name) {
  detail::require_no_fields(name, "STL", options);
  check_mesh(mesh, name, "STL", false, 2, 3);
  if (!options.binary) return;
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    for (Index c = 0; c < mesh.vertices.cols(); ++c) {
      if (std::fabs(mesh.vertices(i, c)) > FLT_MAX) {
        fail_in(name, "vertex " + std::to_string(i + mesh.index_base) + ": coordinate " +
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

Mesh read_stl(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  return read_stl_bytes(bytes, name, options);
}
Mesh read_stl(const std::string& path, const ReadOptions& options) {
  return detail::read_path(read_stl, path, options, stl_extent);
}
Mesh read_stl(std::istream& in, const std::string& name, const ReadOptions& options) {
  return detail::read_from(read_stl, in, name, options, stl_extent);
}

void write_stl(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  check_stl(mesh, options, path);
  detail::write_file(path, [&](std::ostream& out) { write_stl_checked(out, mesh, options.binary); });
}
void write_stl(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "STL output";
  check_stl(mesh, options, name);
  detail::write_stream(out, name, [&](std::ostream& o) { write_stl_checked(o, mesh, options.binary); });
}

}  // namespace dec::io
