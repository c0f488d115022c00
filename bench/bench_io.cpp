// Loading a 10^6-triangle surface into a complex, and where the time goes:
// our binary STL and PLY readers (STL: with the exact corner merge), and
// assimp on the same files (its import alone, then our conversion of its
// scene and the merge), against building the complex with all its boundary
// operators from the mesh that was read, and assimp's own JoinIdenticalVertices
// (which dec does not use). All in one process, in one run.
//
//   bench_io [n_major=1000] [n_minor=500] [repetitions=3]
//   bench_io --read FILE        (one read in this process: its peak memory)
//
// --read reads FILE once with read_mesh (the format from its extension)
// and prints its size, the mesh's own arrays (positions, simplices,
// labels, label blocks), the peak resident memory of the process before
// and after the read (getrusage), their difference, its ratio to the
// arrays, and the seconds. Run it in a fresh process per file
// (docs/performance.md, "Readers").
//
// The torus surface has 2·n_major·n_minor triangles (10^6 by default).
// Reported: median seconds of each step and the ratios reader / build
// (issue: "our part should not dominate").

#include <dec/complex.hpp>
#include <dec/examples.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/version.hpp>
#if DEC_WITH_ASSIMP
#include <dec/assimp/assimp_io.hpp>

#include "bench_support.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <sys/resource.h>
#include <functional>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median_seconds(int repetitions, const std::function<void()>& step) {
  std::vector<double> times;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    step();
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

long long build_all(const dec::Mesh& mesh) {
  const dec::SimplicialComplex K = mesh.complex();
  long long nnz = 0;
  for (int k = 1; k <= K.dimension(); ++k) nnz += K.boundary(k).nonZeros();
  return nnz;
}

long long array_bytes(const dec::Mesh& mesh) {
  long long bytes = static_cast<long long>(mesh.vertices.size()) * 8 + mesh.vertex_labels.size() * 4 +
                    static_cast<long long>(mesh.simplices.size()) * 4 + mesh.simplex_labels.size() * 4;
  for (const dec::LabelBlock& block : mesh.label_blocks) {
    bytes += static_cast<long long>(block.simplices.size()) * 4 + block.labels.size() * 4;
  }
  return bytes;
}

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

// bench_io --read FILE: one read, its peak memory against the mesh's arrays.
int read_once(const std::string& path) {
  const long before = peak_rss_bytes();
  const auto start = Clock::now();
  const dec::Mesh mesh = dec::io::read_mesh(path);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const long after = peak_rss_bytes();
  const long long arrays = array_bytes(mesh);
  std::printf(
      "bench_io --read %s: file %.1f MB, %lld vertices, %lld simplices; arrays %.1f MB; "
      "peak RSS %.1f MB before the read, %.1f MB after (+%.1f MB = %.2f x the arrays); %.3f s\n",
      path.c_str(), std::filesystem::file_size(path) / 1e6, static_cast<long long>(mesh.vertices.rows()),
      static_cast<long long>(mesh.simplices.rows()), arrays / 1e6, before / 1e6, after / 1e6, (after - before) / 1e6,
      static_cast<double>(after - before) / static_cast<double>(arrays), seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--read") {
    try {
      return read_once(argv[2]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_io: %s\n", e.what());
      return 1;
    }
  }
  const dec::bench::Arguments args(argc, argv,
                                   "bench_io [N_MAJOR=1000 (3..20000)] [N_MINOR=500 (3..20000)] [REPS=3 (1..1000)]"
                                   " | bench_io --read FILE");
  args.at_most(3);
  const int n_major = static_cast<int>(args.integer(1, 1000, 3, 20000));
  const int n_minor = static_cast<int>(args.integer(2, 500, 3, 20000));
  const int repetitions = static_cast<int>(args.integer(3, 3, 1, 1000));
  const dec::Mesh torus = dec::torus_surface(n_major, n_minor);
  const auto dir = std::filesystem::temp_directory_path() / "dec_bench_io";
  std::filesystem::create_directories(dir);
  const std::string stl = (dir / "torus.stl").string(), ply = (dir / "torus.ply").string();
  dec::io::WriteOptions binary;
  binary.binary = true;
  dec::io::write_mesh(stl, torus, binary);
  dec::io::write_mesh(ply, torus, binary);
  std::printf("bench_io: torus surface, %lld triangles, %lld vertices; binary STL %.0f MB, PLY %.0f MB\n",
              static_cast<long long>(torus.simplices.rows()), static_cast<long long>(torus.vertices.rows()),
              std::filesystem::file_size(stl) / 1e6, std::filesystem::file_size(ply) / 1e6);

  long long sink = 0;
  dec::Mesh read_back;
  const double build = median_seconds(repetitions, [&] { sink += build_all(torus); });
  const double ply_read = median_seconds(repetitions, [&] { read_back = dec::io::read_mesh(ply); });
  sink += read_back.vertices.rows();
  const double stl_read = median_seconds(repetitions, [&] { read_back = dec::io::read_mesh(stl); });
  sink += read_back.vertices.rows();
  std::printf("  complex + all boundary operators (baseline)  %.3f s\n", build);
  std::printf("  dec read, binary PLY                         %.3f s   ratio to build %.2f\n", ply_read,
              ply_read / build);
  std::printf("  dec read, binary STL (with exact merge)      %.3f s   ratio to build %.2f\n", stl_read,
              stl_read / build);
#if DEC_WITH_ASSIMP
  for (const std::string& path : {ply, stl}) {
    const double import = median_seconds(repetitions, [&] {
      Assimp::Importer importer;
      const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
      sink += scene ? scene->mNumMeshes : 0;
    });
    // What assimp's own vertex joining would cost instead of our merge.
    const double joined = median_seconds(repetitions, [&] {
      Assimp::Importer importer;
      const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_JoinIdenticalVertices);
      sink += scene ? scene->mNumMeshes : 0;
    });
    const double whole = median_seconds(repetitions, [&] { read_back = dec::assimp::read(path); });
    sink += read_back.vertices.rows();
    const char* name = path == ply ? "PLY" : "STL";
    std::printf("  assimp %s: import %.3f s, + our conversion and merge %.3f s (%.0f%% ours); "
                "load into a complex %.3f s, of which the build is %.0f%%\n",
                name, import, whole - import, 100 * (whole - import) / whole, whole + build,
                100 * build / (whole + build));
    std::printf("  assimp %s with its JoinIdenticalVertices (not used): %.3f s, %.1f x the import alone\n", name,
                joined, joined / import);
  }
#else
  std::printf("  (built without the assimp component: no assimp figures)\n");
#endif
  std::printf("  checksum %lld\n", sink);
  std::filesystem::remove_all(dir);
  return 0;
}
