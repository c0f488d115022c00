// The default sizing field of tetrahedralize (size_field.hpp): local
// thickness by ray casting (CGAL AABB_tree), nearest samples by a Kd-tree
// (CGAL Spatial_searching). No Mesh_3 here, so this compiles in seconds
// next to tetrahedralize.cpp.

#include <dec/cgal/size_field.hpp>
#include <dec/error.hpp>

#include "numbering.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dec::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>>>;

using PointMap = CGAL::Pointer_property_map<Point>::const_type;
using SearchTraits = CGAL::Search_traits_adapter<std::size_t, PointMap, CGAL::Search_traits_3<Kernel>>;
using NeighbourSearch = CGAL::Orthogonal_k_neighbor_search<SearchTraits>;
using KdTree = NeighbourSearch::Tree;

constexpr double infinity = std::numeric_limits<double>::infinity();
// Samples a query looks at, and neighbours of a sample in the Lipschitz
// graph: 8 (with itself, 9) is a ring of neighbours on a surface sample.
constexpr unsigned nearest_samples = 8;
// The cone of rays on each side (the shape diameter function's cone).
constexpr double cone_degrees = 20;
// Caps the samples added on edges and faces (the spacing grows instead).
constexpr std::size_t max_samples = 200000;
// The vertex-count estimate's constants: Mesh_3's uniform meshes at size h
// have about one boundary vertex per 1.2 h² of surface and one interior
// vertex per 2 h³ of volume (unit ball at h = 0.2: 260 and 249; unit cube
// at h = 0.173: 174 and 93).
constexpr double area_per_vertex = 1.2, volume_per_vertex = 2.0;

Eigen::Vector3d eigen(const Point& p) { return {p.x(), p.y(), p.z()}; }
Point point(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// The median of five, with +inf for rays that left the shape.
double median(std::array<double, 5> values) {
  std::nth_element(values.begin(), values.begin() + 2, values.end());
  return values[2];
}

}  // namespace

struct SizeField::Impl {
  Eigen::MatrixX3d samples;
  Eigen::VectorXd lfs, sample_size;
  std::vector<double> lipschitz;  // s_j, graded, before the clamp
  double min_size = 0, max_size = 0, grading = 0, estimated_vertices = 0;
  std::vector<Point> points;      // the samples for the Kd-tree (kept: the tree refers to them)
  std::optional<KdTree> tree;

  std::vector<std::pair<std::size_t, double>> nearest(const Point& x, unsigned k) const {
    const NeighbourSearch search(*tree, x, k, 0, true,
                                 NeighbourSearch::Distance(CGAL::make_property_map(points)));
    std::vector<std::pair<std::size_t, double>> found;
    for (const auto& [index, squared] : search) found.emplace_back(index, std::sqrt(squared));
    return found;
  }
};

SizeField::SizeField(const Mesh& surface, const SizeFieldOptions& options) : impl_(std::make_unique<Impl>()) {
  const std::string where = detail::prefix(surface) + "size field: ";
  if (surface.simplices.rows() == 0 || surface.simplices.cols() != 3 || surface.vertices.cols() != 3)
    throw InputError(where + "a surface of triangles in R^3 is needed");
  for (const auto& [value, name] : {std::pair{options.lfs_factor, "lfs_factor"}, {options.grading, "grading"},
                                    {options.max_size, "max_size"}, {options.min_size, "min_size"}})
    if (!(std::isfinite(value) && value >= 0)) throw InputError(where + name + " " + number(value) + " is not ≥ 0");
  if (!(options.lfs_factor > 0)) throw InputError(where + "lfs_factor must be > 0");
  if (options.vertex_budget <= 0 && options.min_size == 0)
    throw InputError(where + "vertex_budget must be > 0 (or give min_size)");
  Impl& f = *impl_;
  const Index num_faces = surface.simplices.rows();
  auto corner = [&](Index face, int c) -> Eigen::Vector3d {
    return surface.vertices.row(surface.simplices(face, c)).transpose();
  };

  // Faces: unit normals, areas; vertices: area-weighted normals.
  std::vector<Eigen::Vector3d> face_normal(static_cast<std::size_t>(num_faces));
  std::vector<double> face_area(face_normal.size());
  std::vector<Eigen::Vector3d> vertex_normal(static_cast<std::size_t>(surface.vertices.rows()),
                                             Eigen::Vector3d::Zero());
  std::vector<std::vector<int>> vertex_faces(vertex_normal.size());
  double volume = 0;
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(infinity), upper = -lower;
  for (Index t = 0; t < num_faces; ++t) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    face_area[static_cast<std::size_t>(t)] = cross.norm() / 2;
    face_normal[static_cast<std::size_t>(t)] = cross.normalized();
    volume += a.dot(b.cross(c)) / 6;
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(surface.simplices(t, k));
      vertex_normal[v] += cross;
      vertex_faces[v].push_back(static_cast<int>(t));
      lower = lower.cwiseMin(corner(t, k));
      upper = upper.cwiseMax(corner(t, k));
    }
  }
  volume = std::abs(volume);
  f.max_size = options.max_size > 0 ? options.max_size : (upper - lower).norm() / 10;
  if (!(f.max_size > 0)) throw InputError(where + "the surface's bounding box is a point");
  f.grading = options.grading;

  // Edges, each once, with their two faces.
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (Index t = 0; t < num_faces; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = surface.simplices(t, k), w = surface.simplices(t, (k + 1) % 3);
      edge_faces[{std::min(u, w), std::max(u, w)}].push_back(static_cast<int>(t));
    }

  // The spacing: max_size / 4, wider if that would make too many samples.
  auto segments = [](double length, double spacing) { return std::max(1.0, std::ceil(length / spacing)); };
  auto face_segments = [&](Index t, double spacing) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    return segments(std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}), spacing);
  };
  double spacing = f.max_size / 4;
  for (;;) {
    double count = 0;
    for (const auto& [edge, faces] : edge_faces)
      count += segments((surface.vertices.row(edge.first) - surface.vertices.row(edge.second)).norm(), spacing) - 1;
    for (Index t = 0; t < num_faces; ++t) {
      const double n = face_segments(t, spacing);
      count += (n - 1) * (n - 2) / 2;
    }
    if (count <= static_cast<double>(max_samples)) break;
    spacing *= 1.25;
  }

  // Samples: position, unit normal, the faces a ray from it must skip,
  // and the surface area it stands for.
  std::vector<Eigen::Vector3d> position, normal;
  std::vector<std::vector<int>> skip;
  std::vector<double> area;
  std::vector<std::size_t> vertex_sample(vertex_normal.size(), 0);
  for (std::size_t v = 0; v < vertex_normal.size(); ++v) {
    if (vertex_faces[v].empty()) continue;
    const double length = vertex_normal[v].norm();
    position.push_back(surface.vertices.row(static_cast<Index>(v)).transpose());
    normal.push_back(length > 0 ? Eigen::Vector3d(vertex_normal[v] / length)
                                : face_normal[static_cast<std::size_t>(vertex_faces[v].front())]);
    skip.push_back(vertex_faces[v]);
    area.push_back(0);
    vertex_sample[v] = position.size() - 1;
  }
  for (const auto& [edge, faces] : edge_faces) {
    const Eigen::Vector3d a = surface.vertices.row(edge.first).transpose(),
                          b = surface.vertices.row(edge.second).transpose();
    const double n = segments((b - a).norm(), spacing);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const int t : faces) mean += face_normal[static_cast<std::size_t>(t)];
    for (double m = 1; m < n; ++m) {
      position.push_back(a + (b - a) * (m / n));
      normal.push_back(mean.norm() > 0 ? Eigen::Vector3d(mean.normalized()) : face_normal[faces.front()]);
      skip.push_back(faces);
      area.push_back(0);
    }
  }
  for (Index t = 0; t < num_faces; ++t) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    const int n = static_cast<int>(face_segments(t, spacing));
    const double share = face_area[static_cast<std::size_t>(t)] / ((n - 1) * (n - 2) / 2 + 1);
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j) {
        position.push_back((i * a + j * b + (n - i - j) * c) / n);
        normal.push_back(face_normal[static_cast<std::size_t>(t)]);
        skip.push_back({static_cast<int>(t)});
        area.push_back(share);
      }
    // What the face points do not stand for goes to the corners.
    for (int k = 0; k < 3; ++k)
      area[vertex_sample[static_cast<std::size_t>(surface.simplices(t, k))]] += share / 3;
  }
  const std::size_t num_samples = position.size();

  // Local thickness on both sides, by the first hits of five rays each.
  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(num_faces));
  for (Index t = 0; t < num_faces; ++t) triangles.emplace_back(point(corner(t, 0)), point(corner(t, 1)), point(corner(t, 2)));
  const AabbTree aabb(triangles.cbegin(), triangles.cend());
  const double tilt = cone_degrees * 3.14159265358979323846 / 180;
  f.samples.resize(static_cast<Index>(num_samples), 3);
  f.lfs.resize(static_cast<Index>(num_samples));
  std::vector<double> raw_lfs(num_samples);
  for (std::size_t s = 0; s < num_samples; ++s) {
    const Eigen::Vector3d& x = position[s];
    const Eigen::Vector3d& n = normal[s];
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(axis)).normalized(), t2 = n.cross(t1);
    const std::vector<int>& own = skip[s];
    auto skipped = [&](TriangleIterator id) {
      return std::find(own.begin(), own.end(), static_cast<int>(id - triangles.cbegin())) != own.end();
    };
    double side_thickness[2];
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d axis_direction = side == 0 ? Eigen::Vector3d(-n) : n;
      const Eigen::Vector3d directions[5] = {
          axis_direction, std::cos(tilt) * axis_direction + std::sin(tilt) * t1,
          std::cos(tilt) * axis_direction - std::sin(tilt) * t1, std::cos(tilt) * axis_direction + std::sin(tilt) * t2,
          std::cos(tilt) * axis_direction - std::sin(tilt) * t2};
      std::array<double, 5> hit_distance;
      for (int r = 0; r < 5; ++r) {
        const Kernel::Ray_3 ray(point(x), Kernel::Direction_3(directions[r].x(), directions[r].y(), directions[r].z()));
        const auto hit = aabb.first_intersection(ray, skipped);
        hit_distance[static_cast<std::size_t>(r)] = infinity;
        if (!hit) continue;
        if (const Point* p = boost::get<Point>(&hit->first)) {
          hit_distance[static_cast<std::size_t>(r)] = (eigen(*p) - x).norm();
        } else if (const auto* segment = boost::get<Kernel::Segment_3>(&hit->first)) {
          hit_distance[static_cast<std::size_t>(r)] =
              std::min((eigen(segment->source()) - x).norm(), (eigen(segment->target()) - x).norm());
        }
      }
      side_thickness[side] = median(hit_distance);
    }
    f.samples.row(static_cast<Index>(s)) = x.transpose();
    raw_lfs[s] = std::min(side_thickness[0], side_thickness[1]) / 2;
  }

  // The Kd-tree, and s_j graded over each sample's nearest neighbours
  // (Dijkstra from every sample at once: s_j = min_i s_i + grading·|x_i − x_j|).
  f.points.reserve(num_samples);
  for (const Eigen::Vector3d& x : position) f.points.push_back(point(x));
  f.tree.emplace(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(num_samples),
                 KdTree::Splitter(), SearchTraits(CGAL::make_property_map(std::as_const(f.points))));
  f.tree->build();
  // Noise: lfs(x_j) is the median of the raw estimates at x_j and its 8
  // nearest samples (one folded triangle of a scan, whose rays hit its
  // neighbours at 1e-5, is outvoted), and at least the distance to the
  // nearest other sample (below the sampling's spacing no feature is
  // resolved: Amenta & Bern's epsilon-sampling).
  std::vector<std::vector<std::pair<std::size_t, double>>> neighbours(num_samples);
  for (std::size_t s = 0; s < num_samples; ++s) {
    std::vector<double> around;
    double spacing_here = infinity;
    for (const auto& [j, distance] : f.nearest(f.points[s], nearest_samples + 1)) {
      around.push_back(raw_lfs[j]);
      if (j == s) continue;
      spacing_here = std::min(spacing_here, distance);
      neighbours[s].emplace_back(j, distance);
      neighbours[j].emplace_back(s, distance);
    }
    std::nth_element(around.begin(), around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2), around.end());
    f.lfs[static_cast<Index>(s)] = std::max(around[around.size() / 2], spacing_here == infinity ? 0 : spacing_here);
  }
  f.lipschitz.resize(num_samples);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (std::size_t s = 0; s < num_samples; ++s) {
    f.lipschitz[s] = std::min(options.lfs_factor * f.lfs[static_cast<Index>(s)], f.max_size);
    queue.emplace(f.lipschitz[s], s);
  }
  while (!queue.empty()) {
    const auto [value, s] = queue.top();
    queue.pop();
    if (value > f.lipschitz[s]) continue;
    for (const auto& [j, distance] : neighbours[s])
      if (value + f.grading * distance < f.lipschitz[j]) {
        f.lipschitz[j] = value + f.grading * distance;
        queue.emplace(f.lipschitz[j], j);
      }
  }

  // h_min: the smallest at which the vertex estimate fits the budget.
  double total_area = 0;
  for (const double a : area) total_area += a;
  auto estimate = [&](double h_min) {
    double boundary = 0, inverse_cube = 0;
    for (std::size_t s = 0; s < num_samples; ++s) {
      const double size = std::clamp(f.lipschitz[s], h_min, f.max_size);
      boundary += area[s] / (area_per_vertex * size * size);
      inverse_cube += area[s] / (size * size * size);
    }
    return boundary + volume * inverse_cube / (volume_per_vertex * std::max(total_area, 1e-300));
  };
  const auto budget = static_cast<double>(options.vertex_budget);
  if (options.min_size > 0) {
    f.min_size = std::min(options.min_size, f.max_size);
  } else if (estimate(f.max_size / 1000) <= budget) {
    f.min_size = f.max_size / 1000;
  } else if (estimate(f.max_size) > budget) {
    f.min_size = f.max_size;
  } else {
    double lo = f.max_size / 1000, hi = f.max_size;
    for (int i = 0; i < 60; ++i) {
      const double mid = (lo + hi) / 2;
      (estimate(mid) > budget ? lo : hi) = mid;
    }
    f.min_size = hi;
  }
  f.estimated_vertices = estimate(f.min_size);
  f.sample_size.resize(static_cast<Index>(num_samples));
  for (std::size_t s = 0; s < num_samples; ++s)
    f.sample_size[static_cast<Index>(s)] = std::clamp(f.lipschitz[s], f.min_size, f.max_size);
}

SizeField::~SizeField() = default;
SizeField::SizeField(SizeField&&) noexcept = default;
SizeField& SizeField::operator=(SizeField&&) noexcept = default;

double SizeField::operator()(const Eigen::Vector3d& x) const {
  const Impl& f = *impl_;
  double size = infinity;
  for (const auto& [j, distance] : f.nearest(point(x), nearest_samples))
    size = std::min(size, f.lipschitz[j] + f.grading * distance);
  return std::clamp(size, f.min_size, f.max_size);
}

const Eigen::MatrixX3d& SizeField::samples() const { return impl_->samples; }
const Eigen::VectorXd& SizeField::local_feature_size() const { return impl_->lfs; }
const Eigen::VectorXd& SizeField::sample_size() const { return impl_->sample_size; }
double SizeField::min_size() const { return impl_->min_size; }
double SizeField::max_size() const { return impl_->max_size; }
double SizeField::estimated_vertices() const { return impl_->estimated_vertices; }

}  // namespace dec::cgal
