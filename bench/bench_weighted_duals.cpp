// Negative and zero entries of ⋆0..⋆3 on real tetrahedralisations,
// circumcentric against the power dual with Mesh_3's own vertex weights
// (MeshingStatistics::vertex_weights), interior and boundary simplices
// apart: the table of docs/inner-products.md, "Weighted (orthogonal)
// duals".
//
//   bench_weighted_duals SURFACE... [-- VOLUME.mesh...]
//
// Each surface is tetrahedralised twice, with the defaults (perturb,
// exude) and with lloyd, perturb only (`dec tetrahedralize --optimize
// lloyd,perturb`); volume meshes come without weights: circumcentric only.

#include <dec/cgal/tetrahedralize.hpp>
#include <dec/geometry.hpp>
#include <dec/io/mesh_io.hpp>

#include "bench_support.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

using dec::Index;

void row(const std::string& mesh, const std::string& route, const dec::Geometry& G) {
  const dec::SimplicialComplex& K = G.complex();
  std::printf("| %s | %s | %d / %d |", mesh.c_str(), route.c_str(), K.num_simplices(0), K.num_simplices(3));
  std::vector<dec::StarSigns> signs;
  for (int k = 0; k <= 3; ++k) signs.push_back(dec::star_signs(G, k));
  for (const dec::StarSigns& s : signs) std::printf(" %d+%d |", s.negative_interior, s.zero_interior);
  for (const dec::StarSigns& s : signs) std::printf(" %d+%d |", s.negative_boundary, s.zero_boundary);
  std::printf("\n");
  std::fflush(stdout);
}

std::string base_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// The table of every mesh on the command line.
void table(int argc, char** argv) {
  std::printf("| mesh | duals | vertices / tets | interior ⋆0 | ⋆1 | ⋆2 | ⋆3 | boundary ⋆0 | ⋆1 | ⋆2 | ⋆3 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool volumes = false;
  for (int a = 1; a < argc; ++a) {
    const std::string path = argv[a];
    if (path == "--") {
      volumes = true;
      continue;
    }
    const dec::Mesh input = dec::io::read_mesh(path);
    if (volumes) {
      const dec::SimplicialComplex K = input.complex();
      row(base_name(path), "circumcentric", dec::Geometry(K));
      continue;
    }
    for (const bool lloyd : {false, true}) {
      dec::cgal::MeshingOptions options;
      if (lloyd) options.lloyd.enabled = true, options.perturb.enabled = true, options.exude.enabled = false;
      dec::cgal::MeshingStatistics stats;
      const dec::Mesh mesh = dec::cgal::tetrahedralize(input, options, &stats);
      const dec::SimplicialComplex K = mesh.complex();
      const std::string name = base_name(path) + (lloyd ? " lloyd,perturb" : " defaults");
      Index nonzero = 0;
      for (Index v = 0; v < stats.vertex_weights.size(); ++v) nonzero += stats.vertex_weights[v] != 0;
      std::fprintf(stderr, "%s: %d of %d weights nonzero, in [%g, %g] (size %g); %zu warnings\n", name.c_str(),
                   nonzero, static_cast<int>(stats.vertex_weights.size()), stats.vertex_weights.minCoeff(),
                   stats.vertex_weights.maxCoeff(), stats.options.size, stats.warnings.size());
      row(name, "circumcentric", dec::Geometry(K));
      dec::GeometryOptions weighted;
      weighted.vertex_weights = stats.vertex_weights;
      row(name, "power (Mesh_3 weights)", dec::Geometry(K, weighted));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_weighted_duals SURFACE... [-- VOLUME.mesh...]");
  if (args.count() == 0) {
    std::fprintf(stderr, "usage: bench_weighted_duals SURFACE... [-- VOLUME.mesh...]\n");
    return 2;
  }
  try {
    table(argc, argv);
  } catch (const std::exception& e) {  // an unreadable mesh, a surface Mesh_3 refuses
    std::fprintf(stderr, "bench_weighted_duals: error: %s\n", e.what());
    return 1;
  }
}
