// Fuzzing the mesh readers. Every reader must turn any byte string (read
// with and without ReadOptions::triangulate) into either a Mesh or a dec::InputError (FileError) naming the file: never a
// crash, a hang, another exception, or a read out of bounds. Built twice:
//
// - as a test (label "asan"): a deterministic mutation driver over seed
//   files of every format, compiled with the library under
//   AddressSanitizer and UndefinedBehaviorSanitizer;
// - with -DDEC_BUILD_FUZZERS=ON and clang, as a libFuzzer target
//   (LLVMFuzzerTestOneInput; the first byte picks the format and whether
//   to triangulate).

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/io/mesh_io.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Seed {
  std::string extension;  // chooses the reader
  std::string bytes;
};

const char* const gmsh22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "wall"
3 2 "inside"
$EndPhysicalNames
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
7 1 1 1
$EndNodes
$Elements
3
1 2 2 1 1 1 2 3
2 4 2 2 1 1 2 3 4
3 4 2 2 1 2 3 4 7
$EndElements
)";

const char* const gmsh41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 1 1
1 0 0 0 1 1 0 1 1 0
1 0 0 0 1 1 1 1 2 0
$EndEntities
$Nodes
1 5 1 7
3 1 0 5
1
2
3
4
7
0 0 0
1 0 0
0 1 0
0 0 1
1 1 1
$EndNodes
$Elements
2 3 1 3
2 1 2 1
1 1 2 3
3 1 4 2
2 1 2 3 4
3 2 3 4 7
$EndElements
)";

// Polygons (read with and without triangulation): a non-convex L, a
// square and a triangle in OBJ; a pentagon, a quad and a triangle in OFF.
const char* const obj_polygons =
    "v 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 3 0 0\nv 3 1 0\n"
    "f 1 2 3 4 5 6\nf 1 7 8 2\nf 2 8 -5\n";
const char* const off_polygons = "OFF\n7 3 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n3 0 0\n3 2 0\n"
                                 "5 0 1 2 3 4\n4 1 5 6 2\n3 0 4 6\n";

// PLY triangle strips, ascii and binary, after a face: a ladder, two
// strips stitched by repeated vertices, −1 separators.
std::string ply_strips(bool binary) {
  std::string out = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\nelement vertex 9\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\n"
                    "element tristrips 2\nproperty list int int vertex_indices\nend_header\n";
  const auto put = [&](auto value) { out.append(reinterpret_cast<const char*>(&value), sizeof value); };
  for (int v = 0; v < 9; ++v) {
    const float xyz[3] = {v == 8 ? 2.0f : static_cast<float>(v % 2), v == 8 ? 0.0f : static_cast<float>(v / 2), 0};
    for (const float c : xyz) {
      if (binary) {
        put(c);
      } else {
        out += std::to_string(c) + " ";
      }
    }
    if (!binary) out += "\n";
  }
  // Each list with its count first; the face's count is a uchar.
  const std::vector<std::vector<int>> lists = {{3, 1, 8, 3}, {11, 0, 1, 2, 3, 3, 4, 4, 5, 6, 7, -1}, {5, -1, 2, 3, 4, 5}};
  for (std::size_t l = 0; l < lists.size(); ++l) {
    for (std::size_t i = 0; i < lists[l].size(); ++i) {
      if (!binary) {
        out += std::to_string(lists[l][i]) + (i + 1 < lists[l].size() ? " " : "\n");
      } else if (l == 0 && i == 0) {
        put(static_cast<std::uint8_t>(lists[l][i]));
      } else {
        put(static_cast<std::int32_t>(lists[l][i]));  // little-endian hosts, as the format line says
      }
    }
  }
  return out;
}

const char* const tetgen_node = "5 3 0 1\n0 0 0 0 1\n1 1 0 0 1\n2 0 1 0 1\n3 0 0 1 1\n4 1 1 1 0\n";
const char* const tetgen_ele = "2 4 1\n0 0 1 2 3 1\n1 1 2 3 4 2\n";

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Valid files of every format: written by the library's own writers from
// small generated meshes (ascii and binary), plus hand-written Gmsh and
// TetGen files (the library does not write those).
std::vector<Seed> seeds(const fs::path& dir) {
  std::vector<Seed> out;
  const dec::Mesh surface = dec::icosphere(0);
  const dec::Mesh volume = dec::box(1);
  const auto writable = dec::io::writable_formats();
  const auto can_write = [&](const std::string& f) {
    return std::find(writable.begin(), writable.end(), f) != writable.end();
  };
  const std::vector<std::pair<std::string, const dec::Mesh*>> written = {
      {"mesh", &volume}, {"mesh", &surface}, {"obj", &surface}, {"off", &surface},
      {"ply", &surface}, {"stl", &surface}};
  for (const auto& [extension, mesh] : written) {
    for (const bool binary : {false, true}) {
      if (binary && extension != "ply" && extension != "stl") continue;
      try {
        if (!can_write(dec::io::format_of("x." + extension))) continue;
      } catch (const dec::FileError&) {
        continue;  // format not in this build
      }
      const fs::path path = dir / ("seed." + extension);
      dec::io::WriteOptions options;
      options.binary = binary;
      dec::io::write_mesh(path.string(), *mesh, options);
      out.push_back({extension, file_bytes(path)});
    }
  }
  const auto readable = [](const std::string& extension) {
    try {
      dec::io::format_of("x." + extension);
      return true;
    } catch (const dec::FileError&) {
      return false;
    }
  };
  out.push_back({"obj", obj_polygons});
  out.push_back({"off", off_polygons});
  out.push_back({"ply", ply_strips(false)});
  out.push_back({"ply", ply_strips(true)});
  if (readable("msh")) {
    out.push_back({"msh", gmsh22});
    out.push_back({"msh", gmsh41});
  }
  if (readable("node")) out.push_back({"node", tetgen_node});
  return out;
}

// Reads `bytes` as a file of `extension`, splitting polygons into
// triangles if `triangulate`; false when something other than a mesh or an
// InputError came out.
bool read_once(const fs::path& dir, const std::string& extension, const std::string& bytes, bool triangulate) {
  const fs::path path = dir / ("input." + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (extension == "node") {  // the .ele beside it stays valid
    std::ofstream(dir / "input.ele", std::ios::binary | std::ios::trunc) << tetgen_ele;
  }
  try {
    dec::io::ReadOptions options;
    options.triangulate = triangulate;
    const dec::Mesh mesh = dec::io::read_mesh(path.string(), options);
    mesh.complex();  // what every user does next
    return true;
  } catch (const dec::InputError& e) {
    const std::string what = e.what();
    if (what.find(path.string()) == std::string::npos && what.find("input.") == std::string::npos) {
      std::cerr << "error message does not name the file: " << what << "\n";
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    std::cerr << "unexpected exception: " << e.what() << "\n";
    return false;
  }
}

std::string mutate(const std::string& seed, std::mt19937_64& rng) {
  std::string s = seed;
  std::uniform_int_distribution<int> kind(0, 5);
  const auto pos = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n ? n - 1 : 0)(rng); };
  static const char* const tokens[] = {"-1", "0", "4294967296", "99999999999999999999", "nan", "inf", "-0", "1e400",
                                       "\n", " ", "\xff\xff\xff\x7f", "$End", "end", "#", "1.5"};
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    switch (kind(rng)) {
      case 0: s.resize(pos(s.size())); break;                                 // truncate
      case 1: s[pos(s.size())] = static_cast<char>(rng()); break;             // flip a byte
      case 2: s.erase(pos(s.size()), 1 + rng() % 8); break;                   // delete a run
      case 3: s.insert(pos(s.size()), tokens[rng() % std::size(tokens)]); break;  // insert a token
      case 4: {                                                               // replace a number
        const std::size_t at = s.find_first_of("0123456789", pos(s.size()));
        if (at != std::string::npos) s.replace(at, 1, tokens[rng() % std::size(tokens)]);
        break;
      }
      default: {  // duplicate a chunk (counts that disagree with the data)
        const std::size_t at = pos(s.size());
        s.insert(pos(s.size()), s.substr(at, 1 + rng() % 64));
      }
    }
  }
  return s;
}

}  // namespace

#ifdef DEC_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const extensions[] = {"mesh", "obj", "off", "ply", "stl", "msh", "node"};
  if (size == 0) return 0;
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("dec_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  const std::string extension = extensions[data[0] % std::size(extensions)];
  const bool triangulate = (data[0] / std::size(extensions)) % 2 == 1;
  if (!read_once(dir, extension, std::string(reinterpret_cast<const char*>(data) + 1, size - 1), triangulate)) {
    std::abort();
  }
  return 0;
}
#else
int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 300;
  const fs::path dir = fs::temp_directory_path() / "dec_fuzz_readers";
  fs::create_directories(dir);
  const std::vector<Seed> corpus = seeds(dir);
  std::mt19937_64 rng(20261213);
  long long inputs = 0, failures = 0;
  for (const Seed& seed : corpus) {
    // Every truncation of small seeds, then random mutations.
    if (seed.bytes.size() <= 2048) {
      for (std::size_t n = 0; n < seed.bytes.size(); ++n, ++inputs) {
        failures += !read_once(dir, seed.extension, seed.bytes.substr(0, n), n % 2 == 1);
      }
    }
    for (int r = 0; r < rounds; ++r, ++inputs) {
      failures += !read_once(dir, seed.extension, mutate(seed.bytes, rng), r % 2 == 1);
    }
  }
  std::cout << "fuzz_readers: " << corpus.size() << " seeds, " << inputs << " inputs, " << failures << " failures\n";
  if (corpus.size() < 2) {
    std::cerr << "fuzz_readers: too few formats to fuzz\n";
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
#endif
