// `--dirichlet PART=VALUE`: the boundary parts of `dec harmonic laplace`
// (boundary_parts.hpp, docs/harmonic.md).

#include "boundary_parts.hpp"
#include "boundary_loops.hpp"

#include <dec/error.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace dec::cli::harmonic {

std::vector<Index> complex_vertex_of_row(const SimplicialComplex& K, Index rows) {
  std::vector<Index> of(static_cast<std::size_t>(rows), -1);
  for (Index v = 0; v < K.num_vertices(); ++v) of[K.input_vertex()[v]] = v;
  return of;
}

std::string label_summary(const Mesh& mesh, int n) {
  std::map<std::pair<int, int>, Index> counts;
  for (const LabelBlock& b : mesh.label_blocks)
    for (Index i = 0; i < b.labels.size(); ++i) ++counts[{b.dimension, b.labels[i]}];
  std::ostringstream out;
  bool any = false;
  for (const auto& [key, count] : counts) {
    if (key.first != n - 1) continue;
    out << (any ? ", " : "") << "label:" << key.second;
    auto name = mesh.label_names.find(key);
    if (name != mesh.label_names.end()) out << " (name:" << name->second << ")";
    out << " " << count << " elements";
    any = true;
  }
  return any ? out.str() : "none";
}

namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t"), last = s.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

// The integer N of "kind:N" (`where` starts with kind + ':').
int part_index(const std::string& spec, const std::string& where, const std::string& kind, bool non_negative) {
  const std::string digits = where.substr(kind.size() + 1);
  try {
    std::size_t used = 0;
    const int index = std::stoi(digits, &used);
    if (used != digits.size() || (non_negative && index < 0)) throw std::invalid_argument("");
    return index;
  } catch (const std::exception&) {
    throw InputError("--dirichlet " + spec + ": " + kind + ":N needs " + (non_negative ? "a non-negative" : "an") +
                     " integer N, not '" + digits + "'");
  }
}

// One comparison of where:EXPR, e.g. "z>=2.5": coordinate `axis` against `bound`.
struct Comparison {
  int axis = 0;
  std::string op;
  double bound = 0;
  bool holds(double x) const {
    return op == "<" ? x < bound : op == "<=" ? x <= bound : op == ">" ? x > bound : x >= bound;
  }
};

// EXPR = comparisons AXIS OP NUMBER joined by '&' (blanks allowed around
// them); the error names the token that is not one.
std::vector<Comparison> parse_where(const std::string& spec, const std::string& expression, int ambient) {
  const std::string grammar =
      " is not a comparison AXIS OP NUMBER (axes x, y, z; OP <, <=, >, >=; comparisons joined by &, e.g. "
      "where:x<0.1&z>=2=1)";
  std::vector<Comparison> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t amp = expression.find('&', start);
    const std::string token = trimmed(expression.substr(start, amp == std::string::npos ? amp : amp - start));
    if (token.empty())
      throw InputError("--dirichlet " + spec + ": an empty comparison in where:" + expression + " (" +
                       (expression.empty() ? "nothing after where:" : "a '&' with nothing on one side") + ")");
    Comparison c;
    const std::string axes = "xyz";
    const auto axis = axes.find(token[0]);
    std::size_t at = 1;
    if (axis == std::string::npos) throw InputError("--dirichlet " + spec + ": '" + token + "'" + grammar);
    while (at < token.size() && (token[at] == ' ' || token[at] == '\t')) ++at;
    if (token.compare(at, 2, "<=") == 0 || token.compare(at, 2, ">=") == 0) c.op = token.substr(at, 2);
    else if (at < token.size() && (token[at] == '<' || token[at] == '>')) c.op = token.substr(at, 1);
    else throw InputError("--dirichlet " + spec + ": '" + token + "'" + grammar);
    const std::string number = trimmed(token.substr(at + c.op.size()));
    try {
      std::size_t used = 0;
      c.bound = std::stod(number, &used);
      if (used != number.size() || !std::isfinite(c.bound)) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw InputError("--dirichlet " + spec + ": '" + token + "'" + grammar + ": '" + number +
                       "' is not a finite number");
    }
    c.axis = static_cast<int>(axis);
    if (c.axis >= ambient)
      throw InputError("--dirichlet " + spec + ": '" + token + "': the mesh has no " + axes[axis] +
                       " coordinate (its vertices are in R^" + std::to_string(ambient) + ")");
    out.push_back(c);
    if (amp == std::string::npos) return out;
    start = amp + 1;
  }
}

// "x in [0, 1], y in [-2, 2]": the range of the given vertices' coordinates.
std::string coordinate_ranges(const SimplicialComplex& K, const std::vector<Index>& vertices) {
  std::ostringstream out;
  for (int a = 0; a < K.ambient_dimension() && a < 3; ++a) {
    double lo = INFINITY, hi = -INFINITY;
    for (Index v : vertices) lo = std::min(lo, K.positions()(v, a)), hi = std::max(hi, K.positions()(v, a));
    out << (a ? ", " : "") << "xyz"[a] << " in [" << lo << ", " << hi << "]";
  }
  return out.str();
}

}  // namespace

std::string part_kinds() {
  return "xmin..zmax, boundary, label:N, name:NAME, loop:N, component:N, where:EXPR";
}

Part parse_part(const std::string& spec, const Mesh& mesh, const SimplicialComplex& K, const Box& box) {
  const auto eq = spec.rfind('=');
  // where:x<=1 without a value: its last '=' belongs to the operator.
  const bool operator_eq = eq != std::string::npos && eq > 0 && (spec[eq - 1] == '<' || spec[eq - 1] == '>');
  if (eq == std::string::npos || eq == 0 || operator_eq)
    throw InputError("--dirichlet " + spec +
                     ": expected PART=VALUE, e.g. zmin=0, label:3=1, name:inlet=1, boundary=0, loop:1=0, "
                     "where:x<0.1=1");
  Part part;
  part.spec = spec;
  const std::string where = spec.substr(0, eq), value = spec.substr(eq + 1);
  try {
    std::size_t used = 0;
    part.value = std::stod(value, &used);
    if (used != value.size() || !std::isfinite(part.value)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw InputError("--dirichlet " + spec + ": the value '" + value + "' is not a finite number");
  }
  const int n = K.dimension();
  const auto& boundary = K.on_boundary(0);
  std::string nothing;  // why an empty part is empty, when more can be said than the labels
  static const std::vector<std::string> planes{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  const auto plane = std::find(planes.begin(), planes.end(), where);
  if (plane != planes.end()) {
    const int axis = static_cast<int>(plane - planes.begin()) / 2;
    const bool upper = (plane - planes.begin()) % 2;
    if (axis >= K.ambient_dimension()) throw InputError("--dirichlet " + spec + ": the mesh has no " + "xyz"[axis] + std::string(" coordinate"));
    const double target = upper ? box.lower[axis] + box.extent[axis] : box.lower[axis];
    const double tolerance = 1e-9 * box.extent.maxCoeff();
    for (Index v = 0; v < K.num_vertices(); ++v)
      if (boundary[v] && std::abs(K.positions()(v, axis) - target) <= tolerance) part.vertices.push_back(v);
  } else if (where == "boundary") {
    for (Index v = 0; v < K.num_vertices(); ++v)
      if (boundary[v]) part.vertices.push_back(v);
  } else if (where.rfind("label:", 0) == 0 || where.rfind("name:", 0) == 0) {
    int label = 0;
    if (where[0] == 'l') {
      label = part_index(spec, where, "label", false);
    } else {
      bool found = false;
      for (const auto& [key, name] : mesh.label_names)
        if (key.first == n - 1 && name == where.substr(5)) label = key.second, found = true;
      if (!found)
        throw InputError("--dirichlet " + spec + ": " + mesh.source + " names no boundary group '" + where.substr(5) +
                         "'; its boundary labels: " + label_summary(mesh, n));
    }
    const std::vector<Index> of = complex_vertex_of_row(K, mesh.vertices.rows());
    std::vector<char> in(static_cast<std::size_t>(K.num_vertices()), 0);
    for (const LabelBlock& b : mesh.label_blocks) {
      if (b.dimension != n - 1) continue;
      for (Index i = 0; i < b.labels.size(); ++i)
        if (b.labels[i] == label)
          for (Index c = 0; c < b.simplices.cols(); ++c)
            if (of[b.simplices(i, c)] >= 0) in[of[b.simplices(i, c)]] = 1;
    }
    for (Index v = 0; v < K.num_vertices(); ++v)
      if (in[v]) part.vertices.push_back(v);
  } else if (where.rfind("loop:", 0) == 0) {
    const int index = part_index(spec, where, "loop", true);
    const std::vector<BoundaryLoop> loops = boundary_loops(K);
    if (loops.empty())
      throw InputError("--dirichlet " + spec + ": " + mesh.source + " has no " + loop_noun(n) + " (it is closed)");
    if (index >= static_cast<int>(loops.size()))
      throw InputError("--dirichlet " + spec + ": " + mesh.source + " has " + std::to_string(loops.size()) + " " +
                       loop_noun(n) + (loops.size() == 1 ? "" : "s") + ", loop:0.." + std::to_string(loops.size() - 1) +
                       ": " + loop_summary(mesh, K, loops));
    part.vertices = loops[static_cast<std::size_t>(index)].vertices;
  } else if (where.rfind("component:", 0) == 0) {
    const int index = part_index(spec, where, "component", true);
    const Components components = K.vertex_components();
    if (index >= components.count)
      throw InputError("--dirichlet " + spec + ": " + mesh.source + " has " + std::to_string(components.count) +
                       " connected component" + (components.count == 1 ? "" : "s") + ", component:0.." +
                       std::to_string(components.count - 1) + " (numbered by their first vertex in the file)");
    Index first = -1;
    for (Index v = 0; v < K.num_vertices(); ++v)
      if (components.label[v] == index) {
        if (first < 0) first = v;
        if (boundary[v]) part.vertices.push_back(v);
      }
    nothing = "component " + std::to_string(index) + " (the one of vertex " +
              std::to_string(file_vertex_number(mesh, K.input_vertex()[first])) + " of the file) is closed: it has no "
              "boundary vertex";
  } else if (where.rfind("where:", 0) == 0) {
    const std::string expression = where.substr(6);
    const std::vector<Comparison> comparisons = parse_where(spec, expression, K.ambient_dimension());
    std::vector<Index> on;
    for (Index v = 0; v < K.num_vertices(); ++v) {
      if (!boundary[v]) continue;
      on.push_back(v);
      bool all = true;
      for (const Comparison& c : comparisons) all = all && c.holds(K.positions()(v, c.axis));
      if (all) part.vertices.push_back(v);
    }
    nothing = on.empty() ? "the mesh is closed (no boundary vertex)"
                         : "no boundary vertex satisfies " + expression + "; the boundary vertices span " +
                               coordinate_ranges(K, on);
  } else {
    throw InputError("--dirichlet " + spec + ": unknown part '" + where + "' (" + part_kinds() + ")");
  }
  if (part.vertices.empty() && !nothing.empty())
    throw InputError("--dirichlet " + spec + ": " + mesh.source + ": " + nothing);
  if (part.vertices.empty())
    throw InputError("--dirichlet " + spec + ": no vertex of " + mesh.source + " is in '" + where +
                     "'; its boundary labels: " + label_summary(mesh, n));
  return part;
}

}  // namespace dec::cli::harmonic
