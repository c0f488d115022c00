/// @file io/tetgen.cpp
/// TetGen `.node` / `.ele` / `.face` reader (TetGen manual, §5.2 "File
/// formats"; Triangle's `.node` / `.ele` are the same records in 2D).
/// Each record is one line; like the other readers it loads whole files,
/// tokenizes with pointers, checks syntax, counts, indices and finiteness,
/// and leaves combinatorial checks to Mesh::complex().

#include <dec/error.hpp>
#include <dec/io/tetgen.hpp>

#include "text_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dec::io {
namespace {

using detail::parse_double;
using detail::integer_problem;
using detail::parse_integer;
using detail::real_problem;
using detail::Parsed;
using detail::quote;
using detail::Tokenizer;

// One of the files, read record by record: a record is the tokens of one
// line; `#` starts a comment.
class RecordFile {
 public:
  RecordFile(std::string_view text, std::string name) : tokens_(text, '#'), name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw FileError(name_ + ":" + std::to_string(tokens_.line()) + ": " + what);
  }

  // Fails naming the record being read ("node 7: ...").
  [[noreturn]] void fail_record(const std::string& what) const {
    if (kind_ == nullptr) fail(what);
    fail(std::string(kind_) + " " + std::to_string(number_) + ": " + what);
  }

  // --- header ---

  // The header's numbers: `required` of them, then up to `optional` more
  // (0 when absent). `names` names all of them for messages.
  std::vector<long long> header(int required, int optional, const char* names) {
    kind_ = nullptr;
    std::vector<long long> values;
    std::string_view token = tokens_.next();
    if (token.empty()) fail(std::string("empty file: expected the header \"") + names + "\"");
    while (!token.empty()) {
      if (static_cast<int>(values.size()) == required + optional) {
        fail("unexpected " + quote(token) + " after the header \"" + names + "\"");
      }
      values.push_back(count(token, "header number"));
      token = tokens_.next_in_line();
    }
    if (static_cast<int>(values.size()) < required) {
      fail(std::string("the header has ") + std::to_string(values.size()) + " numbers, expected \"" + names + "\"");
    }
    values.resize(static_cast<std::size_t>(required + optional), 0);
    return values;
  }

  // Rows to reserve for `count` records of `fields` numbers: each takes
  // at least two bytes (a digit and a separator), so a count beyond what
  // the rest of the file could hold is a truncated or hostile file and
  // must not be allocated.
  std::size_t reserve_for(long long count, long long fields) const {
    return std::min<std::size_t>(static_cast<std::size_t>(count),
                                 tokens_.remaining() / (2 * static_cast<std::size_t>(fields)));
  }

  // --- records ---

  // Starts record `i` (0-based) of `count` `things`, which the file must
  // number `base` + i (`base` < 0: this record sets it, to 0 or 1), and
  // reads its index.
  void begin_record(const char* kind, long long i, long long count, int& base, const char* things) {
    kind_ = nullptr;
    const std::string_view token = tokens_.next();
    if (token.empty()) {
      fail("unexpected end of file after " + std::to_string(i) + " of " + std::to_string(count) + " " + things);
    }
    long long index = 0;
    const Parsed parsed = parse_integer(token, index);
    if (base < 0) {
      if (parsed != Parsed::Ok || (index != 0 && index != 1)) {
        fail(std::string("first ") + kind + ": index " + quote(token) + " must be 0 or 1 (the index base)");
      }
      base = static_cast<int>(index);
    }
    kind_ = kind;
    number_ = base + i;
    fields_ = 1;
    if (parsed == Parsed::NotANumber) fail_record("index " + quote(token) + " is not an integer");
    if (parsed != Parsed::Ok || index != number_) {
      fail_record("index " + quote(token) + " out of order: records are numbered consecutively from " +
                  std::to_string(base));
    }
  }

  // The next field of the record; its line must not end before.
  std::string_view field() {
    const std::string_view token = tokens_.next_in_line();
    if (token.empty()) {
      fail_record("the record ends after " + std::to_string(fields_) + " fields, the header declares " +
                  std::to_string(expected_fields_) + " (" + layout_ + ")");
    }
    ++fields_;
    return token;
  }

  // The record's line must end here (optional fields aside).
  void end_record() {
    const std::string_view token = tokens_.next_in_line();
    if (!token.empty()) {
      fail_record("unexpected " + quote(token) + " after the " + std::to_string(fields_) +
                  " fields the header declares (" + layout_ + ")");
    }
  }

  // After the last record: only comments and blank lines.
  void end_file(long long count, const char* things) {
    kind_ = nullptr;
    const std::string_view token = tokens_.next();
    if (!token.empty()) {
      fail("unexpected " + quote(token) + " after the " + std::to_string(count) + " " + things +
           " the header declares (more records than the count?)");
    }
  }

  // How many fields a record has and what they are, for messages.
  void set_layout(long long fields, std::string layout) {
    expected_fields_ = fields;
    layout_ = std::move(layout);
  }

  // Whether the record has another field (for optional trailing fields).
  std::string_view optional_field() {
    const std::string_view token = tokens_.next_in_line();
    if (!token.empty()) ++fields_;
    return token;
  }

  // --- numbers ---

  long long integer(std::string_view token, const char* what) const {
    long long value = 0;
    const Parsed parsed = parse_integer(token, value);
    if (parsed != Parsed::Ok) fail_record(integer_problem(what, token, parsed));
    return value;
  }

  long long count(std::string_view token, const char* what) const {
    const long long value = integer(token, what);
    if (value < 0) fail_record(std::string(what) + " " + std::string(token) + " is negative");
    if (value > std::numeric_limits<Index>::max())
      fail_record(std::string(what) + " " + quote(token) + " is too large");
    return value;
  }

  double real(std::string_view token, const char* what) const {
    double value = 0;
    const Parsed parsed = parse_double(token, value);
    if (parsed != Parsed::Ok) fail_record(real_problem(what, token, parsed));
    return value;
  }

  // An integer label, also written as a real with no fraction ("2.0"),
  // as TetGen writes region attributes; a fraction is an error.
  int label(std::string_view token, const char* what) const {
    long long value = 0;
    if (parse_integer(token, value) != Parsed::Ok) {
      const double real_value = real(token, what);
      if (real_value != std::floor(real_value)) {
        fail_record(std::string(what) + " " + quote(token) + " is not an integer (labels are integers)");
      }
      if (real_value < std::numeric_limits<int>::min() || real_value > std::numeric_limits<int>::max()) {
        fail_record(std::string(what) + " " + quote(token) + " does not fit in an int");
      }
      value = static_cast<long long>(real_value);
    }
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      fail_record(std::string(what) + " " + quote(token) + " does not fit in an int");
    }
    return static_cast<int>(value);
  }

  // A node index of `base`..`base` + `num_nodes` − 1, returned 0-based.
  int node(std::string_view token, int base, Index num_nodes, const std::string& node_file) const {
    long long index = 0;
    const Parsed parsed = parse_integer(token, index);
    if (parsed == Parsed::NotANumber) fail_record("node index " + quote(token) + " is not an integer");
    if (parsed != Parsed::Ok || index < base || index - base >= num_nodes) {
      fail_record("node " + quote(token) + " out of range " + std::to_string(base) + ".." +
                  std::to_string(base + static_cast<long long>(num_nodes) - 1) + " (the nodes of " + node_file + ")");
    }
    return static_cast<int>(index - base);
  }

 private:
  Tokenizer tokens_;
  std::string name_;
  const char* kind_ = nullptr;  // record being read, for messages
  long long number_ = 0;
  long long fields_ = 0;
  long long expected_fields_ = 0;
  std::string layout_;
};

std::string plural(long long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

struct Nodes {
  PositionMatrix positions;
  Eigen::VectorXi markers;  // empty without the marker flag
  int base = -1;
};

Nodes read_nodes(RecordFile& file) {
  const std::vector<long long> header = file.header(2, 2, "#points dimension #attributes marker-flag");
  const long long count = header[0], dimension = header[1], attributes = header[2], flag = header[3];
  if (dimension != 3 && dimension != 2) {
    file.fail("dimension " + std::to_string(dimension) + " is not supported (3: TetGen, 2: Triangle)");
  }
  if (flag > 1) file.fail("marker flag " + std::to_string(flag) + " is not 0 or 1");
  const long long fields = 1 + dimension + attributes + flag;
  file.set_layout(fields, "index, " + plural(dimension, "coordinate", "coordinates") + ", " +
                              plural(attributes, "attribute", "attributes") + (flag ? ", a marker" : ""));
  Nodes nodes;
  const Index rows = static_cast<Index>(file.reserve_for(count, fields));
  nodes.positions.resize(rows, dimension);
  if (flag) nodes.markers.resize(rows);
  for (long long i = 0; i < count; ++i) {
    file.begin_record("node", i, count, nodes.base, "nodes");
    double coordinates[3];
    for (long long c = 0; c < dimension; ++c) coordinates[c] = file.real(file.field(), "coordinate");
    for (long long a = 0; a < attributes; ++a) file.real(file.field(), "attribute");
    const int marker = flag ? file.label(file.field(), "marker") : 0;
    file.end_record();
    for (long long c = 0; c < dimension; ++c)
      nodes.positions(static_cast<Index>(i), static_cast<Index>(c)) = coordinates[c];
    if (flag) nodes.markers[static_cast<Index>(i)] = marker;
  }
  file.end_file(count, "nodes");
  if (count == 0) file.fail("no nodes: empty mesh");
  return nodes;
}

struct Elements {
  IndexMatrix simplices;
  Eigen::VectorXi labels;  // empty without attributes
};

Elements read_elements(RecordFile& file, const Nodes& nodes, const std::string& node_file) {
  const int dimension = static_cast<int>(nodes.positions.cols());
  const char* kind = dimension == 3 ? "tetrahedron" : "triangle";
  const char* things = dimension == 3 ? "tetrahedra" : "triangles";
  const std::vector<long long> header = file.header(2, 1, "#elements nodes-per-element #attributes");
  const long long count = header[0], arity = header[1], attributes = header[2];
  if (arity != dimension + 1) {
    if (arity == (dimension == 3 ? 10 : 6)) {
      file.fail("second-order elements (" + std::to_string(arity) + " nodes per " + kind +
                ") are not supported: mesh with order 1 (without -o2)");
    }
    file.fail(std::string("nodes per element ") + std::to_string(arity) + ": a " + kind + " has " +
              std::to_string(dimension + 1) + " (the .node file is " + std::to_string(dimension) + "D)");
  }
  const long long fields = 1 + arity + attributes;
  file.set_layout(fields,
                  "index, " + plural(arity, "node", "nodes") + ", " + plural(attributes, "attribute", "attributes"));
  Elements elements;
  const Index rows = static_cast<Index>(file.reserve_for(count, fields));
  elements.simplices.resize(rows, arity);
  if (attributes > 0) elements.labels.resize(rows);
  const Index num_nodes = static_cast<Index>(nodes.positions.rows());
  int base = nodes.base;
  for (long long i = 0; i < count; ++i) {
    file.begin_record(kind, i, count, base, things);
    int simplex[4];
    for (long long j = 0; j < arity; ++j) simplex[j] = file.node(file.field(), nodes.base, num_nodes, node_file);
    const int label = attributes > 0 ? file.label(file.field(), "region attribute") : 0;
    for (long long a = 1; a < attributes; ++a) file.real(file.field(), "attribute");
    file.end_record();
    std::copy(simplex, simplex + arity, elements.simplices.row(static_cast<Index>(i)).data());
    if (attributes > 0) elements.labels[static_cast<Index>(i)] = label;
  }
  file.end_file(count, things);
  if (count == 0) file.fail(std::string("no ") + things + ": empty mesh");
  return elements;
}

LabelBlock read_faces(RecordFile& file, const Nodes& nodes, const std::string& node_file) {
  const std::vector<long long> header = file.header(1, 1, "#faces marker-flag");
  const long long count = header[0], flag = header[1];
  if (flag > 1) file.fail("marker flag " + std::to_string(flag) + " is not 0 or 1");
  const long long fields = 4 + flag;
  file.set_layout(fields,
                  std::string("index, 3 nodes") + (flag ? ", a marker" : "") + "; -nn adds 2 adjacent tetrahedra");
  LabelBlock block;
  block.name = "face";
  block.dimension = 2;
  const Index rows = static_cast<Index>(file.reserve_for(count, fields));
  block.simplices.resize(rows, 3);
  if (flag) block.labels.resize(rows);
  const Index num_nodes = static_cast<Index>(nodes.positions.rows());
  int base = nodes.base;
  for (long long i = 0; i < count; ++i) {
    file.begin_record("face", i, count, base, "faces");
    int face[3];
    for (int& v : face) v = file.node(file.field(), nodes.base, num_nodes, node_file);
    const int marker = flag ? file.label(file.field(), "marker") : 0;
    // TetGen -nn appends the two tetrahedra adjacent to the face (-1:
    // none); they are checked as integers and dropped.
    if (const std::string_view adjacent = file.optional_field(); !adjacent.empty()) {
      file.integer(adjacent, "adjacent tetrahedron");
      file.integer(file.field(), "adjacent tetrahedron");
    }
    file.end_record();
    std::copy(face, face + 3, block.simplices.row(static_cast<Index>(i)).data());
    if (flag) block.labels[static_cast<Index>(i)] = marker;
  }
  file.end_file(count, "faces");
  return block;
}

// The three files, each loaded when its turn comes: a bad .node is
// reported before a missing .ele.
struct Sources {
  std::string node_name, ele_name, face_name;
  std::function<std::string()> node, ele;
  std::function<std::optional<std::string>()> face;  // empty: no .face
};

Mesh read_sources(const Sources& sources) {
  const std::string node_text = sources.node();
  RecordFile node_file(node_text, sources.node_name);
  Nodes nodes = read_nodes(node_file);
  const std::string ele_text = sources.ele();
  RecordFile ele_file(ele_text, sources.ele_name);
  Elements elements = read_elements(ele_file, nodes, sources.node_name);

  Mesh mesh;
  if (const std::optional<std::string> face_text = sources.face()) {
    if (nodes.positions.cols() == 3) {
      RecordFile face_file(*face_text, sources.face_name);
      LabelBlock faces = read_faces(face_file, nodes, sources.node_name);
      if (faces.simplices.rows() > 0) mesh.label_blocks.push_back(std::move(faces));
    } else {
      mesh.warnings.push_back(sources.face_name + " is not read: a 2D mesh has no faces to label");
    }
  }
  mesh.vertices = std::move(nodes.positions);
  mesh.vertex_labels = std::move(nodes.markers);
  mesh.simplices = std::move(elements.simplices);
  mesh.simplex_labels = std::move(elements.labels);
  mesh.source = sources.ele_name;
  mesh.element_name = mesh.vertices.cols() == 3 ? "tetrahedron" : "triangle";
  mesh.index_base = nodes.base;
  return mesh;
}

}  // namespace

Mesh read_tetgen(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), detail::ascii_lower);
  if (extension != ".node" && extension != ".ele") {
    throw FileError(path + ": a TetGen mesh is read from X.node or X.ele (with X.face if present)");
  }
  const std::string stem = path.substr(0, path.size() - extension.size());
  Sources s;
  s.node_name = extension == ".node" ? path : stem + ".node";
  s.ele_name = extension == ".ele" ? path : stem + ".ele";
  s.face_name = stem + ".face";
  s.node = [&] { return detail::read_file(s.node_name); };
  s.ele = [&] { return detail::read_file(s.ele_name); };
  s.face = [&]() -> std::optional<std::string> {
    std::error_code error;
    if (!std::filesystem::exists(s.face_name, error)) return std::nullopt;
    return detail::read_file(s.face_name);
  };
  return read_sources(s);
}

Mesh read_tetgen(std::istream& node, std::istream& ele, const std::string& name, std::istream* face) {
  Sources s;
  s.node_name = name + ".node";
  s.ele_name = name + ".ele";
  s.face_name = name + ".face";
  s.node = [&] { return detail::read_stream(node, s.node_name); };
  s.ele = [&] { return detail::read_stream(ele, s.ele_name); };
  s.face = [&]() -> std::optional<std::string> {
    if (face == nullptr) return std::nullopt;
    return detail::read_stream(*face, s.face_name);
  };
  return read_sources(s);
}

}  // namespace dec::io
