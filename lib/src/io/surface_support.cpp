/// @file io/surface_support.cpp
/// The pieces the surface readers and writers share (surface_support.hpp).

#include "surface_support.hpp"

#include "mapped_file.hpp"

#include "../count_text.hpp"

#include <dec/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dec::io::detail {

[[noreturn]] void fail_in(const std::string& name, const std::string& what) { throw FileError(name + ": " + what); }

[[noreturn]] void fail_at(const std::string& name, int line, const std::string& what) {
  throw FileError(name + ":" + std::to_string(line) + ": " + what);
}

std::string number_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string plural(long long n, const char* one, const char* many) {
  return dec::detail::with_commas(n) + " " + (n == 1 ? one : many);
}

std::string range_text(long long count, int base) {
  if (count == 0) return "out of range (the file has no vertices)";
  return "out of range " + std::to_string(base) + ".." + std::to_string(count - 1 + base);
}

std::string name_list(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < 10; ++i) text += (i ? ", " : "") + quote(names[i]);
  if (names.size() > 10) text += ", ...";
  return text;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && detail::is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && detail::is_space(text.back())) text.remove_suffix(1);
  return text;
}

void check_options(const std::string& name, const ReadOptions& options) {
  if (!std::isfinite(options.merge_tolerance) || options.merge_tolerance < 0) {
    fail_in(name, "ReadOptions::merge_tolerance " + number_text(options.merge_tolerance) + " must be finite and ≥ 0");
  }
  if (options.mesh_index < -1) {
    fail_in(name, "ReadOptions::mesh_index " + std::to_string(options.mesh_index) + " must be ≥ 0 (or −1 for all)");
  }
}

void require_single_mesh(const std::string& name, const char* format, const ReadOptions& options) {
  if (!options.mesh_name.empty()) {
    fail_in(name, "no mesh named " + quote(options.mesh_name) + ": " + format + " holds one unnamed mesh");
  }
  if (options.mesh_index > 0) {
    fail_in(name, "mesh index " + std::to_string(options.mesh_index) + " out of range: " + format +
                      " holds one mesh (index 0)");
  }
}

std::string describe(const FaceCheck& check, const std::vector<int>& corners, int base) {
  const std::size_t n = corners.size();
  switch (check.kind) {
    case FaceCheck::TooFew:
      return plural(static_cast<long long>(n), "corner", "corners") + " (a face needs at least 3)";
    case FaceCheck::Repeated:
      return "vertex " + std::to_string(static_cast<long long>(corners[check.first]) + base) + " is corner " +
             std::to_string(check.first + 1) + " and corner " + std::to_string(check.second + 1) +
             " (a repeated corner)";
    case FaceCheck::Polygon:
      return "a polygon of " + std::to_string(n) +
             " corners, and only triangles are read: --triangulate (ReadOptions::triangulate) splits polygons "
             "into triangles";
    case FaceCheck::Ok:
      break;
  }
  return {};
}

PositionMatrix positions_from(const std::vector<double>& coordinates, int dimension) {
  const Eigen::Index rows = static_cast<Eigen::Index>(coordinates.size() / static_cast<std::size_t>(dimension));
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(coordinates.data(), rows, dimension);
}

PositionMatrix positions_from_consuming(std::vector<double>& coordinates, int dimension) {
  const std::size_t columns = static_cast<std::size_t>(dimension);
  const std::size_t rows = coordinates.size() / columns;
  PositionMatrix positions(static_cast<Eigen::Index>(rows), dimension);
  const std::size_t page = page_bytes();
  const std::size_t chunk_rows = std::max<std::size_t>(1, (std::size_t{1} << 20) / (8 * columns));  // 1 MiB
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(coordinates.data());
  // What is not yet given back: whole pages of the data only (the last
  // partial page may hold another allocation).
  std::uintptr_t kept_end = (begin + coordinates.size() * sizeof(double)) & ~(page - 1);
  for (std::size_t end = rows; end > 0;) {
    const std::size_t start = end > chunk_rows ? end - chunk_rows : 0;
    for (std::size_t i = start; i < end; ++i) {
      for (std::size_t c = 0; c < columns; ++c) {
        positions(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = coordinates[i * columns + c];
      }
    }
    end = start;
    // The whole pages past row `end` are read no more: their memory goes
    // back now (the vector is freed below and never reads them).
    const std::uintptr_t from = (begin + end * columns * sizeof(double) + page - 1) & ~(page - 1);
    if (from < kept_end) {
      give_back(reinterpret_cast<void*>(from), kept_end - from);
      kept_end = from;
    }
  }
  coordinates = {};
  return positions;
}

IndexMatrix simplices_from(const std::vector<int>& rows, int columns) {
  return Eigen::Map<const IndexMatrix>(rows.data(), static_cast<Eigen::Index>(rows.size() / columns), columns);
}

std::string coordinate_problem(std::string_view token, Parsed parsed) {
  return real_problem("coordinate", token, parsed);
}

void check_mesh(const Mesh& mesh, const std::string& name, const char* format, bool lines_too, int min_ambient,
                int max_ambient) {
  const Index rows = static_cast<Index>(mesh.vertices.rows());
  const int ambient = static_cast<int>(mesh.vertices.cols());
  if (mesh.simplices.rows() == 0) fail_in(name, "no top simplices to write: the reader would refuse an empty mesh");
  if (ambient < min_ambient || ambient > max_ambient) {
    const std::string holds = min_ambient == max_ambient
                                  ? std::to_string(min_ambient) + "D"
                                  : std::to_string(min_ambient) + "D to " + std::to_string(max_ambient) + "D";
    fail_in(name, std::string(format) + " stores " + holds + " positions, not " + std::to_string(ambient) + "D");
  }
  const int n = mesh.dimension();
  if (n != 2 && !(lines_too && n == 1)) {
    fail_in(name, std::string(format) + " stores triangles" + (lines_too ? " or line segments" : "") + ", not " +
                      std::to_string(n) + "-simplices");
  }
  for (Index i = 0; i < rows; ++i) {
    if (!mesh.vertices.row(i).allFinite()) {
      fail_in(name, "vertex " + std::to_string(i + mesh.index_base) + " has a coordinate that is not finite");
    }
  }
  for (Index t = 0; t < mesh.simplices.rows(); ++t) {
    for (Index j = 0; j < mesh.simplices.cols(); ++j) {
      const int v = mesh.simplices(t, j);
      if (v < 0 || v >= rows) {
        fail_in(name, mesh.element_name + " " + std::to_string(t + mesh.index_base) + ": vertex " + std::to_string(v) +
                          " is not a row of the " + std::to_string(rows) + " vertices");
      }
    }
  }
}

Eigen::VectorXd values_on_rows(const Field& field, const Eigen::VectorXi& vertex_of_input, Index num_vertices,
                               const std::string& name) {
  if (field.values.size() != num_vertices) {
    fail_in(name, "field " + quote(field.name) + " of degree 0 has " + std::to_string(field.values.size()) +
                      " values; the complex has " + std::to_string(num_vertices) + " vertices");
  }
  Eigen::VectorXd rows(vertex_of_input.size());
  for (Eigen::Index r = 0; r < vertex_of_input.size(); ++r) {
    rows[r] = vertex_of_input[r] >= 0 ? field.values[vertex_of_input[r]] : std::numeric_limits<double>::quiet_NaN();
  }
  return rows;
}

void write_position(BufferedWriter& w, const Mesh& mesh, Index row) {
  for (Index c = 0; c < 3; ++c) {
    if (c) w.text(" ");
    w.number(c < mesh.vertices.cols() ? mesh.vertices(row, c) : 0.0);
  }
}

}  // namespace dec::io::detail
