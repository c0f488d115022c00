/// @file io/medit.cpp
/// Medit `.mesh` ASCII reader and writer. The reader maps the file
/// (mapped_file.hpp: read into memory when it is not a regular file),
/// tokenizes it with pointers (files of millions of tetrahedra must read
/// in about a second) and gives back the pages it has parsed; it checks syntax, counts, index ranges and
/// finiteness, and leaves combinatorial checks (repeated vertices,
/// duplicate simplices) to Mesh::complex().

#include <dec/error.hpp>
#include <dec/io/medit.hpp>

#include "mapped_file.hpp"
#include "text_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <limits>
#include <memory>
#include <ostream>
#include <string_view>

namespace dec::io {
namespace {

using detail::BufferedWriter;
using detail::equals_ignoring_case;
using detail::parse_double;
using detail::parse_integer;
using detail::Parsed;
using detail::quote;
using detail::real_problem;
using detail::release_read;
using detail::Tokenizer;

// --- keywords -----------------------------------------------------------

enum class Kind {
  Version,        // MeshVersionFormatted v
  Dimension,      // Dimension d
  Vertices,       // count, then d coordinates + ref each
  Simplices,      // count, then `arity` vertex indices + ref each
  VertexList,     // count, then one vertex index each (checked, skipped)
  EdgeList,       // count, then one edge index each (checked, skipped)
  NonSimplicial,  // rejected
  End,
};

struct Keyword {
  const char* name;
  Kind kind;
  int arity;  // vertices per element, for Kind::Simplices
};

constexpr Keyword keywords[] = {
    {"MeshVersionFormatted", Kind::Version, 0},
    {"Dimension", Kind::Dimension, 0},
    {"Vertices", Kind::Vertices, 0},
    {"Edges", Kind::Simplices, 2},
    {"Triangles", Kind::Simplices, 3},
    {"Tetrahedra", Kind::Simplices, 4},
    {"Corners", Kind::VertexList, 0},
    {"RequiredVertices", Kind::VertexList, 0},
    {"Ridges", Kind::EdgeList, 0},
    {"RequiredEdges", Kind::EdgeList, 0},
    {"Quadrilaterals", Kind::NonSimplicial, 0},
    {"Hexahedra", Kind::NonSimplicial, 0},
    {"Prisms", Kind::NonSimplicial, 0},
    {"Pentahedra", Kind::NonSimplicial, 0},
    {"Pyramids", Kind::NonSimplicial, 0},
    {"End", Kind::End, 0},
};
constexpr int num_keywords = static_cast<int>(std::size(keywords));
constexpr int vertices_keyword = 2;
static_assert(std::string_view(keywords[vertices_keyword].name) == "Vertices");

// Block keyword for simplices of dimension k (1..3).
const char* simplex_keyword(int k) {
  static const char* const names[] = {nullptr, "Edges", "Triangles", "Tetrahedra"};
  return names[k];
}

// Index into `keywords`, or -1.
int find_keyword(std::string_view token) {
  for (int i = 0; i < num_keywords; ++i) {
    if (equals_ignoring_case(token, keywords[i].name)) return i;
  }
  return -1;
}

// --- tokens ---------------------------------------------------------------

// "out of range 1..n", or why no index can be in range.
std::string range_text(long long n, const char* what) {
  if (n == 0) return std::string("out of range (the file has no ") + what + ")";
  return "out of range 1.." + std::to_string(n);
}

// --- reader -----------------------------------------------------------------

struct SimplexBlock {
  IndexMatrix simplices;
  Eigen::VectorXi labels;
};

// An edge index of Ridges/RequiredEdges that can only be checked once the
// Edges count is known: the largest one and where it was.
struct PendingEdgeIndex {
  long long index = 0;
  int line = 0;
  const char* keyword = nullptr;  // Ridges or RequiredEdges
  Index entry = 0;                // 0-based
};

class MeditReader {
 public:
  MeditReader(std::string_view text, const std::string& name) : tokens_(text), name_(name) {}

  Mesh read() {
    for (std::string_view token = tokens_.next(); !token.empty(); token = tokens_.next()) {
      const int id = find_keyword(token);
      if (id < 0) fail_unknown(token);
      const Keyword& keyword = keywords[id];
      if (keyword.kind == Kind::End) break;
      if (first_line_[id] != 0) {
        fail(std::string("second ") + keyword.name + " block (first at line " +
             std::to_string(first_line_[id]) + ")");
      }
      first_line_[id] = tokens_.line();
      read_block(keyword);
      if (keyword.kind != Kind::Version && keyword.kind != Kind::Dimension) previous_block_ = keyword.name;
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw FileError(name_ + ":" + std::to_string(tokens_.line()) + ": " + what);
  }

  [[noreturn]] void fail_unknown(std::string_view token) const {
    double number;
    if (parse_double(token, number) != Parsed::NotANumber && previous_block_ != nullptr) {
      fail("number " + quote(token) + " where a keyword belongs (too many entries for the " +
           previous_block_ + " count?)");
    }
    fail("unknown keyword " + quote(token));
  }

  void read_block(const Keyword& keyword) {
    switch (keyword.kind) {
      case Kind::Version: read_version(); break;
      case Kind::Dimension: read_dimension(); break;
      case Kind::Vertices: read_vertices(); break;
      case Kind::Simplices: read_simplices(keyword); break;
      case Kind::VertexList: read_vertex_list(keyword); break;
      case Kind::EdgeList: read_edge_list(keyword); break;
      case Kind::NonSimplicial:
        fail(std::string(keyword.name) + ": non-simplicial elements are not supported");
      case Kind::End: break;  // read() stops before it
    }
  }

  // The token after a keyword, e.g. the version number.
  std::string_view value_of(const char* keyword) {
    const std::string_view token = tokens_.next();
    if (token.empty()) fail(std::string("unexpected end of file after ") + keyword);
    return token;
  }

  void read_version() {
    const std::string_view token = value_of("MeshVersionFormatted");
    long long version = 0;
    if (parse_integer(token, version) != Parsed::Ok || (version != 1 && version != 2)) {
      fail("MeshVersionFormatted " + quote(token) + " is not supported (1 or 2)");
    }
  }

  void read_dimension() {
    const std::string_view token = value_of("Dimension");
    long long dimension = 0;
    if (parse_integer(token, dimension) != Parsed::Ok || (dimension != 2 && dimension != 3)) {
      fail("Dimension " + quote(token) + " is not supported (2 or 3)");
    }
    dimension_ = static_cast<int>(dimension);
  }

  Index read_count(const char* keyword) {
    const std::string_view token = tokens_.next();
    if (token.empty()) fail(std::string("unexpected end of file: expected the ") + keyword + " count");
    long long count = 0;
    const Parsed parsed = parse_integer(token, count);
    if (parsed == Parsed::NotANumber) fail(std::string(keyword) + " count " + quote(token) + " is not an integer");
    if (count < 0) fail(std::string(keyword) + " count " + std::string(token) + " is negative");
    if (parsed == Parsed::OutOfRange || count > std::numeric_limits<Index>::max()) {
      fail(std::string(keyword) + " count " + quote(token) + " is too large");
    }
    return static_cast<Index>(count);
  }

  // Rows to allocate for `count` records of `tokens_per_record` numbers.
  // Each number takes at least one character and one separator, so no
  // more than remaining/(2·tokens) records can follow; a larger count is a
  // truncated (or hostile) file, and allocating it could exhaust memory.
  // Parsing stops at the end of the file before a row past this bound.
  Index rows_to_allocate(Index count, int tokens_per_record) const {
    const std::size_t fit = tokens_.remaining() / (2 * static_cast<std::size_t>(tokens_per_record));
    return static_cast<Index>(std::min<std::size_t>(static_cast<std::size_t>(count), fit));
  }

  // The next number of record `i` (0-based) of a block of `count`.
  std::string_view entry(const char* keyword, Index i, Index count, const char* records) {
    const std::string_view token = tokens_.next();
    if (token.empty()) {
      fail(std::string("unexpected end of file in ") + keyword + " (read " + std::to_string(i) +
           " of " + std::to_string(count) + " " + records + ")");
    }
    return token;
  }

  static std::string element(const char* keyword, Index i) {
    return std::string(keyword) + " " + std::to_string(i + 1);
  }

  int read_label(std::string_view token, const char* keyword, Index i) const {
    long long label = 0;
    const Parsed parsed = parse_integer(token, label);
    if (parsed == Parsed::NotANumber) fail(element(keyword, i) + ": reference " + quote(token) + " is not an integer");
    if (parsed == Parsed::OutOfRange || label < std::numeric_limits<int>::min() ||
        label > std::numeric_limits<int>::max()) {
      fail(element(keyword, i) + ": reference " + quote(token) + " does not fit in an int");
    }
    return static_cast<int>(label);
  }

  // A 1-based vertex index of the file, returned 0-based.
  int read_vertex_index(std::string_view token, const char* keyword, Index i) const {
    long long index = 0;
    const Parsed parsed = parse_integer(token, index);
    if (parsed == Parsed::NotANumber) {
      fail(element(keyword, i) + ": vertex index " + quote(token) + " is not an integer");
    }
    if (parsed == Parsed::OutOfRange || index < 1 || index > vertices_.rows()) {
      fail(element(keyword, i) + ": vertex index " + std::string(token) + " " +
           range_text(vertices_.rows(), "Vertices"));
    }
    return static_cast<int>(index - 1);
  }

  void require_vertices(const char* keyword) const {
    if (first_line_[vertices_keyword] == 0) fail(std::string(keyword) + " before Vertices: missing Vertices block");
  }

  void read_vertices() {
    if (dimension_ == 0) fail("Vertices before Dimension: missing Dimension");
    const Index count = read_count("Vertices");
    const Index rows = rows_to_allocate(count, dimension_ + 1);
    vertices_.resize(rows, dimension_);
    vertex_labels_.resize(rows);
    for (Index i = 0; i < count; ++i) {
      if ((i & release_mask) == 0) release_read(tokens_.position());
      double coordinates[3];
      for (int c = 0; c < dimension_; ++c) {
        const std::string_view token = entry("Vertices", i, count, "vertices");
        const Parsed parsed = parse_double(token, coordinates[c]);
        if (parsed != Parsed::Ok) fail(element("Vertices", i) + ": " + real_problem("coordinate", token, parsed));
      }
      const int label = read_label(entry("Vertices", i, count, "vertices"), "Vertices", i);
      for (int c = 0; c < dimension_; ++c) vertices_(i, c) = coordinates[c];
      vertex_labels_[i] = label;
    }
  }

  void read_simplices(const Keyword& keyword) {
    require_vertices(keyword.name);
    const Index count = read_count(keyword.name);
    const Index rows = rows_to_allocate(count, keyword.arity + 1);
    SimplexBlock& block = blocks_[keyword.arity - 2];
    block.simplices.resize(rows, keyword.arity);
    block.labels.resize(rows);
    for (Index i = 0; i < count; ++i) {
      if ((i & release_mask) == 0) release_read(tokens_.position());
      int simplex[4];
      for (int j = 0; j < keyword.arity; ++j) {
        simplex[j] = read_vertex_index(entry(keyword.name, i, count, "elements"), keyword.name, i);
      }
      const int label = read_label(entry(keyword.name, i, count, "elements"), keyword.name, i);
      std::copy(simplex, simplex + keyword.arity, block.simplices.row(i).data());
      block.labels[i] = label;
    }
  }

  void read_vertex_list(const Keyword& keyword) {
    require_vertices(keyword.name);
    const Index count = read_count(keyword.name);
    for (Index i = 0; i < count; ++i) {
      if ((i & release_mask) == 0) release_read(tokens_.position());
      read_vertex_index(entry(keyword.name, i, count, "entries"), keyword.name, i);
    }
  }

  void read_edge_list(const Keyword& keyword) {
    const Index count = read_count(keyword.name);
    for (Index i = 0; i < count; ++i) {
      if ((i & release_mask) == 0) release_read(tokens_.position());
      const std::string_view token = entry(keyword.name, i, count, "entries");
      long long index = 0;
      const Parsed parsed = parse_integer(token, index);
      if (parsed == Parsed::NotANumber) {
        fail(element(keyword.name, i) + ": edge index " + quote(token) + " is not an integer");
      }
      if (parsed == Parsed::OutOfRange || index < 1) {
        fail(element(keyword.name, i) + ": edge index " + quote(token) + " is out of range");
      }
      if (index > pending_edge_.index) pending_edge_ = {index, tokens_.line(), keyword.name, i};
    }
  }

  Mesh finish() {
    const Index num_edges = blocks_[edges_block].simplices.rows();
    if (pending_edge_.index > num_edges) {
      throw FileError(name_ + ":" + std::to_string(pending_edge_.line) + ": " +
                      element(pending_edge_.keyword, pending_edge_.entry) + ": edge index " +
                      std::to_string(pending_edge_.index) + " " + range_text(num_edges, "Edges"));
    }
    // Empty blocks carry nothing: the top simplices are the highest
    // non-empty block, and empty lower blocks are not label blocks.
    int top = 2;
    while (top >= 0 && blocks_[top].simplices.rows() == 0) --top;
    if (top < 0) throw FileError(name_ + ": no Edges, Triangles or Tetrahedra: empty mesh");

    Mesh mesh;
    mesh.vertices = std::move(vertices_);
    mesh.vertex_labels = std::move(vertex_labels_);
    mesh.simplices = std::move(blocks_[top].simplices);
    mesh.simplex_labels = std::move(blocks_[top].labels);
    for (int b = 0; b < top; ++b) {
      if (blocks_[b].simplices.rows() == 0) continue;
      LabelBlock label_block;
      label_block.name = simplex_keyword(b + 1);
      label_block.dimension = b + 1;
      label_block.simplices = std::move(blocks_[b].simplices);
      label_block.labels = std::move(blocks_[b].labels);
      mesh.label_blocks.push_back(std::move(label_block));
    }
    mesh.source = name_;
    mesh.element_name = simplex_keyword(top + 1);
    mesh.index_base = 1;
    return mesh;
  }

  static constexpr int edges_block = 0;
  // Records between calls of release_read(), which gives back the pages of
  // a mapped file parsed so far (mapped_file.hpp).
  static constexpr Index release_mask = (1 << 12) - 1;

  Tokenizer tokens_;
  const std::string& name_;
  int first_line_[num_keywords] = {};  // line of each keyword's block, 0 if absent
  const char* previous_block_ = nullptr;  // last block with a count, for messages
  int dimension_ = 0;
  PositionMatrix vertices_;
  Eigen::VectorXi vertex_labels_;
  SimplexBlock blocks_[3];  // Edges, Triangles, Tetrahedra: by arity − 2
  PendingEdgeIndex pending_edge_;
};

// --- writer -----------------------------------------------------------------

[[noreturn]] void fail_write(const std::string& name, const std::string& what) {
  throw FileError(name + ": " + what);
}

void check_indices(const IndexMatrix& simplices, Index num_vertices, const std::string& name,
                   const std::string& what, int base) {
  for (Index i = 0; i < simplices.rows(); ++i) {
    for (Index j = 0; j < simplices.cols(); ++j) {
      const int v = simplices(i, j);
      if (v < 0 || v >= num_vertices) {
        fail_write(name, what + " " + std::to_string(i + base) + ": vertex " + std::to_string(v) +
                             " is not a row of the " + std::to_string(num_vertices) + " vertices");
      }
    }
  }
}

void check_labels(const Eigen::VectorXi& labels, Index rows, const std::string& name, const std::string& what) {
  if (labels.size() != 0 && labels.size() != rows) {
    fail_write(name, what + " has " + std::to_string(labels.size()) + " labels for " +
                         std::to_string(rows) + " rows");
  }
}

// Everything a Medit file cannot hold, or the reader would reject, is
// reported before anything is written.
void check_writable(const Mesh& mesh, const std::string& name) {
  const Index num_vertices = static_cast<Index>(mesh.vertices.rows());
  const int ambient = static_cast<int>(mesh.vertices.cols());
  if (ambient != 2 && ambient != 3) {
    fail_write(name, "Medit stores 2D or 3D vertices, not " + std::to_string(ambient) + "D");
  }
  check_labels(mesh.vertex_labels, num_vertices, name, "Vertices");
  if (mesh.simplices.rows() == 0) fail_write(name, "no top simplices: the reader would refuse it as an empty mesh");
  for (Index i = 0; i < num_vertices; ++i) {
    if (!mesh.vertices.row(i).allFinite()) {
      fail_write(name, "vertex " + std::to_string(i + mesh.index_base) + " has a coordinate that is not finite");
    }
  }
  const int n = mesh.dimension();
  if (n < 1 || n > 3) {
    fail_write(name, "Medit stores edges, triangles or tetrahedra, not " + std::to_string(n) + "-simplices");
  }
  check_indices(mesh.simplices, num_vertices, name, mesh.element_name, mesh.index_base);
  check_labels(mesh.simplex_labels, static_cast<Index>(mesh.simplices.rows()), name, mesh.element_name);
  bool dimension_used[4] = {false, false, false, false};
  dimension_used[n] = true;
  for (const LabelBlock& block : mesh.label_blocks) {
    if (block.dimension != block.simplices.cols() - 1) {
      fail_write(name, "label block " + block.name + " of dimension " + std::to_string(block.dimension) +
                           " has " + std::to_string(block.simplices.cols()) + " vertices per row");
    }
    if (block.dimension < 1 || block.dimension > 3) {
      fail_write(name, "label block " + block.name + ": Medit has no block for " +
                           std::to_string(block.dimension) + "-simplices");
    }
    if (dimension_used[block.dimension]) {
      fail_write(name, "label block " + block.name + ": a second " + simplex_keyword(block.dimension) +
                           " block (Medit allows one per dimension)");
    }
    dimension_used[block.dimension] = true;
    check_indices(block.simplices, num_vertices, name, block.name, mesh.index_base);
    check_labels(block.labels, static_cast<Index>(block.simplices.rows()), name, block.name);
  }
}

void write_block(BufferedWriter& w, int dimension, const IndexMatrix& simplices, const Eigen::VectorXi& labels) {
  w.text(simplex_keyword(dimension));
  w.text("\n");
  w.number(static_cast<long long>(simplices.rows()));
  w.text("\n");
  for (Index i = 0; i < simplices.rows(); ++i) {
    for (Index j = 0; j < simplices.cols(); ++j) {
      w.number(static_cast<long long>(simplices(i, j)) + 1);
      w.text(" ");
    }
    w.number(static_cast<long long>(labels.size() != 0 ? labels[i] : 0));
    w.text("\n");
  }
}

void write_checked(std::ostream& out, const Mesh& mesh) {
  BufferedWriter w(out);
  w.text("MeshVersionFormatted 2\nDimension ");
  w.number(static_cast<long long>(mesh.vertices.cols()));
  w.text("\nVertices\n");
  w.number(static_cast<long long>(mesh.vertices.rows()));
  w.text("\n");
  for (Index i = 0; i < mesh.vertices.rows(); ++i) {
    for (Index c = 0; c < mesh.vertices.cols(); ++c) {
      w.number(mesh.vertices(i, c));
      w.text(" ");
    }
    w.number(static_cast<long long>(mesh.vertex_labels.size() != 0 ? mesh.vertex_labels[i] : 0));
    w.text("\n");
  }
  // Increasing dimension, as Medit tools list them; check_writable made
  // the dimensions distinct.
  for (int k = 1; k <= 3; ++k) {
    if (k == mesh.dimension()) write_block(w, k, mesh.simplices, mesh.simplex_labels);
    for (const LabelBlock& block : mesh.label_blocks) {
      if (block.dimension == k) write_block(w, k, block.simplices, block.labels);
    }
  }
  w.text("End\n");
  w.flush();
}

}  // namespace

Mesh read_medit(const std::string& path) {
  return detail::read_mapped(path, detail::text_extent,
                             [&](std::string_view text) { return MeditReader(text, path).read(); });
}

Mesh read_medit(std::istream& in, const std::string& name) {
  const std::string text = detail::read_stream(in, name);
  return MeditReader(text, name).read();
}

void write_medit(const std::string& path, const Mesh& mesh) {
  check_writable(mesh, path);
  detail::write_file(path, [&](std::ostream& out) { write_checked(out, mesh); });
}

void write_medit(std::ostream& out, const Mesh& mesh) {
  const std::string name = "Medit output";
  check_writable(mesh, name);
  detail::write_stream(out, name, [&](std::ostream& o) { write_checked(o, mesh); });
}

}  // namespace dec::io
