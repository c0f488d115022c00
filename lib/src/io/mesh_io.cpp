/// @file io/mesh_io.cpp
/// The format registry behind read_mesh / write_mesh. Optional components
/// register their formats at start-up, possibly from several threads, so
/// every access holds the registry's mutex; readers and writers are called
/// outside it, since reading a large mesh must not block other lookups.

#include <dec/error.hpp>
#include <dec/io/medit.hpp>
#include <dec/io/mesh_io.hpp>

#include "io_support.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>

namespace dec::io {
namespace {

struct Format {
  std::vector<std::string> extensions;
  Reader reader;
  Writer writer;
};

struct Registry {
  Registry() {
    formats["medit"] = {{"mesh"},
                        [](const std::string& path, const ReadOptions&) { return read_medit(path); },
                        [](const std::string& path, const Mesh& mesh, const WriteOptions& options) {
                          detail::require_no_fields(path, "Medit", options);
                          write_medit(path, mesh);
                        }};
    for (auto list : {detail::surface_formats(), detail::volume_formats()}) {
      for (auto& entry : list) {
        formats[entry.name] = {std::move(entry.extensions), std::move(entry.reader), std::move(entry.writer)};
      }
    }
  }
  std::mutex mutex;
  std::map<std::string, Format> formats;  // by name; sorted, so listings are stable
};

Registry& registry() {
  static Registry instance;
  return instance;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
  return text;
}

enum class Use { Read, Write };

// Caller holds the mutex.
std::string list_formats(const Registry& r, Use use) {
  std::string names;
  for (const auto& [name, format] : r.formats) {
    if (use == Use::Read ? !format.reader : !format.writer) continue;
    names += (names.empty() ? "" : ", ") + name;
  }
  return std::string(use == Use::Read ? "readable: " : "writable: ") + (names.empty() ? "none" : names);
}

std::vector<std::string> formats_for(Use use) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, format] : r.formats) {
    if (use == Use::Read ? format.reader != nullptr : format.writer != nullptr) names.push_back(name);
  }
  return names;
}

// Caller holds the mutex.
std::string format_from_extension(const Registry& r, const std::string& path, Use use) {
  const std::string extension = lower(std::filesystem::path(path).extension().string());
  if (extension.size() <= 1) {
    throw FileError(path + ": no file extension to tell the mesh format (" + list_formats(r, use) + ")");
  }
  for (const auto& [name, format] : r.formats) {
    const auto& extensions = format.extensions;
    if (std::find(extensions.begin(), extensions.end(), extension.substr(1)) != extensions.end()) return name;
  }
  throw FileError(path + ": unknown mesh format '" + extension + "' (" + list_formats(r, use) + ")");
}

// The format `name` (empty: from the path's extension) for `use`.
Format lookup(const std::string& path, const std::string& name, Use use) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  const std::string format_name = name.empty() ? format_from_extension(r, path, use) : name;
  const auto it = r.formats.find(format_name);
  if (it == r.formats.end()) {
    throw FileError(path + ": unknown mesh format '" + format_name + "' (" + list_formats(r, use) + ")");
  }
  if (use == Use::Read ? !it->second.reader : !it->second.writer) {
    throw FileError(path + ": format '" + format_name + "' cannot be " +
                    (use == Use::Read ? "read" : "written") + " (" + list_formats(r, use) + ")");
  }
  return it->second;
}

}  // namespace

void register_format(const std::string& format, const std::vector<std::string>& extensions, Reader reader,
                     Writer writer) {
  std::vector<std::string> lowered;
  for (const std::string& extension : extensions) lowered.push_back(lower(extension));
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  // An extension names one format: the latest registration takes it over.
  for (auto& [name, other] : r.formats) {
    auto& own = other.extensions;
    own.erase(std::remove_if(own.begin(), own.end(),
                             [&](const std::string& e) {
                               return std::find(lowered.begin(), lowered.end(), e) != lowered.end();
                             }),
              own.end());
  }
  Format& entry = r.formats[format];
  entry.extensions.insert(entry.extensions.end(), lowered.begin(), lowered.end());
  if (reader) entry.reader = std::move(reader);
  if (writer) entry.writer = std::move(writer);
}

std::vector<std::string> readable_formats() { return formats_for(Use::Read); }

std::vector<std::string> writable_formats() { return formats_for(Use::Write); }

std::string format_of(const std::string& path) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return format_from_extension(r, path, Use::Read);
}

Mesh read_mesh(const std::string& path, const ReadOptions& options) {
  Mesh mesh = lookup(path, options.format, Use::Read).reader(path, options);
  if (const Index unused = unused_vertex_count(mesh); unused > 0) {
    mesh.warnings.push_back(std::to_string(unused) + " of " + std::to_string(mesh.vertices.rows()) +
                            " vertices are used by no element and are left out of the complex "
                            "(the complex keeps the map to the file's numbering)");
  }
  return mesh;
}

void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  lookup(path, options.format, Use::Write).writer(path, mesh, options);
}

namespace detail {

void require_no_fields(const std::string& path, const std::string& format, const WriteOptions& options) {
  if (!options.fields.empty()) {
    throw FileError(path + ": the " + format + " format cannot hold field '" + options.fields.front().name +
                    "' (write VTU, .vtu, to attach cochains)");
  }
}

}  // namespace detail

}  // namespace dec::io
