/// @file assimp/declared_counts.cpp
/// The pre-scan of declared_counts.hpp: COLLADA by a tag scanner over the
/// text (comments skipped; the primitives' counts, inputs, `<vcount>`,
/// `<p>` and `<h>` lists, the arrays' counts, the accessors' extents),
/// glTF through its JSON (and, for the indices, its buffers).

#include "declared_counts.hpp"

#include <dec/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>
#include <vector>

namespace dec::assimp::detail {
namespace {

namespace fs = std::filesystem;

std::string with_commas(unsigned long long n) {
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(static_cast<std::size_t>(i), ",");
  return digits;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes;
  std::error_code error;
  const auto size = fs::file_size(path, error);
  if (!in || error) return bytes;
  bytes.resize(static_cast<std::size_t>(size));
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

std::string lower_extension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
  return extension;
}

// --- COLLADA -----------------------------------------------------------------

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The value of attribute `name` in a tag's attribute text, if present.
std::optional<std::string_view> attribute(std::string_view attributes, std::string_view name) {
  std::size_t i = 0;
  while (i < attributes.size()) {
    while (i < attributes.size() && (is_space(attributes[i]) || attributes[i] == '/')) ++i;
    const std::size_t name_begin = i;
    while (i < attributes.size() && attributes[i] != '=' && !is_space(attributes[i])) ++i;
    const std::string_view found = attributes.substr(name_begin, i - name_begin);
    while (i < attributes.size() && is_space(attributes[i])) ++i;
    if (i >= attributes.size() || attributes[i] != '=') continue;
    ++i;
    while (i < attributes.size() && is_space(attributes[i])) ++i;
    if (i >= attributes.size() || (attributes[i] != '"' && attributes[i] != '\'')) return std::nullopt;
    const char quote = attributes[i++];
    const std::size_t value_end = attributes.find(quote, i);
    if (value_end == std::string_view::npos) return std::nullopt;
    if (found == name) return attributes.substr(i, value_end - i);
    i = value_end + 1;
  }
  return std::nullopt;
}

class ColladaScan {
 public:
  ColladaScan(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  void run() {
    std::size_t i = 0;
    while ((i = text_.find('<', i)) != std::string_view::npos) {
      if (text_.compare(i, 4, "<!--") == 0) {
        i = skip_past(i, "-->");
      } else if (text_.compare(i, 9, "<![CDATA[") == 0) {
        i = skip_past(i, "]]>");
      } else if (text_.compare(i, 2, "<?") == 0 || text_.compare(i, 2, "<!") == 0) {
        i = skip_past(i, ">");
      } else {
        i = tag(i);
      }
    }
    for (const Accessor& a : accessors_) check_accessor(a);
  }

 private:
  struct Primitive {
    std::string element;  // "triangles", ...
    std::string where;    // "<triangles count="2"> of geometry 'tri'"
    std::size_t at = 0;
    std::optional<unsigned long long> count;
    long long max_offset = -1;
    unsigned long long p_tokens = 0, p_elements = 0, vcount_tokens = 0, vcount_sum = 0;
  };
  struct Accessor {
    std::size_t at;
    std::string source;
    unsigned long long count, stride, offset;
  };

  std::size_t skip_past(std::size_t i, const char* end) const {
    const std::size_t found = text_.find(end, i);
    return found == std::string_view::npos ? text_.size() : found + std::strlen(end);
  }

  std::size_t line_of(std::size_t at) const {
    return 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  }

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw FileError(path_ + ":" + std::to_string(line_of(at)) + ": " + what);
  }

  // A count attribute: digits only (COLLADA's uint), refused otherwise.
  std::optional<unsigned long long> number(std::size_t at, std::string_view attributes, std::string_view name,
                                           const std::string& element) const {
    const std::optional<std::string_view> value = attribute(attributes, name);
    if (!value) return std::nullopt;
    if (value->empty() || value->size() > 18 ||
        !std::all_of(value->begin(), value->end(), [](char c) { return c >= '0' && c <= '9'; })) {
      fail(at, "<" + element + " " + std::string(name) + "=\"" + std::string(value->substr(0, 40)) +
                   "\">: not a count (an unsigned integer of at most 18 digits)");
    }
    return std::stoull(std::string(*value));
  }

  // Opening or closing tag at i; returns the position after it.
  std::size_t tag(std::size_t i) {
    const std::size_t end = text_.find('>', i);
    if (end == std::string_view::npos) return text_.size();
    const bool closing = text_[i + 1] == '/';
    std::size_t name_begin = i + (closing ? 2 : 1), name_end = name_begin;
    while (name_end < end && !is_space(text_[name_end]) && text_[name_end] != '/') ++name_end;
    std::string_view name = text_.substr(name_begin, name_end - name_begin);
    if (const std::size_t colon = name.find(':'); colon != std::string_view::npos) name.remove_prefix(colon + 1);
    const std::string_view attributes = text_.substr(name_end, end - name_end);
    const bool self_closing = end > i && text_[end - 1] == '/';
    if (closing) {
      if (primitive_ && name == primitive_->element) close_primitive();
      return end + 1;
    }
    if (name == "geometry") {
      const auto id = attribute(attributes, "name") ? attribute(attributes, "name") : attribute(attributes, "id");
      geometry_ = id ? std::string(*id) : std::string();
    } else if (name == "triangles" || name == "polylist" || name == "polygons" || name == "lines" ||
               name == "linestrips" || name == "tristrips" || name == "trifans") {
      if (primitive_) close_primitive();  // an unclosed one: assimp judges the structure
      Primitive p;
      p.element = std::string(name);
      p.at = i;
      p.count = number(i, attributes, "count", p.element);
      p.where = "<" + p.element + (p.count ? " count=\"" + std::to_string(*p.count) + "\"" : std::string()) + ">" +
                (geometry_.empty() ? std::string() : " of geometry '" + geometry_ + "'");
      primitive_ = p;
      if (self_closing) close_primitive();
    } else if (name == "input" && primitive_) {
      if (const auto offset = number(i, attributes, "offset", "input")) {
        primitive_->max_offset = std::max(primitive_->max_offset, static_cast<long long>(*offset));
      }
    } else if ((name == "p" || name == "h" || name == "vcount") && primitive_ && !self_closing) {
      list(std::string(name), end + 1);
    } else if (name.size() > 6 && name.substr(name.size() - 6) == "_array" && !self_closing) {
      array(std::string(name), attributes, i, end + 1);
    } else if (name == "accessor") {
      const auto source = attribute(attributes, "source");
      const auto count = number(i, attributes, "count", "accessor");
      if (source && count && !source->empty() && source->front() == '#') {
        accessors_.push_back({i, std::string(source->substr(1)), *count,
                              number(i, attributes, "stride", "accessor").value_or(1),
                              number(i, attributes, "offset", "accessor").value_or(0)});
      }
    }
    return end + 1;
  }

  // The text of a <p>, <h> or <vcount> from `begin`: unsigned integers only.
  void list(const std::string& element, std::size_t begin) {
    Primitive& p = *primitive_;
    const std::size_t end = std::min(text_.find('<', begin), text_.size());
    unsigned long long tokens = 0;
    for (std::size_t i = begin; i < end;) {
      if (is_space(text_[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < end && !is_space(text_[j])) ++j;
      const std::string_view token = text_.substr(i, j - i);
      const bool digits = std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || token.size() > 10 || std::stoull(std::string(token)) > std::numeric_limits<std::uint32_t>::max()) {
        fail(i, p.where + ": <" + element + "> entry " + std::to_string(tokens + 1) + " '" +
                    std::string(token.substr(0, 40)) + "' is not " +
                    (digits ? "an index assimp holds (at most 4,294,967,295)"
                            : element == "vcount" ? "a corner count (an unsigned integer)"
                                                  : "a vertex index (an unsigned integer)"));
      }
      if (element == "vcount") p.vcount_sum += std::stoull(std::string(token));
      ++tokens;
      i = j;
    }
    if (element == "vcount") {
      p.vcount_tokens += tokens;
    } else {
      p.p_tokens += tokens;
      if (element == "p") ++p.p_elements;
    }
  }

  void close_primitive() {
    const Primitive p = *primitive_;
    primitive_.reset();
    if (!p.count) return;
    const unsigned long long inputs = static_cast<unsigned long long>(std::max(p.max_offset + 1, 1LL));
    const unsigned long long count = *p.count;
    const auto expect_indices = [&](unsigned long long corners, const std::string& why) {
      // Each index takes a byte at least: a product beyond the file's size is refused before it could overflow.
      if (corners > text_.size() / inputs) {
        fail(p.at, p.where + ": " + why + " need at least " + with_commas(corners) + " indices in <p> (" +
                       with_commas(corners) + " corners × " + std::to_string(inputs) +
                       (inputs == 1 ? " input" : " inputs") + "), more than the file's " + with_commas(text_.size()) +
                       " bytes can hold (<p> holds " + with_commas(p.p_tokens) + ")");
      }
      if (corners * inputs != p.p_tokens) {
        fail(p.at, p.where + ": " + why + " need " + with_commas(corners * inputs) + " indices in <p> (" +
                       with_commas(corners) + " corners × " + std::to_string(inputs) +
                       (inputs == 1 ? " input" : " inputs") + "), but <p> holds " + with_commas(p.p_tokens));
      }
    };
    if (p.element == "triangles") {
      expect_indices(count * 3, with_commas(count) + " triangles");
    } else if (p.element == "lines") {
      expect_indices(count * 2, with_commas(count) + " lines");
    } else if (p.element == "polylist") {
      if (p.vcount_tokens != count) {
        fail(p.at, p.where + ": <vcount> holds " + with_commas(p.vcount_tokens) + " corner counts for the " +
                       with_commas(count) + " polygons declared");
      }
      expect_indices(p.vcount_sum, "the " + with_commas(count) + " polygons' " + with_commas(p.vcount_sum) + " corners");
    } else if (p.p_elements != count) {  // polygons, linestrips, tristrips, trifans: one <p> each
      fail(p.at, p.where + ": " + with_commas(p.p_elements) + " <p> lists for the " + with_commas(count) + " declared");
    }
  }

  // An <x_array count="N">: N values, counted (assimp parses the values).
  void array(const std::string& element, std::string_view attributes, std::size_t at, std::size_t begin) {
    const std::optional<unsigned long long> count = number(at, attributes, "count", element);
    if (!count) return;
    const std::size_t end = std::min(text_.find('<', begin), text_.size());
    unsigned long long tokens = 0;
    for (std::size_t i = begin; i < end;) {
      while (i < end && is_space(text_[i])) ++i;
      if (i == end) break;
      ++tokens;
      while (i < end && !is_space(text_[i])) ++i;
    }
    const auto id = attribute(attributes, "id");
    const std::string named = "<" + element + (id ? " id=\"" + std::string(*id) + "\"" : std::string()) + " count=\"" +
                              std::to_string(*count) + "\">";
    if (tokens != *count) {
      fail(at, named + ": declares " + with_commas(*count) + " values, but holds " + with_commas(tokens));
    }
    if (id) arrays_[std::string(*id)] = tokens;
  }

  void check_accessor(const Accessor& a) const {
    const auto found = arrays_.find(a.source);
    if (found == arrays_.end()) return;  // another file's, or missing: assimp's to judge
    const unsigned long long values = found->second;
    // The last element starts inside the array (its parameters may take fewer values than the stride).
    const bool fits = a.count == 0 ||
                      (a.stride > 0 && a.offset < values && a.count - 1 <= (values - a.offset - 1) / a.stride);
    if (!fits) {
      fail(a.at, "<accessor source=\"#" + a.source + "\" count=\"" + std::to_string(a.count) + "\" stride=\"" +
                     std::to_string(a.stride) + "\">: " + with_commas(a.count) + " elements reach past the " +
                     with_commas(values) + " values the array holds");
    }
  }

  const std::string& path_;
  std::string_view text_;
  std::string geometry_;
  std::optional<Primitive> primitive_;
  std::map<std::string, unsigned long long> arrays_;
  std::vector<Accessor> accessors_;
};

// --- glTF ----------------------------------------------------------------------

std::string base64_decode(std::string_view text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned value = 0;
  int bits = 0;
  for (char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    if (v < 0) continue;  // '=', whitespace
    value = (value << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  return out;
}

std::uint32_t little_endian(std::string_view bytes, std::size_t at, int size) {
  std::uint32_t v = 0;
  for (int i = size - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

class GltfScan {
 public:
  GltfScan(const std::string& path, std::string_view json_text, std::string_view binary_chunk)
      : path_(path), binary_(binary_chunk) {
    gltf_ = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr, false);
  }

  std::optional<GltfDeclared> run() {
    if (gltf_.is_discarded() || !gltf_.is_object()) return std::nullopt;  // assimp says what is wrong
    const nlohmann::json& meshes = member(gltf_, "meshes");
    if (!meshes.is_array()) return GltfDeclared{};
    GltfDeclared declared;
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const nlohmann::json& primitives = member(meshes[m], "primitives");
      if (!primitives.is_array()) continue;
      for (std::size_t p = 0; p < primitives.size(); ++p) declared.triangles += primitive(meshes[m], m, primitives[p], p);
    }
    return declared;
  }

 private:
  static const nlohmann::json& member(const nlohmann::json& object, const char* name) {
    static const nlohmann::json none;
    if (!object.is_object()) return none;
    const auto found = object.find(name);
    return found == object.end() ? none : *found;
  }

  static std::optional<unsigned long long> natural(const nlohmann::json& value) {
    if (value.is_number_unsigned()) return value.get<unsigned long long>();
    if (value.is_number_integer() && value.get<long long>() >= 0) return static_cast<unsigned long long>(value.get<long long>());
    return std::nullopt;
  }

  const nlohmann::json* accessor(const nlohmann::json& index) const {
    const nlohmann::json& accessors = member(gltf_, "accessors");
    const std::optional<unsigned long long> i = natural(index);
    if (!i || !accessors.is_array() || *i >= accessors.size()) return nullptr;
    return &accessors[static_cast<std::size_t>(*i)];
  }

  // The bytes of buffer b, or nullptr when they are not to be had (assimp reports that).
  const std::string* buffer(unsigned long long b) {
    if (const auto found = buffers_.find(b); found != buffers_.end()) return found->second ? &*found->second : nullptr;
    std::optional<std::string>& bytes = buffers_[b];
    const nlohmann::json& buffers = member(gltf_, "buffers");
    if (!buffers.is_array() || b >= buffers.size()) return nullptr;
    const nlohmann::json& uri = member(buffers[static_cast<std::size_t>(b)], "uri");
    if (!uri.is_string()) {
      if (b == 0 && !binary_.empty()) bytes = std::string(binary_);  // a GLB's BIN chunk
    } else {
      const std::string& text = uri.get_ref<const std::string&>();
      if (text.rfind("data:", 0) == 0) {
        const std::size_t comma = text.find(',');
        if (comma != std::string::npos && text.substr(0, comma).find(";base64") != std::string::npos) {
          bytes = base64_decode(std::string_view(text).substr(comma + 1));
        }
      } else if (text.find('%') == std::string::npos && text.find("://") == std::string::npos) {
        const fs::path file = fs::path(path_).parent_path() / text;
        std::error_code error;
        if (fs::is_regular_file(file, error)) bytes = read_bytes(file.string());
      }
    }
    return bytes ? &*bytes : nullptr;
  }

  std::string name_of(const nlohmann::json& mesh, std::size_t m, std::size_t p) const {
    const nlohmann::json& name = member(mesh, "name");
    return "mesh " + std::to_string(m) + (name.is_string() ? " ('" + name.get<std::string>() + "')" : std::string()) +
           " primitive " + std::to_string(p);
  }

  [[noreturn]] void fail(const std::string& what) const { throw FileError(path_ + ": " + what); }

  // Checks one primitive; returns the triangles it declares (mode 4).
  long long primitive(const nlohmann::json& mesh, std::size_t m, const nlohmann::json& prim, std::size_t p) {
    const unsigned long long mode = natural(member(prim, "mode")).value_or(4);
    const nlohmann::json* position = accessor(member(member(prim, "attributes"), "POSITION"));
    if (mode != 4 || position == nullptr) return 0;
    const std::optional<unsigned long long> vertices = natural(member(*position, "count"));
    if (!vertices) return 0;
    const nlohmann::json& indices_index = member(prim, "indices");
    if (indices_index.is_null()) {
      if (*vertices % 3 != 0) {
        fail(name_of(mesh, m, p) + ": " + with_commas(*vertices) + " vertices without indices, not a multiple of 3 " +
             "(mode 4, triangles): assimp would drop the last " + std::to_string(*vertices % 3));
      }
      return static_cast<long long>(*vertices / 3);
    }
    const nlohmann::json* indices = accessor(indices_index);
    if (indices == nullptr) return 0;
    const std::optional<unsigned long long> count = natural(member(*indices, "count"));
    if (!count) return 0;
    const std::string named = name_of(mesh, m, p) + ": indices (accessor " + indices_index.dump() + ")";
    if (*count % 3 != 0) {
      fail(named + ": " + with_commas(*count) + " indices, not a multiple of 3 (mode 4, triangles): assimp would drop " +
           "the last " + std::to_string(*count % 3));
    }
    check_index_range(*indices, *count, *vertices, named);
    return static_cast<long long>(*count / 3);
  }

  // Every index below the POSITION count: assimp drops a triangle with one that is not.
  void check_index_range(const nlohmann::json& indices, unsigned long long count, unsigned long long vertices,
                         const std::string& named) {
    const unsigned long long type = natural(member(indices, "componentType")).value_or(0);
    const int size = type == 5121 ? 1 : type == 5123 ? 2 : type == 5125 ? 4 : 0;
    const nlohmann::json& views = member(gltf_, "bufferViews");
    const std::optional<unsigned long long> view_index = natural(member(indices, "bufferView"));
    if (size == 0 || !view_index || !views.is_array() || *view_index >= views.size()) return;
    const nlohmann::json& view = views[static_cast<std::size_t>(*view_index)];
    const std::optional<unsigned long long> b = natural(member(view, "buffer"));
    const std::string* bytes = b ? buffer(*b) : nullptr;
    if (bytes == nullptr) return;
    const unsigned long long start = natural(member(view, "byteOffset")).value_or(0) +
                                     natural(member(indices, "byteOffset")).value_or(0);
    const unsigned long long stride = natural(member(view, "byteStride")).value_or(static_cast<unsigned long long>(size));
    if (count == 0 || stride == 0 || start > bytes->size() || (count - 1) > (bytes->size() - start) / stride ||
        start + (count - 1) * stride + static_cast<unsigned long long>(size) > bytes->size()) {
      return;  // beyond the buffer: assimp refuses the accessor
    }
    for (unsigned long long i = 0; i < count; ++i) {
      const std::uint32_t v = little_endian(*bytes, static_cast<std::size_t>(start + i * stride), size);
      if (v >= vertices) {
        fail(named + ": index " + with_commas(i) + " (triangle " + with_commas(i / 3) + ") is " + with_commas(v) +
             ", out of range of the " + with_commas(vertices) + " vertices (assimp would drop the triangle)");
      }
    }
  }

  const std::string& path_;
  std::string_view binary_;
  nlohmann::json gltf_;
  std::map<unsigned long long, std::optional<std::string>> buffers_;
};

}  // namespace

std::optional<GltfDeclared> check_declared_counts(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return std::nullopt;
  const std::string extension = lower_extension(path);
  std::ifstream probe(path, std::ios::binary);
  char start[4096] = {};
  probe.read(start, sizeof start);
  const std::string_view head(start, static_cast<std::size_t>(probe.gcount()));
  if (extension == ".glb" || head.substr(0, 4) == "glTF") {
    const std::string bytes = read_bytes(path);
    // 12-byte header, then chunks of (length, type, data), JSON first.
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0 || bytes.compare(16, 4, "JSON") != 0) return std::nullopt;
    const std::uint32_t json_length = little_endian(bytes, 12, 4);
    if (json_length > bytes.size() - 20) return std::nullopt;
    const std::string_view view(bytes);
    std::string_view binary;
    const std::size_t next = 20 + static_cast<std::size_t>(json_length);
    if (next + 8 <= bytes.size() && bytes.compare(next + 4, 4, std::string("BIN\0", 4)) == 0) {
      binary = view.substr(next + 8, std::min<std::size_t>(little_endian(bytes, next, 4), bytes.size() - next - 8));
    }
    return GltfScan(path, view.substr(20, json_length), binary).run();
  }
  if (extension == ".gltf") {
    const std::string text = read_bytes(path);
    return GltfScan(path, text, {}).run();
  }
  if (extension == ".dae" || head.find("<COLLADA") != std::string_view::npos) {
    const std::string text = read_bytes(path);
    ColladaScan(path, text).run();
  }
  return std::nullopt;
}

}  // namespace dec::assimp::detail
