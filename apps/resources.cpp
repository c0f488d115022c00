// The resource model (resources.hpp): measured bytes per top simplex, the
// machine's available memory, one-line refusals.

#include "resources.hpp"

#include "count_text.hpp"  // lib/src

#include <dec/error.hpp>
#include <dec/mesh.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace dec::cli::resources {
namespace {

// Measured on the development machine (2 cores, 23 GB) with
// /usr/bin/time -v: (peak resident set − 17.8 MB, the resident set of
// `dec generate cube --n 1`) / top simplices of the largest mesh.
//
// write_mesh: `dec generate cube --n 60` 102 MB, `--n 80` 215 MB
//   (1.30e6 and 3.07e6 tetrahedra): 67 and 66 B; `generate icosphere
//   --level 7` 42 MB for 3.3e5 triangles: 75 B.
// complex: `dec info` on those cubes: --n 40, 60, 80: 172, 533, 1235 MB
//   (3.8e5 … 3.1e6 tetrahedra): 411, 407, 406 B; the icosphere of level 7:
//   100 MB, 256 B per triangle.
// solve: `dec harmonic poisson --refine 0` --n 32, 40, 56: 223, 215,
//   561 MB (2.0e5, 3.8e5, 1.1e6 tetrahedra): 1068, 528, 528 B (the
//   automatic solver changes with size: the larger is kept); `harmonic
//   spectrum --n 6 --refine 0`: 162 MB for 8.2e4 triangles, 1801 B.
// eigensolve: `dec maxwell cavity --refine 0` --n 16, 24, 32: 84, 347,
//   950 MB (2.5e4, 8.3e4, 2.0e5 tetrahedra): 2761, 4069, 4854 B; it grows
//   with the size (the factorisations' fill), so 5000 B is a floor beyond.
// time_steps: `dec maxwell pulse --n 16 --refine 0`: 82 MB for 2.5e4
//   tetrahedra, 2670 B.
// transport: `dec transport --domain cube --refine 0` --n 16, 24: 34,
//   73 MB (2.5e4, 8.3e4 tetrahedra): 671, 683 B; `--domain sphere --n 6`:
//   57 MB for 8.2e4 triangles, 495 B.
// Meshes of edges are counted as triangles (an over-estimate).
struct PerSimplex {
  double triangle, tetrahedron;
};
PerSimplex measured(Work work) {
  switch (work) {
    case Work::write_mesh: return {80, 70};
    case Work::complex: return {260, 420};
    case Work::solve: return {1800, 1100};
    case Work::eigensolve: return {1800, 5000};
    case Work::time_steps: return {1800, 2700};
    case Work::transport: return {500, 700};
  }
  return {1800, 5000};
}


// The first number of `line` after its name, e.g. "MemAvailable:  22 kB".
double number_in(const std::string& text) {
  std::istringstream in(text);
  double value = -1;
  in >> value;
  return in ? value : -1;
}

double cgroup_room() {
  std::ifstream max_file("/sys/fs/cgroup/memory.max"), current_file("/sys/fs/cgroup/memory.current");
  std::string max_text, current_text;
  if (!(max_file >> max_text) || max_text == "max" || !(current_file >> current_text)) return -1;
  const double limit = number_in(max_text), used = number_in(current_text);
  return limit > 0 && used >= 0 ? std::max(0.0, limit - used) : -1;
}

}  // namespace

Size refined(Size first, int levels) {
  return {std::ldexp(first.top_simplices, first.dimension * std::max(levels, 0)), first.dimension};
}

double bytes_per_top_simplex(Work work, int dimension) {
  const PerSimplex m = measured(work);
  return dimension >= 3 ? m.tetrahedron : m.triangle;
}

double estimate_bytes(Size size, Work work) { return size.top_simplices * bytes_per_top_simplex(work, size.dimension); }

double available_bytes() {
  if (const char* given = std::getenv("DEC_MEMORY_AVAILABLE")) {
    const double bytes = number_in(given);
    if (!(bytes >= 0) || !std::isfinite(bytes))
      throw InputError(std::string("DEC_MEMORY_AVAILABLE=") + given + ": expected a number of bytes, e.g. 4e9");
    return bytes;
  }
  double bytes = -1;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemAvailable:", 0) == 0) bytes = number_in(line.substr(13)) * 1024;  // in kB
  if (bytes < 0) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) bytes = static_cast<double>(pages) * page;
  }
  const double room = cgroup_room();
  if (room >= 0 && (bytes < 0 || room < bytes)) bytes = room;
  return bytes;  // −1: unknown, nothing is refused
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  while (bytes >= 1000 && unit < 6) bytes /= 1000, ++unit;
  char text[64];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
  return text;
}

std::string format_count(double count) {
  char text[64];
  if (!std::isfinite(count)) return "more than 1e308";  // h³ underflowed: no count to print
  if (count < 1e6) return dec::detail::with_commas(static_cast<long long>(count));
  const int exponent = static_cast<int>(std::floor(std::log10(count)));
  int exponent_shown = exponent;
  double mantissa = count / std::pow(10.0, exponent);
  if (mantissa >= 9.95) mantissa /= 10, ++exponent_shown;  // 9.97e9 prints as 1.0e10
  std::snprintf(text, sizeof text, "%.1fe%d", mantissa, exponent_shown);
  return text;
}

void check_memory(const std::string& what, double bytes, Size largest, bool force) {
  if (force) return;
  const double available = available_bytes();
  if (available < 0 || bytes <= available) return;
  throw InputError(what + ": about " + format_bytes(bytes) + " for " + format_count(largest.top_simplices) + " " +
                   top_simplex_name(largest.dimension) + ", the machine has " + format_bytes(available) +
                   " available (pass --force to try anyway)");
}

void check_memory(const std::string& what, Size largest, Work work, bool force) {
  check_memory(what, estimate_bytes(largest, work), largest, force);
}

}  // namespace dec::cli::resources
