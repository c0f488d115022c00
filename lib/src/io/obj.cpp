/// @file io/obj.cpp
/// OBJ reader and writer (docs/io-surface.md): vertices, faces and
/// line elements, objects or groups selected by ReadOptions, a degree-0
/// field written as the vt u-coordinate.
/// The shared pieces are surface_support.hpp's.

#include <dec/error.hpp>
#include <dec/io/surface.hpp>

#include "surface_support.hpp"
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

namespace {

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
    if (const FaceCheck check = faces_.add(corners_, face_count_, tokens_.line()); check.kind != FaceCheck::Ok) {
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
    faces_.triangulate_polygons(coordinates_, 3, 1, [&](const PendingPolygon& polygon, const std::string& reason) {
      fail_at(name_, static_cast<int>(polygon.where), element_text(Element::Face, polygon.number) + ": " + reason);
    });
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
      const std::string triangulation = faces_.triangulation_warning();  // counts the rows taken next
      mesh.simplices = simplices_from(faces_.triangles, 3);
      mesh.element_name = faces_.polygons > 0 ? "triangle" : "face";
      if (selected_lines_ > 0) {
        mesh.warnings.push_back("ignored " + plural(selected_lines_, "line element", "line elements") +
                                " (l): the file has faces, and a mesh has one top dimension");
      }
      if (!triangulation.empty()) mesh.warnings.push_back(triangulation);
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

// --- writer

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
      fail_in(name, "OBJ holds one field of degree 0 (as the vt u-coordinate), not field " + quote(field.name) +
                        " of degree " + std::to_string(field.degree) + " (write PLY or VTU)");
    }
    if (plan.field != nullptr) {
      fail_in(name, "OBJ holds one field of degree 0 (as the vt u-coordinate): field " + quote(field.name) +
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

}  // namespace

Mesh read_obj(std::string_view text, const std::string& name, const ReadOptions& options) {
  check_options(name, options);
  return ObjReader(text, name, options).read();
}
Mesh read_obj(const std::string& path, const ReadOptions& options) {
  return detail::read_path(read_obj, path, options);
}
Mesh read_obj(std::istream& in, const std::string& name, const ReadOptions& options) {
  return detail::read_from(read_obj, in, name, options);
}

void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const ObjPlan plan = plan_obj(mesh, options, path);
  detail::write_file(path, [&](std::ostream& out) { write_obj_checked(out, mesh, plan); });
}
void write_obj(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const std::string name = "OBJ output";
  const ObjPlan plan = plan_obj(mesh, options, name);
  detail::write_stream(out, name, [&](std::ostream& o) { write_obj_checked(o, mesh, plan); });
}

}  // namespace dec::io
