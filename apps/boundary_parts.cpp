// `--dirichlet PART=VALUE`: the boundary parts of `dec harmonic laplace`
// (boundary_parts.hpp, docs/harmonic.md).

#include "boundary_parts.hpp"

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

Part parse_part(const std::string& spec, const Mesh& mesh, const SimplicialComplex& K, const Box& box) {
  const auto eq = spec.rfind('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--dirichlet " + spec + ": expected PART=VALUE, e.g. zmin=0, label:3=1, name:inlet=1, boundary=0");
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
      try {
        std::size_t used = 0;
        label = std::stoi(where.substr(6), &used);
        if (used + 6 != where.size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw InputError("--dirichlet " + spec + ": label:N needs an integer N");
      }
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
  } else {
    throw InputError("--dirichlet " + spec + ": unknown part '" + where +
                     "' (xmin, xmax, ymin, ymax, zmin, zmax, boundary, label:N, name:NAME)");
  }
  if (part.vertices.empty())
    throw InputError("--dirichlet " + spec + ": no vertex of " + mesh.source + " is in '" + where +
                     "'; its boundary labels: " + label_summary(mesh, n));
  return part;
}

}  // namespace dec::cli::harmonic
