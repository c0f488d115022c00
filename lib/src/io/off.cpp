/// @file io/off.cpp
/// OFF reader and writer (docs/io-surface.md): [ST][C][N][4][n]OFF
/// headers, positions of any dimension up to 64.
/// The shared pieces are surface_support.hpp's.

#include <dec/error.hpp>
#include <dec/io/surface.hpp>

#include "io_support.hpp"
#include "surface_support.hpp"
#include "../count_text.hpp"
#include "text_io.hpp"

#include <algorithm>
#include <cmath>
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
      fail("data after the last of the " + with_commas(num_faces_) + " faces (" + quote(token) +
           "): the counts line announces fewer faces than the file has");
    }
    faces_.triangulate_polygons(coordinates_, dimension_, 0, [&](const PendingPolygon& polygon, const std::string& reason) {
      fail_at(name_, static_cast<int>(polygon.where), "face " + std::to_string(polygon.number) + ": " + reason);
    });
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
          fail("unexpected end of file in the vertices (read " + with_commas(i) + " of " + with_commas(num_vertices_) +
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
        fail("unexpected end of file in the faces (read " + with_commas(f) + " of " + with_commas(num_faces_) + ")");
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
      if (const FaceCheck check = faces_.add(corners_, f, tokens_.line()); check.kind != FaceCheck::Ok) {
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

// --- writer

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

}  // namespace

Mesh read_off(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  require_single_mesh(name, "OFF", options);
  return OffReader(text, name, options).read();
}
Mesh read_off(const std::string& path, const ReadOptions& options) {
  return detail::read_path(read_off, path, options);
}
Mesh read_off(std::istream& in, const std::string& name, const ReadOptions& options) {
  return detail::read_from(read_off, in, name, options);
}

void write_off(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  detail::require_no_fields(path, "OFF", options);
  check_mesh(mesh, path, "OFF", false, 1, 64);
  detail::write_file(path, [&](std::ostream& out) { write_off_checked(out, mesh); });
}
void write_off(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "OFF output";
  detail::require_no_fields(name, "OFF", options);
  check_mesh(mesh, name, "OFF", false, 1, 64);
  detail::write_stream(out, name, [&](std::ostream& o) { write_off_checked(o, mesh); });
}

}  // namespace dec::io
