// `dec tetrahedralize`: tetrahedral meshes with the CGAL component
// (docs/cli-tetrahedralize.md):
//   dec tetrahedralize SURFACE -o OUT [criteria] [--optimize LIST] [--seed N]
//   dec tetrahedralize --box x0,y0,z0,x1,y1,z1 --size h -o OUT
//   dec tetrahedralize --points FILE -o OUT          (Delaunay of the vertices)
//   dec tetrahedralize SURFACE --check               (the surface checks only)
// Built without the component, the subcommand and its options exist and it
// fails with one line saying so.

#include "commands.hpp"
#include "option_checks.hpp"
#include "output_paths.hpp"
#include "mesh_input.hpp"
#include "resources.hpp"

#include <dec/error.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/version.hpp>
#if DEC_WITH_CGAL

#include <dec/cgal/delaunay.hpp>
#include <dec/cgal/surface_check.hpp>
#include <dec/cgal/tetrahedralize.hpp>
#include <dec/cgal/version.hpp>
#endif

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dec::cli {

namespace {

struct TetrahedralizeOptions {
  MeshInput input;       // SURFACE (positional) and the reader options
  std::string points;    // --points FILE
  std::vector<double> box;
  std::string output;
  double size = 0, cell_size = 0, facet_size = 0, facet_distance = 0, facet_angle = 25, radius_edge = 3,
         edge_size = 0, feature_angle = 60, time_limit = 0, sliver_bound = 0;
  std::vector<std::string> optimize;
  std::uint32_t seed = 0;
  long long max_vertices = 0;
  double max_cells = 2e7;  // --max-cells: the default cap on the estimated tetrahedra
  bool check_only = false, json = false, force = false;
};


#if DEC_WITH_CGAL

// Tetrahedra Mesh_3 makes per h³ of volume at cell and facet size h,
// measured with --box 0,0,0,1,1,1: --size 0.1, 0.05, 0.025 gave 4,586,
// 34,970 and 275,347 tetrahedra (4.6, 4.4, 4.3 per h³) in 0.5, 2.2 and
// 14 s, 126 MB peak (about 400 B per tetrahedron): 2e7 would take some
// 20 minutes and 8 GB.
constexpr double cells_per_cubed_size = 4.4;

// Refuses, before meshing, a volume whose estimated tetrahedra exceed
// --max-cells (default 2e7), unless --force.
void check_cell_estimate(const TetrahedralizeOptions& t, double volume, const std::string& what) {
  const double h = t.cell_size > 0 ? t.cell_size : t.size;
  if (!(h > 0) || !(volume > 0) || t.force) return;
  const double cells = cells_per_cubed_size * volume / (h * h * h);
  if (cells <= t.max_cells) return;
  std::ostringstream message;
  message << what << ": " << (std::isfinite(cells) ? "about " : "") << resources::format_count(cells)
          << " tetrahedra (" << cells_per_cubed_size << " per h^3 of the volume " << volume << ", h = " << h
          << "), above the cap of "
          << resources::format_count(t.max_cells)
          << " (pass --max-cells N or --force to mesh anyway, or a larger --size)";
  throw InputError(message.str());
}

// The volume a closed, consistently oriented triangle surface encloses:
// the divergence theorem, |Σ det(a, b, c)| / 6.
double enclosed_volume(const Mesh& surface) {
  if (surface.dimension() != 2 || surface.vertices.cols() != 3) return 0;
  double six_volume = 0;
  for (Index f = 0; f < surface.simplices.rows(); ++f) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) m.row(i) = surface.vertices.row(surface.simplices(f, i));
    six_volume += m.determinant();
  }
  return std::abs(six_volume) / 6;
}

nlohmann::json to_json(const cgal::SurfaceDefect& d) {
  return {{"count", d.count}, {"message", d.count > 0 ? nlohmann::json(d.message) : nlohmann::json()}};
}

nlohmann::json describe_surface(const cgal::SurfaceReport& r) {
  const cgal::SurfaceDefect* problem = r.first_problem();
  return {{"triangles", r.triangles},
          {"vertices", r.vertices},
          {"edges", r.edges},
          {"components", r.components},
          {"closed", r.closed()},
          {"manifold", r.manifold()},
          {"consistently_oriented", r.consistently_oriented()},
          {"self_intersecting", r.self_intersecting()},
          {"self_intersection_checked", r.self_intersection_checked},
          {"volume_checked", r.volume_checked},
          {"outward_oriented", r.outward_oriented()},
          {"enclosed_volume", r.volume_checked ? nlohmann::json(r.enclosed_volume) : nlohmann::json()},
          {"meshable", r.meshable()},
          {"problem", problem ? nlohmann::json(problem->message) : nlohmann::json()},
          {"boundary_edges", to_json(r.boundary_edges)},
          {"non_manifold_edges", to_json(r.non_manifold_edges)},
          {"non_manifold_vertices", to_json(r.non_manifold_vertices)},
          {"orientation_conflicts", to_json(r.orientation_conflicts)},
          {"degenerate_faces", to_json(r.degenerate_faces)},
          {"self_intersections", to_json(r.self_intersections)},
          {"inward_components", to_json(r.inward_components)}};
}

// What Mesh_3 needs, as checks (text output).
std::vector<Check> surface_checks(const cgal::SurfaceReport& r) {
  auto defect = [](const char* name, const cgal::SurfaceDefect& d, const char* none) {
    return Check{name, d.count == 0, d.count == 0 ? std::string(none) : d.message};
  };
  std::vector<Check> checks{defect("closed", r.boundary_edges, "no boundary edge"),
                            defect("manifold edges", r.non_manifold_edges, "every edge in two faces or fewer"),
                            defect("manifold vertices", r.non_manifold_vertices, "one fan of faces at each vertex"),
                            defect("consistent orientation", r.orientation_conflicts, "no edge run twice one way"),
                            defect("no zero-area face", r.degenerate_faces, "every face has positive area")};
  if (r.self_intersection_checked)
    checks.push_back(defect("no self-intersection", r.self_intersections, "no two faces intersect"));
  else
    checks.push_back({"no self-intersection", false, "not checked: the surface is not an oriented manifold"});
  return checks;
}

void print_surface(const std::string& name, const cgal::SurfaceReport& r) {
  std::cout << "surface " << name << ": " << r.triangles << " triangles, " << r.vertices << " vertices, "
            << r.components << (r.components == 1 ? " component" : " components") << "\n";
  print_checks(surface_checks(r));
  if (r.volume_checked) {
    std::cout << "  enclosed volume " << r.enclosed_volume << "; "
              << (r.outward_oriented()
                      ? std::string("oriented outward")
                      : std::to_string(r.inward_components.count) + " of " + std::to_string(r.components) +
                            " components oriented inward (allowed: the inside test ignores orientation)")
              << "\n";
  }
}

// With the size field, `size` and the lengths that follow it are the
// field's median at the surface (numbers, as in dec-cli/1 before the
// field; the field itself is in "size_field").
nlohmann::json describe_options(const cgal::MeshingOptions& o, const cgal::SizeFieldReport& field) {
  nlohmann::json optimisers = nlohmann::json::array();
  nlohmann::json time_limits = nlohmann::json::object();
  for (const auto& [name, opt] : {std::pair{"odt", &o.odt}, {"lloyd", &o.lloyd}, {"perturb", &o.perturb},
                                  {"exude", &o.exude}}) {
    if (opt->enabled) optimisers.push_back(name);
    time_limits[name] = opt->time_limit;
  }
  auto length = [&](double value, double factor) { return value > 0 ? value : factor * field.median; };
  return {{"size", length(o.size, 1)},
          {"size_field", field.kind},
          {"cell_size", length(o.cell_size, 1)},
          {"facet_size", length(o.facet_size, 1)},
          {"facet_distance", length(o.facet_distance, 0.1)},
          {"facet_angle", o.facet_angle},
          {"cell_radius_edge_ratio", o.cell_radius_edge_ratio},
          {"edge_size", length(o.edge_size, 1)},
          {"feature_angle", o.feature_angle},
          {"manifold", o.manifold},
          {"max_vertices", o.max_vertices},
          {"optimize", optimisers},
          {"time_limit", o.perturb.time_limit},
          {"time_limits", time_limits},
          {"seed", o.seed}};
}

nlohmann::json describe_size_field(const cgal::SizeFieldReport& r, const cgal::MeshingOptions& o) {
  nlohmann::json doc{{"kind", r.kind}, {"min", r.min}, {"median", r.median}, {"max", r.max}};
  if (r.kind == "uniform") return doc;
  doc.update({{"min_size", r.min_size},
              {"max_size", r.max_size},
              {"lfs", {{"min", r.lfs_min}, {"median", r.lfs_median}, {"max", r.lfs_max}}},
              {"lfs_factor", o.size_field.lfs_factor},
              {"grading", o.size_field.grading},
              {"vertex_budget", o.size_field.vertex_budget},
              {"estimated_vertices", r.estimated_vertices},
              {"samples", r.samples},
              {"seconds", r.seconds}});
  return doc;
}

cgal::MeshingOptions meshing_options(const TetrahedralizeOptions& t, const CLI::App* cmd) {
  cgal::MeshingOptions o;
  o.size = t.size;
  o.cell_size = t.cell_size;
  o.facet_size = t.facet_size;
  o.facet_distance = t.facet_distance;
  o.facet_angle = t.facet_angle;
  o.cell_radius_edge_ratio = t.radius_edge;
  o.edge_size = t.edge_size;
  o.feature_angle = t.feature_angle;
  // An angle the user chose is kept: a failure then is an error, not a retry.
  o.retry_without_features = cmd->get_option("--feature-angle")->count() == 0;
  o.max_vertices = static_cast<Index>(t.max_vertices);
  o.seed = t.seed;
  if (cmd->get_option("--optimize")->count() > 0) {
    for (cgal::OptimiserOptions* opt : {&o.odt, &o.lloyd, &o.perturb, &o.exude}) opt->enabled = false;
    for (const std::string& name : t.optimize) {
      if (name == "odt") o.odt.enabled = true;
      if (name == "lloyd") o.lloyd.enabled = true;
      if (name == "perturb") o.perturb.enabled = true;
      if (name == "exude") o.exude.enabled = true;
    }
  }
  // Without --time-limit, the library's defaults (per optimiser).
  if (cmd->get_option("--time-limit")->count() > 0)
    for (cgal::OptimiserOptions* opt : {&o.odt, &o.lloyd, &o.perturb, &o.exude}) opt->time_limit = t.time_limit;
  if (cmd->get_option("--sliver-bound")->count() > 0)
    for (cgal::OptimiserOptions* opt : {&o.perturb, &o.exude}) opt->sliver_bound = t.sliver_bound;
  return o;
}

// The meshing options given on the command line, for refusing them with
// --points (a Delaunay triangulation has no criteria).
std::vector<std::string> meshing_flags_given(const CLI::App* cmd) {
  std::vector<std::string> given;
  for (const char* name : {"--size", "--cell-size", "--facet-size", "--facet-distance", "--facet-angle",
                           "--radius-edge", "--edge-size", "--feature-angle", "--optimize", "--time-limit", "--sliver-bound", "--seed",
                           "--max-vertices"})
    if (cmd->get_option(name)->count() > 0) given.push_back(name);
  return given;
}

// Mesh_3's messages name MeshingOptions' fields ("max_vertices = 16"); the
// user typed the flags ("--max-vertices").
std::string with_flag_names(std::string text) {
  for (const char* field : {"max_vertices", "feature_angle", "facet_angle", "facet_size", "facet_distance",
                            "cell_size", "edge_size", "radius_edge", "sliver_bound", "time_limit"}) {
    std::string flag = std::string("--") + field;
    std::replace(flag.begin(), flag.end(), '_', '-');
    const std::string name = field;
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + flag.size()))
      text.replace(at, name.size(), flag);
  }
  return text;
}

int run(const TetrahedralizeOptions& t, const CLI::App* cmd) {
  const bool has_surface = !t.input.path.empty(), has_box = !t.box.empty(), has_points = !t.points.empty();
  if (has_surface + has_box + has_points != 1)
    throw InputError("tetrahedralize needs exactly one input: a SURFACE file, --box or --points");
  if (t.check_only && !has_surface) throw InputError("--check applies to a SURFACE file, not to --box or --points");
  if (!t.check_only && t.output.empty()) throw InputError("tetrahedralize needs -o OUT (or --check)");
  if (t.check_only && !t.output.empty()) throw InputError("--check writes nothing: drop -o " + t.output);
  // An unknown output format fails before any work.
  const std::string format = t.check_only ? std::string() : io::format_of(t.output);

  nlohmann::json doc{{"schema", schema}, {"command", "tetrahedralize"}};
  if (t.check_only) {
    const Mesh surface = load_mesh(t.input, t.json);
    const cgal::SurfaceReport report = cgal::check_surface(surface);
    if (t.json) {
      doc["input"] = describe_input(t.input, surface);
      doc["input"]["kind"] = "surface";
      doc["surface"] = describe_surface(report);
      print_json(doc);
    } else {
      print_surface(t.input.path, report);
    }
    if (report.meshable()) return 0;
    try {  // the first defect as the error line, the report above it on stdout
      cgal::require_closed_volume_boundary(surface, report);
    } catch (const InputError& e) {
      std::cerr << "dec: error: " << e.what() << "\n";
    }
    return 1;
  }

  Mesh mesh;
  cgal::MeshingStatistics stats;
  if (has_points) {
    if (const auto given = meshing_flags_given(cmd); !given.empty())
      throw InputError(given.front() + " applies to a SURFACE or --box, not to --points (a Delaunay triangulation)");
    if (!t.input.component.empty())
      throw InputError("--component " + t.input.component +
                       " applies to a SURFACE (one of its connected components), not to --points (every vertex row)");
    MeshInput points = t.input;
    points.path = t.points;
    const Mesh input = load_mesh(points, t.json);
    const auto start = std::chrono::steady_clock::now();
    mesh = cgal::delaunay(input);
    stats.total_seconds = seconds_since(start);
    doc["input"] = describe_input(points, input);
    doc["input"]["kind"] = "points";
  } else if (has_box) {
    if (cmd->get_option("--size")->count() == 0) throw InputError("--box needs --size h");
    const Eigen::Vector3d lower(t.box[0], t.box[1], t.box[2]), upper(t.box[3], t.box[4], t.box[5]);
    if (!(lower.array() < upper.array()).all()) {
      std::ostringstream message;
      message << "--box " << t.box[0] << "," << t.box[1] << "," << t.box[2] << "," << t.box[3] << "," << t.box[4]
              << "," << t.box[5] << ": needs x0 < x1, y0 < y1 and z0 < z1 (the corners x0,y0,z0,x1,y1,z1)";
      throw InputError(message.str());
    }
    check_cell_estimate(t, (upper - lower).cwiseAbs().prod(), "--box");
    mesh = cgal::tetrahedralize_box(lower, upper, t.size, meshing_options(t, cmd), &stats);
    doc["input"] = {{"kind", "box"}, {"box", t.box}};
  } else {
    const Mesh surface = load_mesh(t.input, t.json);
    if (!t.check_only) check_cell_estimate(t, enclosed_volume(surface), t.input.path);
    mesh = cgal::tetrahedralize(surface, meshing_options(t, cmd), &stats);
    doc["input"] = describe_input(t.input, surface);
    doc["input"]["kind"] = "surface";
  }
  io::write_mesh(t.output, mesh);
  if (!t.json)
    for (const std::string& warning : stats.warnings) std::cerr << "dec: warning: " << mesh.source << ": " << warning << "\n";

  if (t.json) {
    doc["file"] = t.output;
    doc["format"] = format;
    doc["cgal_version"] = cgal::cgal_version();
    doc["mesh"] = {{"source", mesh.source},
                   {"dimension", mesh.dimension()},
                   {"vertices", mesh.vertices.rows()},
                   {"simplices", mesh.simplices.rows()}};
    doc["seconds"] = {{"total", stats.total_seconds}};
    if (!has_points) {
      doc["surface"] = describe_surface(stats.surface);
      doc["options"] = describe_options(stats.options, stats.size_field);
      doc["size_field"] = describe_size_field(stats.size_field, stats.options);
      doc["mesh"].update({{"boundary_triangles", stats.boundary_triangles},
                          {"feature_edges", stats.feature_edges},
                          {"corners", stats.corners},
                          {"surface_patches", stats.surface_patches},
                          {"volume", stats.volume},
                          {"min_dihedral_angle", stats.min_dihedral_angle},
                          {"max_dihedral_angle", stats.max_dihedral_angle}});
      nlohmann::json optimisers = nlohmann::json::array();
      for (const auto& r : stats.optimisers)
        optimisers.push_back({{"name", r.name}, {"result", r.result}, {"seconds", r.seconds}});
      doc["optimisers"] = optimisers;
      doc["seconds"]["refine"] = stats.refine_seconds;
      doc["warnings"] = stats.warnings;
    }
    print_json(doc);
    return 0;
  }
  if (has_surface) print_surface(t.input.path, stats.surface);
  if (!has_points) {
    const cgal::MeshingOptions& o = stats.options;
    const cgal::SizeFieldReport& f = stats.size_field;
    auto length = [&](double value, const char* field_text) {
      std::ostringstream s;
      if (value > 0) s << value; else s << field_text;
      return s.str();
    };
    std::cout << "Mesh_3 (CGAL " << cgal::cgal_version() << "): size ";
    if (f.kind == "uniform")
      std::cout << o.size;
    else
      std::cout << "h(x) = " << f.kind << " field, " << f.min << " to " << f.max << " at the surface (median "
                << f.median << ", clamp " << f.min_size << " to " << f.max_size << ", estimated "
                << static_cast<long long>(f.estimated_vertices) << " vertices)";
    std::cout << ", cell size " << length(o.cell_size, "h(x)") << ", facet size " << length(o.facet_size, "h(x)")
              << ", facet distance " << length(o.facet_distance, "h(x)/10") << ", facet angle " << o.facet_angle
              << ", radius-edge " << o.cell_radius_edge_ratio << ", edge size " << length(o.edge_size, "h(x)")
              << ", feature angle " << o.feature_angle << ", seed " << o.seed << "\n";
    std::cout << "  refine " << stats.refine_seconds << " s";
    for (const auto& r : stats.optimisers) std::cout << "; " << r.name << " " << r.result << " " << r.seconds << " s";
    std::cout << "; total " << stats.total_seconds << " s\n";
    std::cout << "  " << stats.tetrahedra << " tetrahedra, " << stats.vertices << " vertices, "
              << stats.boundary_triangles << " boundary triangles in " << stats.surface_patches << " patches, "
              << stats.corners << " corners, " << stats.feature_edges << " feature edges\n";
    std::cout << "  volume " << stats.volume << ", dihedral angles " << stats.min_dihedral_angle << " to "
              << stats.max_dihedral_angle << " degrees\n";
  }
  std::cout << "wrote " << t.output << ": " << mesh.source << ", " << mesh.vertices.rows() << " vertices, "
            << mesh.simplices.rows() << (mesh.dimension() == 3 ? " tetrahedra" : " triangles") << "\n";
  return 0;
}

#endif  // DEC_WITH_CGAL

}  // namespace

Run add_tetrahedralize(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "tetrahedralize",
      "Tetrahedralise the volume a closed triangle surface encloses (CGAL Mesh_3), a box, or the Delaunay "
      "triangulation of a mesh file's vertices (CGAL component)");
  auto t = std::make_shared<TetrahedralizeOptions>();
  add_mesh_input(cmd, t->input, "Closed triangle surface (any readable format)");
  cmd->get_option("mesh")->required(false);
  cmd->add_option("--box", t->box, "Mesh the box x0,y0,z0,x1,y1,z1 instead (needs --size)")
      ->delimiter(',')
      ->expected(6);
  cmd->add_option("--points", t->points, "Delaunay triangulation of this mesh file's vertices instead");
  add_output_file(cmd, "-o,--output", t->output, "Output mesh file (format from the extension)");
  cmd->add_flag("--check", t->check_only,
                "Only check the surface (closed, manifold, oriented, no self-intersection); exit 1 if it cannot "
                "be meshed");
  cmd->add_option("--size", t->size,
                  "Uniform target edge length h (default: a field from the surface's local feature size, "
                  "between a tenth of the bounding-box diagonal and a vertex budget)")
      ->check(positive_number);
  cmd->add_option("--cell-size", t->cell_size, "Upper bound on tetrahedra's circumradius (default h)")
      ->check(positive_number);
  cmd->add_option("--facet-size", t->facet_size, "Upper bound on boundary facets' Delaunay-ball radius (default h)")
      ->check(positive_number);
  cmd->add_option("--facet-distance", t->facet_distance, "Upper bound on facets' distance to the surface (default h/10)")
      ->check(positive_number);
  cmd->add_option("--facet-angle", t->facet_angle, "Lower bound on boundary facets' angles, degrees (default 25)")
      ->check(CLI::Range(0.0, 30.0));
  cmd->add_option("--radius-edge", t->radius_edge,
                  "Upper bound on tetrahedra's circumradius / shortest edge (default 3; 0: none)")
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--edge-size", t->edge_size, "Upper bound on edge length along sharp features (default h)")
      ->check(positive_number);
  cmd->add_option("--feature-angle", t->feature_angle,
                  "Sharp features: edges whose face normals differ by more than this, degrees (default 60, and "
                  "without protection, announced, where Mesh_3 fails to protect them; 0: none)")
      ->check(CLI::Range(0.0, 179.0));
  cmd->add_option("--optimize", t->optimize,
                  "Optimisers to run, comma-separated from odt, lloyd, perturb, exude, or none (default perturb,exude)")
      ->delimiter(',')
      ->check(CLI::IsMember({"odt", "lloyd", "perturb", "exude", "none"}));
  cmd->add_option("--time-limit", t->time_limit,
                  "Time limit of each optimiser, seconds; 0: none (default: odt, lloyd 20, perturb, exude 10; a "
                  "limit reached makes the mesh timing-dependent, and is warned about)")
      ->check(non_negative_number);
  cmd->add_option("--sliver-bound", t->sliver_bound,
                  "perturb and exude stop once every dihedral angle is at least this, degrees; 0: improve as far as "
                  "they can (default 0)")
      ->check(CLI::Range(0.0, 89.9));
  cmd->add_option("--seed", t->seed, "Seed of Mesh_3's random numbers (default 0): same seed, same mesh");
  cmd->add_option("--max-vertices", t->max_vertices, "Fail when the mesh would need more vertices (default 0: no limit)")
      ->check(CLI::Range(0LL, static_cast<long long>(std::numeric_limits<Index>::max())));  // as an Index, no wrap
  cmd->add_option("--max-cells", t->max_cells,
                  "Refuse, before meshing, a volume estimated at more tetrahedra than this (4.4 per h^3 of the "
                  "volume at --cell-size or --size h; default 2e7)")
      ->check(positive_number);
  cmd->add_flag("--force", t->force, "Mesh even when the estimate exceeds --max-cells");
  cmd->add_flag("--json", t->json, "Print one JSON document (docs/cli-tetrahedralize.md)");
  return [t, cmd]() -> int {
#if DEC_WITH_CGAL
    try {
      return run(*t, cmd);
    } catch (const FileError&) {
      throw;
    } catch (const InputError& e) {
      throw InputError(with_flag_names(e.what()));
    }
#else
    (void)cmd;
    throw std::runtime_error("dec was built without the CGAL component (DEC_WITH_CGAL=OFF)");
#endif
  };
}

}  // namespace dec::cli
