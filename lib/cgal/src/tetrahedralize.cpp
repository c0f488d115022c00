// Tetrahedralisation with CGAL's Mesh_3 (tetrahedralize.hpp). The only
// translation unit that includes Mesh_3: it takes minutes to compile.
//
// The pipeline is make_mesh_3's (CGAL 5.5, make_mesh_3.h, refine_mesh_3.h):
// protect the sharp features, insert initial surface points, Delaunay
// refinement, then odt, lloyd, perturb, exude. We differ in two places:
// - Initial points. Mesh_3's own (Polyhedral_mesh_domain_3::
//   Construct_initial_points) are where random rays from the bounding box's
//   centre hit the surface; a closed component no ray reaches is never
//   discovered and silently left out (three disjoint spheres gave one
//   ball). We add a few vertices of every component to them, and check
//   afterwards that every component is in the mesh.
// - Optimisers are called one by one, to time each and report its return
//   code, with fixed default time limits (make_mesh_3 gives perturb and
//   exude the refinement's running time, so that every result depends on
//   the machine's speed; ours do only when a limit is reached, warned).
// - The default size is a field (size_field.hpp), passed to Mesh_3 as
//   sizing functors for edge, facet and cell size and facet distance.

#include <dec/cgal/tetrahedralize.hpp>
#include <dec/error.hpp>
#include <dec/homotopy.hpp>

#include "numbering.hpp"

#include <Eigen/Geometry>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Random.h>
#include <CGAL/assertions_behaviour.h>
#include <CGAL/exceptions.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/lloyd_optimize_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/odt_optimize_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace dec::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polyhedron = CGAL::Surface_mesh<Point>;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<Kernel, Polyhedron>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const char* to_string(CGAL::Mesh_optimization_return_code code) {
  switch (code) {
    case CGAL::BOUND_REACHED: return "BOUND_REACHED";
    case CGAL::TIME_LIMIT_REACHED: return "TIME_LIMIT_REACHED";
    case CGAL::CANT_IMPROVE_ANYMORE: return "CANT_IMPROVE_ANYMORE";
    case CGAL::CONVERGENCE_REACHED: return "CONVERGENCE_REACHED";
    case CGAL::MAX_ITERATION_NUMBER_REACHED: return "MAX_ITERATION_NUMBER_REACHED";
    case CGAL::ALL_VERTICES_FROZEN: return "ALL_VERTICES_FROZEN";
    default: return "MESH_OPTIMIZATION_UNKNOWN_ERROR";
  }
}

// Seeds CGAL's default generator for the duration of a call and restores
// the caller's afterwards (it is thread-local state of CGAL's).
class SeedDefaultRandom {
 public:
  explicit SeedDefaultRandom(std::uint32_t seed) : saved_(CGAL::get_default_random()) {
    CGAL::get_default_random() = CGAL::Random(seed);
  }
  ~SeedDefaultRandom() { CGAL::get_default_random() = saved_; }
  SeedDefaultRandom(const SeedDefaultRandom&) = delete;
  SeedDefaultRandom& operator=(const SeedDefaultRandom&) = delete;

 private:
  CGAL::Random saved_;
};

// CGAL reports some conditions as warnings, printed on std::cerr even in
// release builds (Mesher_3: "The mesh refinement process can't start").
// During a call they are collected instead, into the statistics or the
// error message: the program's stderr stays one line per error. CGAL's
// handler is process-wide; the collection is per thread, and a warning
// outside a call (or on another thread) is printed as CGAL would.
thread_local std::vector<std::string>* collected_warnings = nullptr;

void collect_warning(const char* type, const char* expression, const char* file, int line, const char* message) {
  std::string text = message && *message ? message : expression;
  text = text.substr(0, text.find('\n'));  // the first line says it
  if (collected_warnings) {
    collected_warnings->push_back("CGAL: " + text);
  } else {
    std::cerr << "CGAL " << type << ": " << expression << " (" << file << ":" << line << "): " << text << "\n";
  }
}

class CollectCgalWarnings {
 public:
  explicit CollectCgalWarnings(std::vector<std::string>& into) : previous_(CGAL::set_warning_handler(collect_warning)) {
    collected_warnings = &into;
  }
  ~CollectCgalWarnings() {
    collected_warnings = nullptr;
    CGAL::set_warning_handler(previous_);
  }
  CollectCgalWarnings(const CollectCgalWarnings&) = delete;
  CollectCgalWarnings& operator=(const CollectCgalWarnings&) = delete;

 private:
  CGAL::Failure_function previous_;
};

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += "; " + line;
  return text;
}

void require(bool condition, const std::string& where, const std::string& what) {
  if (!condition) throw InputError(where + "meshing options: " + what);
}

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// The options with the lengths derived from h filled in (with size 0, the
// size field's, they stay 0); refuses values for which Mesh_3 is not
// guaranteed to terminate (its manual, "Mesh criteria") or that make no
// sense.
MeshingOptions resolve(const MeshingOptions& given, const std::string& where) {
  MeshingOptions o = given;
  for (const auto& [value, name] :
       {std::pair{o.size, "size"}, {o.cell_size, "cell_size"}, {o.facet_size, "facet_size"},
        {o.facet_distance, "facet_distance"}, {o.edge_size, "edge_size"}, {o.facet_angle, "facet_angle"},
        {o.cell_radius_edge_ratio, "cell_radius_edge_ratio"}, {o.feature_angle, "feature_angle"}})
    require(std::isfinite(value), where, std::string(name) + " is not finite");
  require(o.size >= 0, where, "size " + number(o.size) + " is negative (0: the size field)");
  for (const auto& [value, name] : {std::pair{o.cell_size, "cell_size"}, {o.facet_size, "facet_size"},
                                    {o.facet_distance, "facet_distance"}, {o.edge_size, "edge_size"}})
    require(value >= 0, where, std::string(name) + " " + number(value) + " is negative (0: derived from size)");
  if (const double h = o.size; h > 0) {
    if (o.cell_size == 0) o.cell_size = h;
    if (o.facet_size == 0) o.facet_size = h;
    if (o.facet_distance == 0) o.facet_distance = h / 10;
    if (o.edge_size == 0) o.edge_size = h;
  }
  require(o.facet_angle >= 0 && o.facet_angle <= 30, where,
          "facet_angle " + number(o.facet_angle) +
              " is outside [0, 30] degrees (Mesh_3 is guaranteed to terminate up to 30; 0: no bound)");
  require(o.cell_radius_edge_ratio == 0 || o.cell_radius_edge_ratio >= 2, where,
          "cell_radius_edge_ratio " + number(o.cell_radius_edge_ratio) +
              " is below 2 (Mesh_3 is guaranteed to terminate from 2 on; 0: no bound)");
  require(o.feature_angle < 180, where, "feature_angle " + number(o.feature_angle) + " is not below 180 degrees");
  require(o.max_vertices >= 0, where, "max_vertices is negative");
  for (const auto& [opt, name] : {std::pair{&o.odt, "odt"}, {&o.lloyd, "lloyd"}, {&o.perturb, "perturb"},
                                  {&o.exude, "exude"}}) {
    require(std::isfinite(opt->time_limit) && opt->time_limit >= 0, where,
            std::string(name) + ": time limit " + number(opt->time_limit) + " is not ≥ 0");
    require(opt->max_iterations >= 0, where, std::string(name) + ": max_iterations is negative");
    require(std::isfinite(opt->sliver_bound) && opt->sliver_bound >= 0 && opt->sliver_bound < 90, where,
            std::string(name) + ": sliver bound " + number(opt->sliver_bound) + " is outside [0, 90) degrees");
  }
  return o;
}

// Initial points: up to `per_component` vertices of each component of the
// surface, spread over its vertex list, as Mesh_3's init_c3t3 inserts
// its own (make_mesh_3.h): weight 0, dimension 2, the surface patch of the
// vertex. Only vertices inside one patch are used (a vertex on a sharp
// feature belongs to the protecting balls, which would hide it anyway).
void insert_initial_points(C3t3& c3t3, const Domain& domain, const Mesh& surface, const Eigen::VectorXi& component,
                           Index num_components) {
  constexpr Index per_component = 8;
  const auto patch_of = get(CGAL::face_patch_id_t<int>(), domain.polyhedra().front());
  const Index num_faces = static_cast<Index>(surface.simplices.rows());
  // The patch of each vertex row: −1 unseen, −2 on several patches.
  std::vector<int> patch(static_cast<std::size_t>(surface.vertices.rows()), -1);
  for (Index f = 0; f < num_faces; ++f) {
    const int id = get(patch_of, Polyhedron::Face_index(static_cast<Polyhedron::size_type>(f)));
    for (int c = 0; c < 3; ++c) {
      int& p = patch[static_cast<std::size_t>(surface.simplices(f, c))];
      p = p == -1 || p == id ? id : -2;
    }
  }
  std::vector<std::vector<int>> candidates(static_cast<std::size_t>(num_components));
  std::vector<char> listed(patch.size(), 0);
  for (Index f = 0; f < num_faces; ++f)
    for (int c = 0; c < 3; ++c) {
      const int r = surface.simplices(f, c);
      if (listed[static_cast<std::size_t>(r)]++ == 0 && patch[static_cast<std::size_t>(r)] >= 0)
        candidates[static_cast<std::size_t>(component[f])].push_back(r);
    }
  Triangulation& tr = c3t3.triangulation();
  const auto weighted = tr.geom_traits().construct_weighted_point_3_object();
  for (const std::vector<int>& rows : candidates) {
    const Index n = static_cast<Index>(rows.size()), k = std::min(per_component, n);
    for (Index i = 0; i < k; ++i) {
      const int r = rows[static_cast<std::size_t>(i * n / k)];
      const auto v = tr.insert(weighted(Point(surface.vertices(r, 0), surface.vertices(r, 1), surface.vertices(r, 2))));
      if (v == Triangulation::Vertex_handle()) continue;  // hidden by a protecting ball
      c3t3.set_dimension(v, 2);
      c3t3.set_index(v, domain.index_from_surface_patch_index(patch[static_cast<std::size_t>(r)]));
    }
  }
}

// Every component of the surface must have reached the mesh: some
// boundary facet on one of its patches. @throws InputError naming the
// first face of a component left out.
void require_every_component(const Domain& domain, const Mesh& surface, const Eigen::VectorXi& component,
                             Index num_components, const LabelBlock& boundary, const std::string& size) {
  const std::set<int> meshed(boundary.labels.data(), boundary.labels.data() + boundary.labels.size());
  const auto patch_of = get(CGAL::face_patch_id_t<int>(), domain.polyhedra().front());
  std::vector<char> reached(static_cast<std::size_t>(num_components), 0);
  std::vector<Index> first_face(static_cast<std::size_t>(num_components), -1), faces(reached.size(), 0);
  for (Index f = 0; f < surface.simplices.rows(); ++f) {
    const auto c = static_cast<std::size_t>(component[f]);
    if (first_face[c] < 0) first_face[c] = f;
    ++faces[c];
    if (meshed.count(get(patch_of, Polyhedron::Face_index(static_cast<Polyhedron::size_type>(f))))) reached[c] = 1;
  }
  for (std::size_t c = 0; c < reached.size(); ++c)
    if (!reached[c])
      throw InputError(detail::prefix(surface) + "tetrahedralize: Mesh_3 left out the closed component of " +
                       detail::describe_face(surface, first_face[c]) + " (" + std::to_string(faces[c]) +
                       " faces) at size " + size + " (try a smaller size)");
}

// The surface as a CGAL::Surface_mesh, with the vertices the faces use.
Polyhedron polyhedron(const Mesh& surface) {
  Polyhedron p;
  std::vector<Polyhedron::Vertex_index> vertex(static_cast<std::size_t>(surface.vertices.rows()),
                                               Polyhedron::null_vertex());
  for (Index f = 0; f < surface.simplices.rows(); ++f) {
    Polyhedron::Vertex_index corner[3];
    for (int c = 0; c < 3; ++c) {
      const int r = surface.simplices(f, c);
      auto& v = vertex[static_cast<std::size_t>(r)];
      if (v == Polyhedron::null_vertex())
        v = p.add_vertex(Point(surface.vertices(r, 0), surface.vertices(r, 1), surface.vertices(r, 2)));
      corner[c] = v;
    }
    // check_surface accepted the surface: a closed, manifold, consistently
    // oriented surface always fits a halfedge structure.
    if (p.add_face(corner[0], corner[1], corner[2]) == Polyhedron::null_face())
      throw InputError(detail::prefix(surface) + detail::describe_face(surface, f) +
                       ": CGAL's Surface_mesh refused this face");
  }
  return p;
}

// Interior dihedral angles of a tetrahedron, in degrees: at edge (i, j)
// the angle between the faces (i, j, k) and (i, j, l), measured between
// the projections of p_k − p_i and p_l − p_i onto the plane ⟂ p_j − p_i.
void dihedral_angles(const Eigen::Vector3d p[4], double& lo, double& hi) {
  constexpr double pi = 3.14159265358979323846;
  constexpr int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (const auto& e : edges) {
    const Eigen::Vector3d axis = (p[e[1]] - p[e[0]]).normalized();
    Eigen::Vector3d u = p[e[2]] - p[e[0]], w = p[e[3]] - p[e[0]];
    u -= u.dot(axis) * axis;
    w -= w.dot(axis) * axis;
    const double angle = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / pi;
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
}

Mesh to_mesh(const C3t3& c3t3, MeshingStatistics& stats) {
  const Triangulation& tr = c3t3.triangulation();
  const auto bare = tr.geom_traits().construct_point_3_object();
  const auto weight = tr.geom_traits().compute_weight_3_object();
  std::unordered_map<Triangulation::Vertex_handle, int> index;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int i = 0; i < 4; ++i) index.emplace(c->vertex(i), -1);
  // Vertices in the triangulation's (deterministic) order.
  Mesh mesh;
  mesh.vertices.resize(static_cast<Index>(index.size()), 3);
  stats.vertex_weights.resize(static_cast<Index>(index.size()));
  int next = 0;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    const auto it = index.find(v);
    if (it == index.end()) continue;
    it->second = next;
    const Point p = bare(v->point());
    stats.vertex_weights[next] = weight(v->point());
    mesh.vertices.row(next++) << p.x(), p.y(), p.z();
  }
  auto position = [&](int row) { return Point(mesh.vertices(row, 0), mesh.vertices(row, 1), mesh.vertices(row, 2)); };

  const auto num_cells = static_cast<Index>(c3t3.number_of_cells_in_complex());
  mesh.simplices.resize(num_cells, 4);
  mesh.simplex_labels.resize(num_cells);
  stats.min_dihedral_angle = 180;
  stats.max_dihedral_angle = 0;
  stats.volume = 0;
  Index t = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c, ++t) {
    int row[4];
    for (int i = 0; i < 4; ++i) row[i] = index.at(c->vertex(i));
    // Triangulation_3 cells are positively oriented; checked exactly on
    // the doubles we return, since that is what users see.
    if (CGAL::orientation(position(row[0]), position(row[1]), position(row[2]), position(row[3])) != CGAL::POSITIVE)
      std::swap(row[2], row[3]);
    Eigen::Vector3d p[4];
    for (int i = 0; i < 4; ++i) {
      mesh.simplices(t, i) = row[i];
      p[i] = mesh.vertices.row(row[i]).transpose();
    }
    stats.volume += (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]) / 6.0;
    dihedral_angles(p, stats.min_dihedral_angle, stats.max_dihedral_angle);
    mesh.simplex_labels[t] = c3t3.subdomain_index(Triangulation::Cell_handle(c));
  }

  // Boundary facets, outward: seen from the cell of the complex, whose
  // fourth vertex must lie on their negative side.
  LabelBlock boundary;
  boundary.name = "Triangles";
  boundary.dimension = 2;
  const auto num_facets = static_cast<Index>(c3t3.number_of_facets_in_complex());
  boundary.simplices.resize(num_facets, 3);
  boundary.labels.resize(num_facets);
  std::set<int> patches;
  Index f = 0;
  for (auto facet = c3t3.facets_in_complex_begin(); facet != c3t3.facets_in_complex_end(); ++facet, ++f) {
    auto side = *facet;
    if (!c3t3.is_in_complex(side.first)) side = tr.mirror_facet(side);
    const auto cell = side.first;
    const int i = side.second;
    int row[3] = {index.at(cell->vertex((i + 1) & 3)), index.at(cell->vertex((i + 2) & 3)),
                  index.at(cell->vertex((i + 3) & 3))};
    const int opposite = index.at(cell->vertex(i));
    if (CGAL::orientation(position(row[0]), position(row[1]), position(row[2]), position(opposite)) ==
        CGAL::POSITIVE)
      std::swap(row[1], row[2]);
    boundary.simplices.row(f) << row[0], row[1], row[2];
    boundary.labels[f] = c3t3.surface_patch_index(*facet);
    patches.insert(boundary.labels[f]);
  }
  mesh.label_blocks.push_back(std::move(boundary));
  mesh.element_name = "Tetrahedra";
  mesh.index_base = 0;

  stats.vertices = static_cast<Index>(mesh.vertices.rows());
  stats.tetrahedra = num_cells;
  stats.boundary_triangles = num_facets;
  stats.feature_edges = static_cast<Index>(c3t3.number_of_edges());
  stats.corners = static_cast<Index>(c3t3.number_of_corners());
  stats.surface_patches = static_cast<Index>(patches.size());
  return mesh;
}

// A length criterion of Mesh_3 (a "sizing field": FT(Point_3, dimension,
// index), CGAL 5.5 Mesh_criteria_3) that is `factor` times the size field,
// or `constant` where the user gave that length.
struct FieldLength {
  const SizeField* field;
  double constant;
  double factor;
  template <class Index>
  double operator()(const Point& p, int, const Index&) const {
    return constant > 0 ? constant : factor * (*field)(Eigen::Vector3d(p.x(), p.y(), p.z()));
  }
};

// The criteria: constants with a uniform size (as CGAL's own constant
// criteria, so a given --size meshes exactly as before), functors with the
// size field.
Criteria make_criteria(const MeshingOptions& o, const SizeField* field) {
  namespace params = CGAL::parameters;
  // Facets with their vertices on one surface patch only: a facet across a
  // sharp edge would cut the edge off (and change a box's volume).
  if (!field)
    return Criteria(params::edge_size = o.edge_size, params::facet_angle = o.facet_angle,
                    params::facet_size = o.facet_size, params::facet_distance = o.facet_distance,
                    params::facet_topology = CGAL::FACET_VERTICES_ON_SAME_SURFACE_PATCH,
                    params::cell_radius_edge_ratio = o.cell_radius_edge_ratio, params::cell_size = o.cell_size);
  // facet_distance follows the field at a tenth, the ratio of the uniform
  // default (h / 10).
  return Criteria(params::edge_size = FieldLength{field, o.edge_size, 1}, params::facet_angle = o.facet_angle,
                  params::facet_size = FieldLength{field, o.facet_size, 1},
                  params::facet_distance = FieldLength{field, o.facet_distance, 0.1},
                  params::facet_topology = CGAL::FACET_VERTICES_ON_SAME_SURFACE_PATCH,
                  params::cell_radius_edge_ratio = o.cell_radius_edge_ratio,
                  params::cell_size = FieldLength{field, o.cell_size, 1});
}

// The median and largest of the finite values (0 for none).
double median_of(const Eigen::VectorXd& values) {
  std::vector<double> v;
  for (const double x : values) if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
double finite_max(const Eigen::VectorXd& values) {
  double largest = 0;
  for (const double x : values) if (std::isfinite(x)) largest = std::max(largest, x);
  return largest;
}

SizeFieldReport describe(const SizeField& field) {
  SizeFieldReport r;
  r.kind = "lfs";
  r.min = field.sample_size().minCoeff();
  r.median = median_of(field.sample_size());
  r.max = field.sample_size().maxCoeff();
  r.min_size = field.min_size();
  r.max_size = field.max_size();
  r.lfs_min = field.local_feature_size().minCoeff();
  r.lfs_median = median_of(field.local_feature_size());
  r.lfs_max = finite_max(field.local_feature_size());
  r.estimated_vertices = field.estimated_vertices();
  r.samples = static_cast<Index>(field.samples().rows());
  return r;
}

// "0.2", or "lfs field 0.01..0.127" (the field's range at the surface).
std::string size_text(const SizeFieldReport& r) {
  return r.kind == "uniform" ? number(r.median) : r.kind + " field " + number(r.min) + ".." + number(r.max);
}

// A run with sharp features protected that went wrong in a way a run
// without protection may not: on a scan, the size field's small sizes at
// its many short noisy feature polylines make protection insert vertices
// without end (cheburashka: over 30,000 in 5 s).
struct FeatureProtectionFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One Mesh_3 run with these options (the public tetrahedralize retries).
Mesh tetrahedralize_once(const Mesh& surface, const MeshingOptions& options, MeshingStatistics* statistics) {
  const auto start = Clock::now();
  const std::string where = detail::prefix(surface);
  MeshingStatistics stats;
  stats.surface = check_surface(surface);
  require_closed_volume_boundary(surface, stats.surface);
  const MeshingOptions o = resolve(options, where);
  stats.options = o;
  std::optional<SizeField> field;
  if (o.size == 0) {
    const auto field_start = Clock::now();
    field.emplace(surface, o.size_field);
    stats.size_field = describe(*field);
    stats.size_field.seconds = seconds_since(field_start);
  } else {
    stats.size_field.min = stats.size_field.median = stats.size_field.max = o.size;
  }
  const std::string size = size_text(stats.size_field);

  namespace params = CGAL::parameters;
  const CollectCgalWarnings collecting(stats.warnings);
  // Every random number Mesh_3 draws comes from these two generators.
  const SeedDefaultRandom seeded(o.seed);
  CGAL::Random domain_random(o.seed);
  const auto refine_start = Clock::now();
  Domain domain(polyhedron(surface), &domain_random);
  if (o.feature_angle > 0) domain.detect_features(o.feature_angle);
  const Criteria criteria = make_criteria(o, field ? &*field : nullptr);
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  // The size field's own cap, where the user set none: twice its budget
  // (its estimate is an overestimate on the meshes we measured).
  const Index field_cap = field && o.max_vertices == 0 ? 2 * o.size_field.vertex_budget : 0;
  const Index max_vertices = o.max_vertices > 0 ? o.max_vertices : field_cap;
  const auto mesh_options =
      params::mesh_3_options(params::maximal_number_of_vertices = static_cast<std::size_t>(max_vertices),
                             params::pointer_to_error_code = &error);
  // make_mesh_3_impl (CGAL 5.5 make_mesh_3.h) with initial points on every
  // component added between its initialisation (protecting balls on the
  // features; Mesh_3's ray-shot surface points where needed) and the
  // refinement.
  C3t3 c3t3;
  CGAL::Mesh_3::internal::C3t3_initializer<C3t3, Domain, Criteria,
                                           CGAL::Mesh_3::internal::has_Has_features<Domain>::value>()(
      c3t3, domain, criteria, o.feature_angle > 0, mesh_options);
  insert_initial_points(c3t3, domain, surface, stats.surface.face_component, stats.surface.components);
  CGAL::refine_mesh_3(c3t3, domain, criteria, params::no_perturb(), params::no_exude(), params::no_odt(),
                      params::no_lloyd(), params::no_reset_c3t3(),
                      o.manifold ? params::manifold() : params::non_manifold(), mesh_options);
  stats.refine_seconds = seconds_since(refine_start);
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED && field_cap > 0 && o.feature_angle > 0)
    throw FeatureProtectionFailure("the mesh needed more than twice the size field's vertex budget (" +
                                   std::to_string(field_cap) + " vertices)");
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED && field_cap > 0)
    throw InputError(where + "tetrahedralize: the mesh needs more than twice the size field's vertex budget (" +
                     std::to_string(field_cap) + " vertices) at size " + size + " (give a --size)");
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED)
    throw InputError(where + "tetrahedralize: the mesh needs more than max_vertices = " +
                     std::to_string(o.max_vertices) + " vertices at size " + size +
                     " (raise the limit or the size)");

  auto run = [&](const char* name, auto&& optimise) {
    const auto t0 = Clock::now();
    const CGAL::Mesh_optimization_return_code code = optimise();
    stats.optimisers.push_back({name, to_string(code), seconds_since(t0)});
    if (code == CGAL::TIME_LIMIT_REACHED)
      stats.warnings.push_back(std::string(name) + " stopped on its time limit (" +
                               number(stats.optimisers.back().seconds) +
                               " s): the mesh now depends on the machine's speed (a time limit of 0 is none)");
  };
  if (o.odt.enabled)
    run("odt", [&] {
      return CGAL::odt_optimize_mesh_3(c3t3, domain, params::time_limit = o.odt.time_limit,
                                       params::max_iteration_number = o.odt.max_iterations);
    });
  if (o.lloyd.enabled)
    run("lloyd", [&] {
      return CGAL::lloyd_optimize_mesh_3(c3t3, domain, params::time_limit = o.lloyd.time_limit,
                                         params::max_iteration_number = o.lloyd.max_iterations);
    });
  if (o.perturb.enabled)
    run("perturb", [&] {
      return CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = o.perturb.time_limit,
                                  params::sliver_bound = o.perturb.sliver_bound);
    });
  if (o.exude.enabled)
    run("exude", [&] {
      return CGAL::exude_mesh_3(c3t3, params::time_limit = o.exude.time_limit,
                                params::sliver_bound = o.exude.sliver_bound);
    });
  if (c3t3.number_of_cells_in_complex() == 0)
    throw InputError(where + "tetrahedralize: Mesh_3 produced no tetrahedra at size " + size +
                     " (try a smaller size)" + joined(stats.warnings));

  Mesh mesh = to_mesh(c3t3, stats);
  require_every_component(domain, surface, stats.surface.face_component, stats.surface.components,
                          mesh.label_blocks.front(), size);
  mesh.source = "tetrahedralize(" + (surface.source.empty() ? std::string("surface") : surface.source) +
                ", size=" + size + ")";
  stats.total_seconds = seconds_since(start);
  if (statistics) *statistics = std::move(stats);
  return mesh;
}

// The first line of a CGAL failure (its message spans many lines of
// debugging output).
std::string first_line(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
    if (line.find("Explanation:") != std::string::npos) return line.substr(line.find(':') + 2);
  return text.substr(0, text.find('\n'));
}

}  // namespace

// One tetrahedralisation, with the feature-protection fallback.
Mesh mesh_with_fallback(const Mesh& surface, const MeshingOptions& options, MeshingStatistics* statistics) {
  const std::string where = detail::prefix(surface);
  std::string reason;
  try {
    return tetrahedralize_once(surface, options, statistics);
  } catch (const CGAL::Failure_exception& e) {
    // Mesh_3's protection of sharp features fails on some scanned surfaces
    // (their noise makes short, kinked feature polylines): one known CGAL
    // 5.5 failure is "A facet is not in conflict with its refinement
    // point" in Refine_facets_3.h. Without protection the same surface
    // meshes; that retry is announced, never silent.
    reason = first_line(e.what());
  } catch (const FeatureProtectionFailure& e) {
    reason = e.what();
  }
  if (!(options.feature_angle > 0) || !options.retry_without_features)
    throw InputError(where + "tetrahedralize: CGAL Mesh_3 failed: " + reason +
                     (options.feature_angle > 0 ? " (with sharp features protected at " +
                                                      number(options.feature_angle) + "°: try --feature-angle 0)"
                                                : ""));
  MeshingOptions plain = options;
  plain.feature_angle = 0;
  try {
    Mesh mesh = tetrahedralize_once(surface, plain, statistics);
    const std::string warning = "Mesh_3 failed while protecting sharp features at " +
                                number(options.feature_angle) + "° (" + reason +
                                "): meshed again without feature protection, so sharp edges are not kept exactly";
    mesh.warnings.push_back(warning);
    if (statistics) statistics->warnings.push_back(warning);
    return mesh;
  } catch (const CGAL::Failure_exception& again) {
    throw InputError(where + "tetrahedralize: CGAL Mesh_3 failed: " + reason + ", and again without feature " +
                     "protection: " + first_line(again.what()));
  }
}

// Betti numbers over Q as text, e.g. "(1, 0, 1)".
std::string betti_text(const std::vector<int>& betti) {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < betti.size(); ++i) out << (i ? ", " : "") << betti[i];
  return out.str() + ")";
}

Mesh tetrahedralize(const Mesh& surface, const MeshingOptions& options, MeshingStatistics* statistics) {
  const std::string where = detail::prefix(surface);
  // The mesh's boundary must be the surface, topologically: at a size
  // coarser than the surface's features Mesh_3 can fuse parts that come
  // close (a model's ears with its head, making a handle), and every DEC
  // count on the volume is then wrong. The Betti numbers of the boundary
  // are compared with the surface's, exactly (HomotopyOperator); on a
  // mismatch the surface is meshed again (below), announced.
  const SimplicialComplex surface_complex = surface.complex();
  const std::vector<int> expected = HomotopyOperator(surface_complex).betti_numbers();
  auto boundary_betti = [](const Mesh& mesh) {
    const std::optional<SimplicialComplex> boundary = mesh.complex().boundary_complex();
    return boundary ? HomotopyOperator(*boundary).betti_numbers() : std::vector<int>{};
  };
  // The full mesh is checked; on a mismatch the refinement alone (no
  // optimiser, a fraction of the time) tells who fused the parts: when it
  // has the surface's topology, an optimiser moving boundary vertices did
  // (perturb and lloyd do on scans), and only exude is kept; otherwise the
  // size was too coarse, and it is halved. A right mesh costs one run.
  const auto start = Clock::now();
  MeshingOptions o = options;
  std::vector<std::string> notes;
  for (int attempt = 0;; ++attempt) {
    MeshingStatistics stats;
    Mesh mesh = mesh_with_fallback(surface, o, &stats);
    const std::vector<int> found = boundary_betti(mesh);
    if (found == expected) {
      for (auto note = notes.rbegin(); note != notes.rend(); ++note) {
        mesh.warnings.insert(mesh.warnings.begin(), *note);
        stats.warnings.insert(stats.warnings.begin(), *note);
      }
      stats.total_seconds = seconds_since(start);
      if (statistics) *statistics = std::move(stats);
      return mesh;
    }
    const std::string size = size_text(stats.size_field);
    const bool moving = o.odt.enabled || o.lloyd.enabled || o.perturb.enabled;
    std::ostringstream note;
    note << "at size " << size << " the mesh's boundary has Betti numbers " << betti_text(found)
         << " where the surface has " << betti_text(expected);
    if (options.match_topology && moving) {
      MeshingOptions probe = o;
      for (OptimiserOptions* opt : {&probe.odt, &probe.lloyd, &probe.perturb, &probe.exude}) opt->enabled = false;
      if (boundary_betti(mesh_with_fallback(surface, probe, nullptr)) == expected) {
        notes.push_back(note.str() + ", which the refinement alone had right: meshed again with exude only (odt, " +
                        "lloyd and perturb move boundary vertices)");
        o.odt.enabled = o.lloyd.enabled = o.perturb.enabled = false;
        --attempt;  // not a change of size
        continue;
      }
    }
    note << " (parts closer than the size were fused)";
    if (!options.match_topology || attempt >= options.max_topology_retries)
      throw InputError(where + "tetrahedralize: " + note.str() + ": try a smaller --size");
    if (o.size > 0) {
      notes.push_back(note.str() + ": meshed again at size " + number(o.size / 2));
      o.size /= 2;
    } else {
      // The whole field halved: its factor and both clamps.
      notes.push_back(note.str() + ": meshed again with the size field halved");
      o.size_field.lfs_factor /= 2;
      o.size_field.max_size = stats.size_field.max_size / 2;
      o.size_field.min_size = stats.size_field.min_size / 2;
    }
  }
}

Mesh box_surface(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  if (!lower.allFinite() || !upper.allFinite() || !(lower.array() < upper.array()).all()) {
    std::ostringstream msg;
    msg << "box_surface: need lower < upper in every coordinate (finite), not lower = (" << lower.transpose()
        << "), upper = (" << upper.transpose() << ")";
    throw InputError(msg.str());
  }
  Mesh mesh;
  // Corner i has coordinate k from upper where bit k of i is set.
  mesh.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) mesh.vertices(i, k) = (i >> k) & 1 ? upper[k] : lower[k];
  // The six sides as quadrilaterals, counter-clockwise seen from outside.
  const int sides[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  mesh.simplices.resize(12, 3);
  for (int s = 0; s < 6; ++s) {
    mesh.simplices.row(2 * s) << sides[s][0], sides[s][1], sides[s][2];
    mesh.simplices.row(2 * s + 1) << sides[s][0], sides[s][2], sides[s][3];
  }
  std::ostringstream source;
  source << "box_surface(lower=(" << lower.x() << ", " << lower.y() << ", " << lower.z() << "), upper=("
         << upper.x() << ", " << upper.y() << ", " << upper.z() << "))";
  mesh.source = source.str();
  return mesh;
}

Mesh tetrahedralize_box(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double h,
                        const MeshingOptions& options, MeshingStatistics* statistics) {
  if (!(std::isfinite(h) && h > 0)) throw InputError("tetrahedralize_box: size h = " + number(h) + " is not > 0");
  if (!(options.feature_angle > 0 && options.feature_angle < 90))
    throw InputError("tetrahedralize_box: feature_angle " + number(options.feature_angle) +
                     " must be in (0, 90) degrees, or the box's edges are not protected");
  MeshingOptions o = options;
  o.size = h;
  return tetrahedralize(box_surface(lower, upper), o, statistics);
}

}  // namespace dec::cgal
