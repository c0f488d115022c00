/// @file io/gmsh.cpp
/// Gmsh `.msh` ASCII reader, versions 2.2 and 4.1 (Gmsh reference manual,
/// "MSH file format", sections for version 4.1 and "Legacy formats" for
/// 2.2). Like the Medit reader it loads the whole file and tokenizes it
/// with pointers; it checks syntax, counts, tags and finiteness and leaves
/// combinatorial checks (repeated vertices, duplicate simplices, label
/// elements that are not faces) to Mesh::complex().

#include <dec/error.hpp>
#include <dec/io/gmsh.hpp>

#include "text_io.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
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

// --- element types ------------------------------------------------------------

// The types read: first-order simplices. Gmsh numbers them 15, 1, 2, 4.
struct SimplexType {
  int nodes;
  int dimension;
  const char* name;
};

const SimplexType* simplex_type(long long type) {
  static constexpr SimplexType point{1, 0, "point"}, line{2, 1, "line"}, triangle{3, 2, "triangle"},
      tetrahedron{4, 3, "tetrahedron"};
  switch (type) {
    case 15:
      return &point;
    case 1:
      return &line;
    case 2:
      return &triangle;
    case 4:
      return &tetrahedron;
    default:
      return nullptr;
  }
}

// By dimension: the names of label blocks and Mesh::element_name.
constexpr const char* simplex_names[] = {"point", "line", "triangle", "tetrahedron"};

// Why a type that is not a first-order simplex is refused, e.g.
// "type 5 (8-node hexahedron): non-simplicial elements are not supported".
std::string unsupported_type(long long type) {
  struct Known {
    int type;
    const char* name;
    bool higher_order;
  };
  static constexpr Known known[] = {
      {3, "4-node quadrangle", false},
      {5, "8-node hexahedron", false},
      {6, "6-node prism", false},
      {7, "5-node pyramid", false},
      {8, "3-node second-order line", true},
      {9, "6-node second-order triangle", true},
      {10, "9-node second-order quadrangle", true},
      {11, "10-node second-order tetrahedron", true},
      {12, "27-node second-order hexahedron", true},
      {13, "18-node second-order prism", true},
      {14, "14-node second-order pyramid", true},
      {16, "8-node second-order quadrangle", true},
      {17, "20-node second-order hexahedron", true},
      {18, "15-node second-order prism", true},
      {19, "13-node second-order pyramid", true},
      {20, "9-node third-order triangle", true},
      {21, "10-node third-order triangle", true},
      {26, "4-node third-order line", true},
      {29, "20-node third-order tetrahedron", true},
  };
  const std::string supported =
      " (dec reads points, lines, triangles and tetrahedra of order 1: Gmsh types 15, 1, 2, 4)";
  for (const Known& k : known) {
    if (k.type != type) continue;
    const std::string head = "type " + std::to_string(type) + " (" + k.name + "): ";
    if (k.higher_order) return head + "higher-order elements are not supported; mesh with order 1" + supported;
    return head + "non-simplicial elements are not supported" + supported;
  }
  return "type " + std::to_string(type) + " is not supported" + supported;
}

// --- node tags ------------------------------------------------------------------

// Node tag → row of the vertex matrix: a table when the tags are dense
// (at most about twice as many slots as nodes), else sorted pairs.
class NodeIndex {
 public:
  // Returns the row of a repeated tag (its second appearance), or -1.
  Index build(const std::vector<int>& tags) {
    const long long max_tag = tags.empty() ? 0 : *std::max_element(tags.begin(), tags.end());
    dense_ = max_tag <= 2 * static_cast<long long>(tags.size()) + 1024;
    if (dense_) {
      table_.assign(static_cast<std::size_t>(max_tag) + 1, -1);
      for (std::size_t r = 0; r < tags.size(); ++r) {
        int& slot = table_[static_cast<std::size_t>(tags[r])];
        if (slot >= 0) return static_cast<Index>(r);
        slot = static_cast<int>(r);
      }
      return -1;
    }
    sorted_.resize(tags.size());
    for (std::size_t r = 0; r < tags.size(); ++r) sorted_[r] = {tags[r], static_cast<int>(r)};
    std::sort(sorted_.begin(), sorted_.end());
    Index repeated = -1;
    for (std::size_t i = 1; i < sorted_.size(); ++i) {
      // Equal tags sort by row: sorted_[i] is the later appearance. The
      // earliest such row is what the table above would find.
      if (sorted_[i].first == sorted_[i - 1].first && (repeated < 0 || sorted_[i].second < repeated)) {
        repeated = sorted_[i].second;
      }
    }
    return repeated;
  }

  // The row of `tag`, or -1.
  int row(long long tag) const {
    if (dense_)
      return tag >= 0 && tag < static_cast<long long>(table_.size()) ? table_[static_cast<std::size_t>(tag)] : -1;
    if (tag < 0 || tag > std::numeric_limits<int>::max()) return -1;
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::pair<int, int>{static_cast<int>(tag), -1});
    return it != sorted_.end() && it->first == tag ? it->second : -1;
  }

 private:
  bool dense_ = true;
  std::vector<int> table_;
  std::vector<std::pair<int, int>> sorted_;
};

// --- reader -----------------------------------------------------------------------

// Elements of one dimension (0..3), in file order.
struct ElementBlock {
  std::vector<int> vertices;  // rows, nodes per element each
  std::vector<int> labels;
};

class GmshReader {
 public:
  GmshReader(std::string_view text, const std::string& name) : tokens_(text, '\0'), name_(name) {}

  Mesh read() {
    read_format();
    for (std::string_view token = tokens_.next(); !token.empty(); token = tokens_.next()) {
      if (token.front() != '$') fail("expected a section such as $Nodes or $Elements, found " + quote(token));
      read_section(token);
    }
    return finish();
  }

 private:
  // Section names are compared without the '$'.
  static bool is(std::string_view token, std::string_view section) {
    return token.size() == section.size() + 1 && token.substr(1) == section;
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(tokens_.line(), what); }

  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw FileError(name_ + ":" + std::to_string(line) + ": " + what);
  }

  // Fails naming the record being read ("element 17: ..."), if any.
  [[noreturn]] void fail_record(const std::string& what) const {
    if (record_kind_ == nullptr) fail(what);
    fail(std::string(record_kind_) + " " + std::to_string(record_number_) + ": " + what);
  }

  void set_record(const char* kind, long long number) {
    record_kind_ = kind;
    record_number_ = number;
  }

  // --- tokens ---

  // The next token of the current section: running into the end of the
  // file or into a '$' marker means the data is shorter than its counts.
  std::string_view value() {
    const std::string_view token = tokens_.next();
    if (token.empty() || token.front() == '$') {
      std::string what = token.empty() ? "unexpected end of file" : "unexpected " + quote(token);
      what += std::string(" in $") + section_ + " after " + std::to_string(read_) + " of " + std::to_string(total_) +
              " " + things_;
      if (!token.empty()) what += " (fewer than the count?)";
      fail_record(what);
    }
    return token;
  }

  long long integer(std::string_view token, const char* what) const {
    long long value = 0;
    const Parsed parsed = parse_integer(token, value);
    if (parsed != Parsed::Ok) fail_record(integer_problem(what, token, parsed));
    return value;
  }

  int int_value(std::string_view token, const char* what) const {
    const long long value = integer(token, what);
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      fail_record(std::string(what) + " " + quote(token) + " does not fit in an int");
    }
    return static_cast<int>(value);
  }

  // A count, e.g. the number of nodes; `what` names it in messages. No
  // mesh can hold more than Index's maximum of anything.
  long long count(std::string_view token, const char* what) const {
    const long long value = integer(token, what);
    if (value < 0) fail_record(std::string(what) + " " + std::string(token) + " is negative");
    if (value > std::numeric_limits<Index>::max())
      fail_record(std::string(what) + " " + quote(token) + " is too large");
    return value;
  }

  double coordinate(std::string_view token) const {
    double value = 0;
    const Parsed parsed = parse_double(token, value);
    if (parsed != Parsed::Ok) fail_record(real_problem("coordinate", token, parsed));
    return value;
  }

  // A node tag, positive and within int (Mesh::vertex_ids holds them).
  int node_tag(std::string_view token) const {
    const long long tag = integer(token, "node tag");
    if (tag < 1) fail_record("node tag " + std::string(token) + " is not positive");
    if (tag > std::numeric_limits<int>::max()) {
      fail_record("node tag " + std::string(token) + " is larger than " +
                  std::to_string(std::numeric_limits<int>::max()) + " (not supported)");
    }
    return static_cast<int>(tag);
  }

  long long element_tag(std::string_view token) const {
    const long long tag = integer(token, "element tag");
    if (tag < 1) fail_record("element tag " + std::string(token) + " is not positive");
    return tag;
  }

  // Elements to reserve room for: each takes at least `tokens` numbers
  // of two bytes (a digit and a separator), so a count beyond what the
  // rest of the file could hold is a truncated or hostile file and must
  // not be allocated.
  std::size_t reserve_for(long long count, int tokens) const {
    return std::min<std::size_t>(static_cast<std::size_t>(count),
                                 tokens_.remaining() / (2 * static_cast<std::size_t>(tokens)));
  }

  void begin_section(const char* section, const char* things) {
    section_ = section;
    things_ = things;
    read_ = 0;
    total_ = 0;
    record_kind_ = nullptr;
  }

  // The `$End...` marker after a section's data.
  void expect_end(const char* marker) {
    record_kind_ = nullptr;
    const std::string_view token = tokens_.next();
    if (token == marker) return;
    if (token.empty()) fail(std::string("unexpected end of file: expected ") + marker);
    fail(std::string("expected ") + marker + " after " + std::to_string(read_) + " " + things_ + ", found " +
         quote(token) + (token.front() == '$' ? "" : " (more data than the count?)"));
  }

  // --- sections ---

  void read_format() {
    const std::string_view first = tokens_.next();
    if (first.empty()) fail("empty file: not a Gmsh .msh file");
    if (first == "$NOD" || first == "$NOE") fail("Gmsh format version 1 is not supported: re-save as ASCII 4.1 or 2.2");
    if (first != "$MeshFormat") fail("not a Gmsh .msh file: expected $MeshFormat, found " + quote(first));
    begin_section("MeshFormat", "values");
    total_ = 3;
    const std::string_view version = value();
    ++read_;
    const std::string_view file_type = value();
    ++read_;
    const std::string_view data_size = value();
    ++read_;
    double v = 0;
    const bool number = parse_double(version, v) == Parsed::Ok;
    if (number && (v == 2.0 || v == 2.1 || v == 2.2)) {
      version_ = 2;
    } else if (number && v == 4.1) {
      version_ = 4;
    } else {
      fail("Gmsh format version " + quote(version) +
           " is not supported (ASCII 4.1 and 2.2 are): re-save as ASCII 4.1 or 2.2");
    }
    if (file_type == "1") {
      fail(
          "binary .msh files (file-type 1) are not supported: re-save as ASCII 4.1 or 2.2 (Gmsh option "
          "Mesh.Binary = 0)");
    }
    if (file_type != "0") fail("file-type " + quote(file_type) + " is not 0 (ASCII) or 1 (binary)");
    long long size = 0;
    if (parse_integer(data_size, size) != Parsed::Ok) fail("data-size " + quote(data_size) + " is not an integer");
    expect_end("$EndMeshFormat");
  }

  void read_section(std::string_view token) {
    if (is(token, "MeshFormat")) fail("second $MeshFormat section");
    struct Known {
      const char* name;
      void (GmshReader::*read)();
      int* line;
    };
    const Known known[] = {
        {"PhysicalNames", &GmshReader::read_physical_names, &physical_names_line_},
        {"Nodes", version_ == 4 ? &GmshReader::read_nodes_41 : &GmshReader::read_nodes_22, &nodes_line_},
        {"Elements", version_ == 4 ? &GmshReader::read_elements_41 : &GmshReader::read_elements_22, &elements_line_},
        {"Entities", version_ == 4 ? &GmshReader::read_entities : nullptr, &entities_line_},
    };
    for (const Known& k : known) {
      if (!is(token, k.name) || k.read == nullptr) continue;
      if (*k.line != 0)
        fail("second $" + std::string(k.name) + " section (first at line " + std::to_string(*k.line) + ")");
      *k.line = tokens_.line();
      (this->*k.read)();
      return;
    }
    if (version_ == 4 && is(token, "PartitionedEntities")) {
      fail("partitioned meshes ($PartitionedEntities) are not supported: re-save the mesh unpartitioned");
    }
    skip_section(token);
  }

  // An unknown section ($NodeData, $Periodic, $Comments, ...): its
  // contents are not looked at, only its end marker.
  void skip_section(std::string_view token) {
    const int line = tokens_.line();
    const std::string end = "$End" + std::string(token.substr(1));
    for (std::string_view t = tokens_.next(); !t.empty(); t = tokens_.next()) {
      if (t == end) return;
    }
    fail("unexpected end of file: section " + quote(token) + " of line " + std::to_string(line) + " has no " +
         quote(end) + " marker");
  }

  void read_physical_names() {
    begin_section("PhysicalNames", "names");
    total_ = count(value(), "physical name count");
    for (long long i = 0; i < total_; ++i) {
      set_record("$PhysicalNames entry", i + 1);
      const int dimension = int_value(value(), "dimension");
      if (dimension < 0 || dimension > 3) fail_record("dimension " + std::to_string(dimension) + " is not 0..3");
      const int tag = int_value(value(), "physical tag");
      set_record("physical name", tag);
      std::string_view rest = tokens_.rest_of_line();
      while (!rest.empty() && detail::is_space(rest.front())) rest.remove_prefix(1);
      while (!rest.empty() && detail::is_space(rest.back())) rest.remove_suffix(1);
      if (rest.size() < 2 || rest.front() != '"' || rest.back() != '"') {
        fail_record("the name " + quote(rest) + " is not in double quotes");
      }
      label_names_[{dimension, tag}] = std::string(rest.substr(1, rest.size() - 2));
      ++read_;
    }
    expect_end("$EndPhysicalNames");
  }

  // 4.1: entity (dimension, tag) → its first physical tag (0: none).
  void read_entities() {
    if (elements_line_ != 0) fail("$Entities after $Elements (Gmsh writes it before $Nodes)");
    begin_section("Entities", "entities");
    long long counts[4];
    for (long long& c : counts) c = count(value(), "entity count");
    for (int dimension = 0; dimension < 4; ++dimension) total_ += counts[dimension];
    for (int dimension = 0; dimension < 4; ++dimension) {
      for (long long i = 0; i < counts[dimension]; ++i) {
        set_record("$Entities entry", read_ + 1);
        const int tag = int_value(value(), "entity tag");
        set_record(entity_kind(dimension), tag);
        const int bounds = dimension == 0 ? 3 : 6;  // a point's X Y Z, else a bounding box
        for (int b = 0; b < bounds; ++b) coordinate(value());
        const long long physicals = count(value(), "physical tag count");
        int label = 0;
        for (long long p = 0; p < physicals; ++p) {
          const int physical = int_value(value(), "physical tag");
          if (p == 0) label = physical;
        }
        if (dimension > 0) {
          const long long bounding = count(value(), "bounding entity count");
          for (long long b = 0; b < bounding; ++b) int_value(value(), "bounding entity tag");
        }
        if (!entity_label_.emplace(std::pair{dimension, tag}, label).second) fail_record("entity defined twice");
        ++read_;
      }
    }
    expect_end("$EndEntities");
  }

  static const char* entity_kind(int dimension) {
    static const char* const kinds[] = {"point entity", "curve entity", "surface entity", "volume entity"};
    return kinds[dimension];
  }

  // One node's coordinates; the record is the node's tag.
  void read_coordinates(int tag, int extra) {
    set_record("node", tag);
    for (int c = 0; c < 3; ++c) coordinates_.push_back(coordinate(value()));
    for (int c = 0; c < extra; ++c) coordinate(value());  // parametric u, v, w
    node_lines_.push_back(tokens_.line());
  }

  void read_nodes_22() {
    begin_section("Nodes", "nodes");
    total_ = count(value(), "node count");
    coordinates_.reserve(3 * reserve_for(total_, 4));
    tags_.reserve(reserve_for(total_, 4));
    for (long long i = 0; i < total_; ++i) {
      set_record("$Nodes entry", i + 1);
      const int tag = node_tag(value());
      tags_.push_back(tag);
      read_coordinates(tag, 0);
      ++read_;
    }
    expect_end("$EndNodes");
    index_nodes();
  }

  // --- 4.1 entity blocks ---

  // The 4.1 section header "numEntityBlocks numX minTag maxTag": sets
  // total_, returns the block count. The tag range is not needed.
  long long read_blocks_header() {
    const long long blocks = count(value(), "entity block count");
    total_ = count(value(), "total count");
    count(value(), "minimum tag");
    count(value(), "maximum tag");
    blocks_header_line_ = tokens_.line();
    return blocks;
  }

  // A block's "entityDim entityTag"; returns the dimension.
  int read_entity(int& tag) {
    const int dimension = int_value(value(), "entity dimension");
    if (dimension < 0 || dimension > 3) fail_record("entity dimension " + std::to_string(dimension) + " is not 0..3");
    tag = int_value(value(), "entity tag");
    return dimension;
  }

  // A block's count, which must fit in what the header declares.
  long long read_block_count() {
    const long long in_block = count(value(), "count of the block");
    if (in_block > total_ - read_) {
      fail_record(std::string("the blocks hold more ") + things_ + " than the " + std::to_string(total_) + " of the $" +
                  section_ + " header");
    }
    return in_block;
  }

  // After the blocks: they must hold what the header declares.
  void check_blocks_total() {
    record_kind_ = nullptr;
    if (read_ != total_) {
      fail_at(blocks_header_line_, std::string("the $") + section_ + " header declares " + std::to_string(total_) +
                                       " " + things_ + ", its blocks hold " + std::to_string(read_));
    }
  }

  void read_nodes_41() {
    begin_section("Nodes", "nodes");
    const long long blocks = read_blocks_header();
    coordinates_.reserve(3 * reserve_for(total_, 4));
    tags_.reserve(reserve_for(total_, 4));
    for (long long b = 0; b < blocks; ++b) {
      set_record("$Nodes entity block", b + 1);
      int entity = 0;
      const int dimension = read_entity(entity);
      const int parametric = int_value(value(), "parametric flag");
      if (parametric != 0 && parametric != 1)
        fail_record("parametric flag " + std::to_string(parametric) + " is not 0 or 1");
      const long long in_block = read_block_count();
      const std::size_t first = tags_.size();
      for (long long i = 0; i < in_block; ++i) {
        set_record("$Nodes entry", read_ + i + 1);
        tags_.push_back(node_tag(value()));
      }
      for (long long i = 0; i < in_block; ++i) {
        read_coordinates(tags_[first + static_cast<std::size_t>(i)], parametric != 0 ? dimension : 0);
        ++read_;
      }
    }
    check_blocks_total();
    expect_end("$EndNodes");
    index_nodes();
  }

  void index_nodes() {
    const Index repeated = nodes_.build(tags_);
    if (repeated >= 0) {
      const int tag = tags_[static_cast<std::size_t>(repeated)];
      const auto first = std::find(tags_.begin(), tags_.end(), tag) - tags_.begin();
      throw FileError(name_ + ":" + std::to_string(node_lines_[static_cast<std::size_t>(repeated)]) + ": node " +
                      std::to_string(tag) + ": tag used twice (first at line " +
                      std::to_string(node_lines_[static_cast<std::size_t>(first)]) + ")");
    }
    node_lines_ = {};
  }

  void require_nodes() const {
    if (nodes_line_ == 0) fail("$Elements before $Nodes: the elements' node tags cannot be resolved");
  }

  // One element's nodes into the block of its type's dimension.
  void read_element_nodes(const SimplexType& type, int label) {
    ElementBlock& block = blocks_[type.dimension];
    for (int j = 0; j < type.nodes; ++j) {
      const std::string_view token = value();
      long long tag = 0;
      const Parsed parsed = parse_integer(token, tag);
      if (parsed == Parsed::NotANumber) fail_record("node tag " + quote(token) + " is not an integer");
      const int row = parsed == Parsed::Ok ? nodes_.row(tag) : -1;
      if (row < 0) fail_record("node " + std::string(token.substr(0, 40)) + " is not in $Nodes");
      block.vertices.push_back(row);
    }
    block.labels.push_back(label);
  }

  void read_elements_22() {
    require_nodes();
    begin_section("Elements", "elements");
    total_ = count(value(), "element count");
    for (long long i = 0; i < total_; ++i) {
      set_record("$Elements entry", i + 1);
      set_record("element", element_tag(value()));
      const long long type_number = integer(value(), "element type");
      const SimplexType* type = simplex_type(type_number);
      if (type == nullptr) fail_record(unsupported_type(type_number));
      const long long num_tags = count(value(), "tag count");
      int label = 0;
      for (long long t = 0; t < num_tags; ++t) {
        const int tag = int_value(value(), "tag");
        if (t == 0) label = tag;  // physical group; the second is the elementary entity
      }
      reserve_block(*type, total_ - i, 3 + type->nodes);
      read_element_nodes(*type, label);
      ++read_;
    }
    expect_end("$EndElements");
  }

  // Before the first element of a dimension: room for what the rest of
  // the file can hold (see reserve_for).
  void reserve_block(const SimplexType& type, long long remaining, int tokens) {
    ElementBlock& block = blocks_[type.dimension];
    if (block.labels.capacity() != 0) return;
    const std::size_t n = reserve_for(remaining, tokens);
    block.vertices.reserve(n * static_cast<std::size_t>(type.nodes));
    block.labels.reserve(n);
  }

  void read_elements_41() {
    require_nodes();
    begin_section("Elements", "elements");
    const long long blocks = read_blocks_header();
    for (long long b = 0; b < blocks; ++b) {
      set_record("$Elements entity block", b + 1);
      int entity = 0;
      const int dimension = read_entity(entity);
      const long long type_number = integer(value(), "element type");
      const long long in_block = read_block_count();
      const SimplexType* type = simplex_type(type_number);
      if (type == nullptr) {
        if (in_block == 0) continue;  // nothing to refuse
        set_record("$Elements entry", read_ + 1);
        set_record("element", element_tag(value()));
        fail_record(unsupported_type(type_number));
      }
      if (type->dimension != dimension) {
        fail_record(std::string("elements of type ") + std::to_string(type_number) + " (" + type->name + ") are " +
                    std::to_string(type->dimension) + "-dimensional, the block's entity " + std::to_string(dimension) +
                    "-dimensional");
      }
      int label = 0;
      if (entities_line_ != 0) {
        const auto it = entity_label_.find({dimension, entity});
        if (it == entity_label_.end()) {
          fail_record("entity " + std::to_string(entity) + " of dimension " + std::to_string(dimension) +
                      " is not in $Entities");
        }
        label = it->second;
      }
      reserve_block(*type, total_ - read_, 1 + type->nodes);
      for (long long i = 0; i < in_block; ++i) {
        set_record("$Elements entry", read_ + 1);
        set_record("element", element_tag(value()));
        read_element_nodes(*type, label);
        ++read_;
      }
    }
    check_blocks_total();
    expect_end("$EndElements");
  }

  Mesh finish() {
    if (nodes_line_ == 0) throw FileError(name_ + ": no $Nodes section: not a mesh");
    int top = 3;
    while (top > 0 && blocks_[top].labels.empty()) --top;
    if (top == 0) throw FileError(name_ + ": no lines, triangles or tetrahedra: empty mesh");

    Mesh mesh;
    const Index num_nodes = static_cast<Index>(tags_.size());
    mesh.vertices =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(coordinates_.data(), num_nodes, 3);
    bool consecutive = true;
    for (Index r = 0; r < num_nodes && consecutive; ++r) consecutive = tags_[static_cast<std::size_t>(r)] == r + 1;
    if (!consecutive) mesh.vertex_ids = Eigen::Map<const Eigen::VectorXi>(tags_.data(), num_nodes);
    for (int k = 0; k <= top; ++k) {
      const ElementBlock& block = blocks_[k];
      if (block.labels.empty()) continue;
      const Index rows = static_cast<Index>(block.labels.size());
      IndexMatrix simplices = Eigen::Map<const IndexMatrix>(block.vertices.data(), rows, k + 1);
      Eigen::VectorXi labels = Eigen::Map<const Eigen::VectorXi>(block.labels.data(), rows);
      if (k == top) {
        mesh.simplices = std::move(simplices);
        mesh.simplex_labels = std::move(labels);
      } else {
        LabelBlock label_block;
        label_block.name = simplex_names[k];
        label_block.dimension = k;
        label_block.simplices = std::move(simplices);
        label_block.labels = std::move(labels);
        mesh.label_blocks.push_back(std::move(label_block));
      }
    }
    mesh.label_names = std::move(label_names_);
    mesh.source = name_;
    mesh.element_name = simplex_names[top];
    mesh.index_base = 1;
    return mesh;
  }

  Tokenizer tokens_;
  const std::string& name_;
  int version_ = 0;  // 2 or 4
  int physical_names_line_ = 0, nodes_line_ = 0, elements_line_ = 0, entities_line_ = 0;

  // Where the reader is, for messages.
  const char* section_ = "";
  const char* things_ = "";
  long long read_ = 0, total_ = 0;
  int blocks_header_line_ = 0;  // 4.1: line of the section's header
  const char* record_kind_ = nullptr;
  long long record_number_ = 0;

  std::map<std::pair<int, int>, std::string> label_names_;
  std::map<std::pair<int, int>, int> entity_label_;
  std::vector<double> coordinates_;  // 3 per node
  std::vector<int> tags_;            // per node
  std::vector<int> node_lines_;      // per node, until the tags are indexed
  NodeIndex nodes_;
  ElementBlock blocks_[4];  // by dimension
};

}  // namespace

Mesh read_gmsh(const std::string& path) {
  const std::string text = detail::read_file(path);
  return GmshReader(text, path).read();
}

Mesh read_gmsh(std::istream& in, const std::string& name) {
  const std::string text = detail::read_stream(in, name);
  return GmshReader(text, name).read();
}

}  // namespace dec::io
