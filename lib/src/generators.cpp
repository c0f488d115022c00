#include <dec/error.hpp>
#include <dec/generators.hpp>

#include "count_text.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <vector>

namespace dec {
namespace {

using Corner = std::array<int, 3>;  // (x, y, z) offsets in {0, 1}
using Tet = std::array<Corner, 4>;

// Corrected Example 42 (shared/papers/README.md): the printed first
// tetrahedron [v000, v001, v010, v101] does not tile the cube.
const std::array<Tet, 6> example42_tets = {{
    {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}}},
    {{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {1, 0, 1}}},
    {{{0, 0, 1}, {0, 1, 0}, {0, 1, 1}, {1, 0, 1}}},
    {{{0, 1, 0}, {1, 0, 0}, {1, 0, 1}, {1, 1, 0}}},
    {{{0, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}}},
    {{{0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {1, 1, 1}}},
}};

// Kuhn simplex of a permutation π of the axes {0..d−1}: the path
// 0 → e_π0 → e_π0 + e_π1 → … → (1, …, 1).
std::vector<std::vector<int>> kuhn_path(const std::vector<int>& perm) {
  const int d = static_cast<int>(perm.size());
  std::vector<std::vector<int>> path(d + 1, std::vector<int>(d, 0));
  for (int i = 0; i < d; ++i) {
    path[i + 1] = path[i];
    path[i + 1][perm[i]] = 1;
  }
  return path;
}

// The simplices of one cube in dimension d as corner offset lists, each
// positively oriented.
std::vector<std::vector<std::vector<int>>> kuhn_cube(int d) {
  std::vector<int> perm(d);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<std::vector<std::vector<int>>> out;
  do {
    auto path = kuhn_path(perm);
    // The edge vectors reduce to the rows e_π(i): det = sign(π).
    int inversions = 0;
    for (int i = 0; i < d; ++i)
      for (int j = i + 1; j < d; ++j) inversions += perm[i] > perm[j];
    if (inversions % 2) std::swap(path[d - 1], path[d]);
    out.push_back(path);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

std::vector<std::vector<std::vector<int>>> cube_tets(CubeSplit split) {
  if (split == CubeSplit::kuhn) return kuhn_cube(3);
  std::vector<std::vector<std::vector<int>>> out;
  for (const Tet& t : example42_tets) {
    std::vector<std::vector<int>> s;
    for (const Corner& c : t) s.push_back({c[0], c[1], c[2]});
    Eigen::Matrix3d e;
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 3; ++a) e(i, a) = s[i + 1][a] - s[0][a];
    if (e.determinant() < 0) std::swap(s[2], s[3]);
    out.push_back(s);
  }
  return out;
}

// Products of counts in 64 bits, saturating: a size beyond 64 bits is
// still refused by check_index_range, never wrapped into a small one.
constexpr long long saturated = std::numeric_limits<long long>::max();
long long times(long long a, long long b) {
  long long p = 0;
  return __builtin_mul_overflow(a, b, &p) ? saturated : p;
}
long long cube_of(long long a) { return times(times(a, a), a); }

void check_shell(int n, int wall, const char* what) {
  if (wall < 1 || n - 2 * wall < 1) {
    std::ostringstream msg;
    msg << what << ": needs wall ≥ 1 and n − 2·wall ≥ 1 (got n = " << n << ", wall = " << wall << ")";
    throw InputError(msg.str());
  }
}

}  // namespace

const char* to_string(CubeSplit split) { return split == CubeSplit::kuhn ? "kuhn" : "ex42"; }

CubeSplit parse_cube_split(const std::string& name) {
  if (name == "ex42" || name == "example42") return CubeSplit::example42;
  if (name == "kuhn" || name == "freudenthal") return CubeSplit::kuhn;
  throw InputError("unknown cube split '" + name + "' (expected ex42 or kuhn)");
}

MeshSize box_size(int n) {
  if (n < 1) throw InputError("box: needs n ≥ 1 cubes per side (got " + std::to_string(n) + ")");
  return {cube_of(n + 1LL), times(6, cube_of(n)), 3};
}

// The cubes wall ≤ i, j < n − wall (times n layers) are not kept, nor the
// grid points strictly inside that tunnel.
MeshSize solid_torus_size(int n, int wall) {
  check_shell(n, wall, "solid_torus");
  const long long hole = n - 2LL * wall;
  return {cube_of(n + 1LL) - times(times(hole - 1, hole - 1), n + 1LL), times(6, cube_of(n) - times(hole * hole, n)), 3};
}

MeshSize hollow_cube_size(int n, int wall) {
  check_shell(n, wall, "hollow_cube");
  const long long hole = n - 2LL * wall;
  return {cube_of(n + 1LL) - cube_of(hole - 1), times(6, cube_of(n) - cube_of(hole)), 3};
}

MeshSize kuhn_grid_size(int d, int n) {
  if (d < 1 || d > 8) throw InputError("kuhn_grid: dimension must be in 1..8");
  if (n < 1) throw InputError("kuhn_grid: needs at least one cube per side");
  long long points = 1, cubes = 1, factorial = 1;
  for (int a = 0; a < d; ++a) points = times(points, n + 1LL), cubes = times(cubes, n), factorial *= a + 1;
  return {points, times(cubes, factorial), d};
}

namespace {

// cube_grid, its refusals naming the generator the caller called.
Mesh grid_of_cubes(std::array<int, 3> cells, const std::function<bool(int, int, int)>& keep, CubeSplit split,
                   std::array<double, 3> lower, std::array<double, 3> upper, const std::string& generator,
                   const std::string& parameter) {
  for (int c : cells)
    if (c < 1) throw InputError(generator + ": every cell count must be at least 1");
  const int nx = cells[0], ny = cells[1], nz = cells[2];
  const auto tets = cube_tets(split);
  // One bit per cube (keep is called once), then the points plane by plane
  // (x index i): a point's id depends only on the cubes of the two layers
  // beside its plane, so two planes of ids are all that is held, never a
  // dense id over the whole grid (for a thin shell that was O(n³) ints
  // beside an O(n²) mesh: 868 MB for hollow_cube(600, 1)'s 310 MB).
  // Points are numbered in (i, j, k) order and cubes are read in that
  // order, as before.
  const std::size_t layer_cubes = static_cast<std::size_t>(ny) * nz;
  std::vector<std::uint64_t> kept_bits((static_cast<std::size_t>(nx) * layer_cubes + 63) / 64, 0);
  auto cube = [&](int i, int j, int k) { return (static_cast<std::size_t>(i) * ny + j) * nz + k; };
  auto is_kept = [&](int i, int j, int k) { return (kept_bits[cube(i, j, k) / 64] >> (cube(i, j, k) % 64)) & 1U; };
  // Counted before anything is allocated: 6 tetrahedra per kept cube must
  // be numbered by Index (from n = 711 a box's 6n³ is beyond an int).
  long long kept_count = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        if (keep(i, j, k)) {
          kept_bits[cube(i, j, k) / 64] |= std::uint64_t{1} << (cube(i, j, k) % 64);
          ++kept_count;
        }
  if (kept_count == 0) throw InputError(generator + ": no cube is kept");
  check_index_range({0, times(kept_count, static_cast<long long>(tets.size())), 3}, generator, parameter);

  // Plane i's points used by a kept cube of layer i − 1 or i: 0 in `plane`,
  // else −1.
  const std::size_t plane_points = static_cast<std::size_t>(ny + 1) * (nz + 1);
  auto at = [&](int j, int k) { return static_cast<std::size_t>(j) * (nz + 1) + k; };
  auto mark_plane = [&](int i, std::vector<int>& plane) {
    std::fill(plane.begin(), plane.end(), -1);
    for (int layer = i - 1; layer <= i; ++layer) {
      if (layer < 0 || layer >= nx) continue;
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k)
          if (is_kept(layer, j, k))
            for (int c = 0; c < 4; ++c) plane[at(j + (c >> 1), k + (c & 1))] = 0;
    }
  };
  std::vector<int> lower_plane(plane_points), upper_plane(plane_points);
  long long used = 0;
  for (int i = 0; i <= nx; ++i) {
    mark_plane(i, lower_plane);
    for (int v : lower_plane) used += v == 0;
  }
  check_index_range({used, 0, 3}, generator, parameter);

  Mesh mesh;
  mesh.vertices.resize(static_cast<Index>(used), 3);
  mesh.simplices.resize(static_cast<Index>(kept_count * static_cast<long long>(tets.size())), 4);
  int next = 0;
  auto number_plane = [&](int i, std::vector<int>& plane) {
    mark_plane(i, plane);
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k) {
        int& v = plane[at(j, k)];
        if (v < 0) continue;
        v = next++;
        const int g[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          mesh.vertices(v, a) = g[a] == cells[a] ? upper[a] : lower[a] + (upper[a] - lower[a]) * g[a] / cells[a];
      }
  };
  number_plane(0, lower_plane);
  Index row = 0;
  for (int i = 0; i < nx; ++i) {
    number_plane(i + 1, upper_plane);
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!is_kept(i, j, k)) continue;
        for (const auto& t : tets) {
          for (int v = 0; v < 4; ++v) {
            const std::vector<int>& plane = t[v][0] == 0 ? lower_plane : upper_plane;
            mesh.simplices(row, v) = plane[at(j + t[v][1], k + t[v][2])];
          }
          ++row;
        }
      }
    std::swap(lower_plane, upper_plane);
  }
  std::ostringstream src;
  src << "cube_grid(" << nx << "x" << ny << "x" << nz << ", " << to_string(split) << ")";
  mesh.source = src.str();
  return mesh;
}

}  // namespace

Mesh cube_grid(std::array<int, 3> cells, const std::function<bool(int, int, int)>& keep, CubeSplit split,
               std::array<double, 3> lower, std::array<double, 3> upper) {
  std::ostringstream parameter;
  parameter << "cells = " << cells[0] << "x" << cells[1] << "x" << cells[2];
  return grid_of_cubes(cells, keep, split, lower, upper, "cube_grid", parameter.str());
}

Mesh box(int n, CubeSplit split) {
  // The box's counts are known: refused without visiting n³ cubes.
  check_index_range(box_size(n), "box", "n = " + std::to_string(n));
  Mesh m = grid_of_cubes({n, n, n}, [](int, int, int) { return true; }, split, {0, 0, 0}, {1, 1, 1}, "box",
                         "n = " + std::to_string(n));
  m.source = "box(n=" + std::to_string(n) + ", " + to_string(split) + ")";
  return m;
}

Mesh solid_torus(int n, int wall, CubeSplit split) {
  const std::string parameter = "n = " + std::to_string(n) + ", wall = " + std::to_string(wall);
  check_index_range(solid_torus_size(n, wall), "solid_torus", parameter);
  auto inner = [=](int i) { return i >= wall && i < n - wall; };
  Mesh m = grid_of_cubes({n, n, n}, [&](int i, int j, int) { return !(inner(i) && inner(j)); }, split, {0, 0, 0},
                         {1, 1, 1}, "solid_torus", parameter);
  m.source = "solid_torus(n=" + std::to_string(n) + ", wall=" + std::to_string(wall) + ", " + to_string(split) + ")";
  return m;
}

Mesh hollow_cube(int n, int wall, CubeSplit split) {
  const std::string parameter = "n = " + std::to_string(n) + ", wall = " + std::to_string(wall);
  check_index_range(hollow_cube_size(n, wall), "hollow_cube", parameter);
  auto inner = [=](int i) { return i >= wall && i < n - wall; };
  Mesh m = grid_of_cubes({n, n, n}, [&](int i, int j, int k) { return !(inner(i) && inner(j) && inner(k)); }, split,
                         {0, 0, 0}, {1, 1, 1}, "hollow_cube", parameter);
  m.source = "hollow_cube(n=" + std::to_string(n) + ", wall=" + std::to_string(wall) + ", " + to_string(split) + ")";
  return m;
}

Mesh kuhn_grid(int d, int n) {
  const MeshSize size = kuhn_grid_size(d, n);
  check_index_range(size, "kuhn_grid", "d = " + std::to_string(d) + ", n = " + std::to_string(n));
  const auto simplices = kuhn_cube(d);
  const long long points = size.vertices, cubes = size.top_simplices / static_cast<long long>(simplices.size());
  Mesh mesh;
  mesh.vertices.resize(static_cast<Index>(points), d);
  std::vector<int> g(d, 0);
  for (long long p = 0; p < points; ++p) {
    long long r = p;
    for (int a = d - 1; a >= 0; --a) g[a] = static_cast<int>(r % (n + 1)), r /= n + 1;
    for (int a = 0; a < d; ++a) mesh.vertices(static_cast<Index>(p), a) = g[a] == n ? 1.0 : double(g[a]) / n;
  }
  mesh.simplices.resize(static_cast<Index>(cubes * static_cast<long long>(simplices.size())), d + 1);
  Index row = 0;
  for (long long c = 0; c < cubes; ++c) {
    long long r = c;
    for (int a = d - 1; a >= 0; --a) g[a] = static_cast<int>(r % n), r /= n;
    for (const auto& s : simplices) {
      for (int v = 0; v <= d; ++v) {
        long long p = 0;
        for (int a = 0; a < d; ++a) p = p * (n + 1) + g[a] + s[v][a];
        mesh.simplices(row, v) = static_cast<int>(p);
      }
      ++row;
    }
  }
  mesh.source = "kuhn_grid(d=" + std::to_string(d) + ", n=" + std::to_string(n) + ")";
  return mesh;
}

}  // namespace dec
