#pragma once
// Reading back what io::write_vtu wrote (ascii or raw appended binary with
// UInt64 block headers, the machine's byte order), for the tests of -o:
// every DataArray by name, as doubles, with the piece's point and cell
// counts. Only the layout write_vtu produces (docs/io-volume.md) is read.

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dec::test {

struct VtuFile {
  long long points = 0, cells = 0;
  std::map<std::string, std::vector<double>> point_data, cell_data, other;  // other: Points, connectivity, ...
};

/// OUT.k-forms.vtu next to OUT.vtu (io::vtu_form_path).
inline std::string vtu_form_path(const std::string& path, int k) {
  const std::string stem = path.size() > 4 && path.substr(path.size() - 4) == ".vtu" ? path.substr(0, path.size() - 4) : path;
  return stem + "." + std::to_string(k) + "-forms.vtu";
}

inline std::string vtu_attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

inline VtuFile read_vtu(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  VtuFile file;
  const std::size_t piece = text.find("<Piece ");
  if (piece == std::string::npos) throw std::runtime_error(path + ": no Piece");
  const std::string piece_tag = text.substr(piece, text.find('>', piece) - piece);
  file.points = std::stoll(vtu_attribute(piece_tag, "NumberOfPoints"));
  file.cells = std::stoll(vtu_attribute(piece_tag, "NumberOfCells"));
  const std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
  const std::size_t base = appended == std::string::npos ? 0 : text.find('_', appended) + 1;
  const std::size_t point_data = text.find("<PointData>"), point_end = text.find("</PointData>");
  const std::size_t cell_data = text.find("<CellData>"), cell_end = text.find("</CellData>");
  std::size_t at = 0;
  while ((at = text.find("<DataArray ", at)) != std::string::npos && (appended == std::string::npos || at < appended)) {
    const std::size_t close = text.find('>', at);
    const std::string tag = text.substr(at, close - at);
    const std::string name = vtu_attribute(tag, "Name"), type = vtu_attribute(tag, "type");
    std::vector<double> values;
    if (vtu_attribute(tag, "format") == "ascii") {
      std::istringstream numbers(text.substr(close + 1, text.find("</DataArray>", close) - close - 1));
      for (double v; numbers >> v;) values.push_back(v);
    } else {
      std::size_t offset = base + std::stoull(vtu_attribute(tag, "offset"));
      std::uint64_t bytes = 0;
      std::memcpy(&bytes, text.data() + offset, sizeof bytes);
      offset += sizeof bytes;
      const std::size_t size = type == "Float64" || type == "Int64" ? 8 : type == "Int32" ? 4 : 1;
      for (std::size_t i = 0; i < bytes / size; ++i) {
        const char* p = text.data() + offset + i * size;
        if (type == "Float64") {
          double v;
          std::memcpy(&v, p, 8);
          values.push_back(v);
        } else if (type == "Int64") {
          std::int64_t v;
          std::memcpy(&v, p, 8);
          values.push_back(static_cast<double>(v));
        } else if (type == "Int32") {
          std::int32_t v;
          std::memcpy(&v, p, 4);
          values.push_back(v);
        } else {
          values.push_back(static_cast<unsigned char>(*p));
        }
      }
    }
    auto& where = point_data != std::string::npos && at > point_data && at < point_end ? file.point_data
                  : cell_data != std::string::npos && at > cell_data && at < cell_end ? file.cell_data
                                                                                       : file.other;
    where[name] = std::move(values);
    at = close;
  }
  return file;
}

}  // namespace dec::test
