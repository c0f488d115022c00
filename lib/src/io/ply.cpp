/// @file io/ply.cpp
/// PLY reader and writer (docs/io-surface.md): ascii and binary
/// bodies of either byte order, faces and triangle strips (element
/// tristrips), vertex and face properties as fields.
/// The shared pieces are surface_support.hpp's.

#include <dec/error.hpp>
#include <dec/io/surface.hpp>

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

// Elements between calls of release_read(), which gives back the pages of a
// mapped file parsed so far (mapped_file.hpp).
constexpr long long release_mask = (1 << 12) - 1;

bool is_integer(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  enum class Role { Skip, X, Y, Z, Corners, Strips };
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
  const char* position() const { return tokens_.position(); }
  static constexpr std::size_t min_value_bytes = 2;  // a digit and a separator
  /// Where the current element is, for a message after the body: its line.
  long long where() const { return tokens_.line(); }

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
           with_commas(element_->count) + " " + element_->name + " elements)");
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
    start_ = p_ - begin_;
  }
  [[noreturn]] void fail(const std::string& what) const {
    fail_in(name_,
            element_->name + " " + std::to_string(index_) + " (byte " + std::to_string(p_ - begin_) + "): " + what);
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const char* position() const { return reinterpret_cast<const char*>(p_); }
  static constexpr std::size_t min_value_bytes = 1;
  /// Where the current element is, for a message after the body: its first byte.
  long long where() const { return start_; }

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
         std::to_string(end_ - begin_) + "; the header announces " + with_commas(element_->count) + " " +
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
  long long start_ = 0;
};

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
    // Ear clipping wants row-major positions: a copy only when there are polygons.
    std::vector<double> coordinates;
    if (faces_.polygons > 0) {
      coordinates.resize(3 * static_cast<std::size_t>(positions_.rows()));
      for (Index i = 0; i < positions_.rows(); ++i) {
        for (int c = 0; c < 3; ++c) coordinates[3 * static_cast<std::size_t>(i) + c] = positions_(i, c);
      }
    }
    faces_.triangulate_polygons(coordinates, 3, 0, [&](const PendingPolygon& polygon, const std::string& reason) {
      if (format_ == PlyFormat::Ascii) {
        fail_at(name_, static_cast<int>(polygon.where), "face " + std::to_string(polygon.number) + ": " + reason);
      }
      fail_in(name_, "face " + std::to_string(polygon.number) + " (byte " + std::to_string(polygon.where) + "): " + reason);
    });
    if (faces_.rows() == 0) {
      fail_in(name_, "no triangles: the faces and triangle strips are empty (" + strip_counts() + ")");
    }
    Mesh mesh;
    if (!skipped_.empty()) mesh.warnings.push_back("ignored " + skipped_);
    if (const std::string warning = faces_.triangulation_warning(); !warning.empty()) mesh.warnings.push_back(warning);
    if (strips_ != nullptr && strips_->count > 0) mesh.warnings.push_back("read element tristrips: " + strip_counts());
    mesh.vertices = std::move(positions_);
    mesh.simplices = simplices_from(faces_.triangles, 3);
    mesh.source = name_;
    mesh.element_name = faces_.polygons > 0 || strip_triangles_ > 0 ? "triangle" : "face";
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
    strips_ = find_element("tristrips");
    if (vertex_ == nullptr) fail_in(name_, "the header has no element vertex");
    if (face_ == nullptr && strips_ == nullptr) {
      fail_in(name_, "the header has no element face or tristrips (the mesh would be empty)");
    }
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
        } else if ((&element == face_ || &element == strips_) &&
                   (property.name == "vertex_indices" || property.name == "vertex_index")) {
          const bool face = &element == face_;
          bool& found = face ? has_corners_ : has_strip_indices_;
          if (!property.is_list || !is_integer(property.type)) {
            fail_in(name_, "element " + element.name + ": " + property.name + " is not a list of integers");
          }
          if (found) fail_in(name_, "element " + element.name + " has both vertex_indices and vertex_index");
          property.role = face ? PlyProperty::Role::Corners : PlyProperty::Role::Strips;
          found = true;
        } else {
          skipped += " " + property.name;
        }
      }
      if (&element != vertex_ && &element != face_ && &element != strips_) {
        if (element.count > 0) {
          ignored_elements +=
              (ignored_elements.empty() ? "" : ", ") + element.name + " (" + with_commas(element.count) + ")";
        }
      } else if (!skipped.empty() && element.count > 0) {
        ignored_properties += (ignored_properties.empty() ? "" : "; ") + element.name + skipped;
      }
    }
    for (int c = 0; c < 3; ++c) {
      if (!has_axis[c]) fail_in(name_, std::string("element vertex has no scalar property ") + "xyz"[c]);
    }
    if (face_ != nullptr && !has_corners_) {
      fail_in(name_, "element face has no list property vertex_indices (or vertex_index)");
    }
    if (strips_ != nullptr && !has_strip_indices_) {
      fail_in(name_, "element tristrips has no list property vertex_indices (or vertex_index)");
    }
    if (strips_ == nullptr && face_->count == 0) fail_in(name_, "element face has count 0: empty mesh");
    if (face_ == nullptr && strips_->count == 0) fail_in(name_, "element tristrips has count 0: empty mesh");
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

  // One list of element tristrips: strips of vertex indices separated by
  // −1. Strip s0 s1 s2 s3 … gives (s0, s1, s2), (s2, s1, s3), (s2, s3, s4), …:
  // every second triangle is flipped so that all keep the strip's
  // orientation. Triangles with a repeated vertex (the usual stitching of
  // strips into one list) are skipped and counted; strips of one or two
  // vertices give none and are counted.
  template <class Data>
  void read_strips(Data& data, const PlyProperty& property) {
    const long long count = list_count(data, property);
    const long long num_vertices = vertex_->count;
    int window[2] = {0, 0};
    long long length = 0;  // vertices of the current strip so far
    const auto end_strip = [&] {
      if (length > 0) ++strips_read_;
      if (length == 1 || length == 2) ++short_strips_;
      length = 0;
    };
    for (long long j = 0; j < count; ++j) {
      const long long index = data.integer(property.type, property, "vertex index");
      if (index == -1) {
        end_strip();
        continue;
      }
      if (index < 0 || index >= num_vertices) {
        data.fail(property.name + " item " + std::to_string(j) + ": vertex index " + std::to_string(index) + " " +
                  range_text(num_vertices, 0) + " (or −1, which ends a strip)");
      }
      const int v = static_cast<int>(index);
      if (length >= 2) {
        const bool flipped = (length - 2) % 2 == 1;
        const int a = flipped ? window[1] : window[0], b = flipped ? window[0] : window[1];
        if (a == b || a == v || b == v) {
          ++degenerate_strip_triangles_;
        } else {
          faces_.add_triangle(a, b, v);
          ++strip_triangles_;
        }
      }
      window[0] = window[1];
      window[1] = v;
      ++length;
    }
    end_strip();
  }

  std::string strip_counts() const {
    std::string text = plural(strips_read_, "triangle strip", "triangle strips") + " gave " +
                       plural(strip_triangles_, "triangle", "triangles");
    if (degenerate_strip_triangles_ > 0) {
      text += "; skipped " + plural(degenerate_strip_triangles_, "degenerate triangle", "degenerate triangles") +
              " (a repeated vertex, where strips are stitched together)";
    }
    if (short_strips_ > 0) {
      text += "; skipped " + plural(short_strips_, "strip", "strips") + " of fewer than 3 vertices";
    }
    return text + "; the triangles are numbered after the faces before them, in file order";
  }

  template <class Data>
  void read_body(Data& data) {
    for (const PlyElement& element : elements_) {
      if (element.properties.empty() || element.count == 0) continue;
      const bool vertex = &element == vertex_, face = &element == face_, strips = &element == strips_;
      if (!vertex && !face && !strips && data.skip_element(element)) continue;
      const std::size_t min_record = element.properties.size() * Data::min_value_bytes;
      // The vertices go straight into the mesh's matrix, the triangles into
      // rows that become its matrix (IndexRows): no copy at the end.
      const std::size_t rows = bounded_reserve(element.count, data.remaining(), min_record);
      if (vertex) positions_.resize(static_cast<Index>(rows), 3);
      if (face) faces_.triangles.reserve(3 * rows);
      for (long long i = 0; i < element.count; ++i) {
        if ((i & release_mask) == 0) release_read(data.position());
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
            case PlyProperty::Role::Strips:
              read_strips(data, property);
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
        if (vertex) {
          // The bound of an ascii body assumes a separator after its last
          // number: one row short at worst.
          if (i >= positions_.rows()) positions_.conservativeResize(static_cast<Index>(i + 1), 3);
          for (int c = 0; c < 3; ++c) positions_(static_cast<Index>(i), c) = xyz[c];
        }
        if (face) {
          if (const FaceCheck check = faces_.add(corners_, i, data.where()); check.kind != FaceCheck::Ok) {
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
  PlyElement* strips_ = nullptr;
  bool has_corners_ = false, has_strip_indices_ = false;
  long long strips_read_ = 0, strip_triangles_ = 0, degenerate_strip_triangles_ = 0, short_strips_ = 0;
  std::string skipped_;
  PositionMatrix positions_ = PositionMatrix(0, 3);  // the vertex element's rows
  std::vector<int> corners_;
};

// --- writer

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
      fail_in(name, "PLY holds fields of degree 0 (vertex properties) and " + std::to_string(n) +
                        " (face properties), not field " + quote(field.name) + " of degree " +
                        std::to_string(field.degree) + " (write VTU)");
    }
    std::vector<std::string>& names = field.degree == 0 ? vertex_names : face_names;
    if (!is_ply_word(field.name)) {
      fail_in(name, "field " + quote(field.name) + ": a PLY property name is one word of printable characters");
    }
    if (std::find(names.begin(), names.end(), field.name) != names.end()) {
      fail_in(name, "field " + quote(field.name) + ": the PLY " + (field.degree == 0 ? "vertex" : "face") +
                        " element already has a property of that name");
    }
    names.push_back(field.name);
    if (field.degree == 0) {
      if (!complex) complex.emplace(mesh.complex());
      plan.vertex_fields.emplace_back(field.name,
                                      values_on_rows(field, complex->vertex_of_input(), complex->num_vertices(), name));
    } else {
      if (field.values.size() != mesh.simplices.rows()) {
        fail_in(name, "field " + quote(field.name) + " of degree " + std::to_string(n) + " has " +
                          std::to_string(field.values.size()) + " values; the mesh has " +
                          std::to_string(mesh.simplices.rows()) + " top simplices");
      }
      plan.face_fields.emplace_back(field.name, &field.values);
    }
  }
  return plan;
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

// A stream's start (text_io.hpp, Extent): 'ply' on the first line, and a
// header of text; the data after end_header may be binary.
Extent ply_extent(std::string_view start) {
  Extent e;
  if (start.size() >= 4 && (start.substr(0, 3) != "ply" || !detail::is_space(start[3]))) {
    e.refusal = "not a PLY file: it does not start with 'ply'";
    return e;
  }
  const std::string_view header = start.substr(0, start.find("end_header"));
  if (const std::size_t nul = header.find('\0'); nul != std::string_view::npos) {
    e.refusal = "not a PLY file: a NUL byte at byte " + std::to_string(nul) + ", in the header";
  }
  return e;
}

}  // namespace

Mesh read_ply(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  require_single_mesh(name, "PLY", options);
  return PlyReader(text, name, options).read();
}
Mesh read_ply(const std::string& path, const ReadOptions& options) {
  return detail::read_path(read_ply, path, options, ply_extent);
}
Mesh read_ply(std::istream& in, const std::string& name, const ReadOptions& options) {
  return detail::read_from(read_ply, in, name, options, ply_extent);
}

void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const PlyPlan plan = plan_ply(mesh, options, path);
  detail::write_file(path, [&](std::ostream& out) { write_ply_checked(out, mesh, plan, options.binary); });
}
void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "PLY output";
  const PlyPlan plan = plan_ply(mesh, options, name);
  detail::write_stream(out, name, [&](std::ostream& o) { write_ply_checked(o, mesh, plan, options.binary); });
}

}  // namespace dec::io
