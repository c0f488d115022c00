// Every demo on every mesh users bring: the sample meshes in meshes/ and the
// real scans and models of DEC_REAL_MESHES (when that folder is here), with
// default options, as a new user runs them. Each run must return a result
// whose checks pass, or — where the demo does not apply (a closed surface
// has no boundary for poisson, no wall for a cavity) — refuse in one line
// saying why. Closed real surfaces are also tetrahedralised (CGAL) and the
// volume demos run on the result.
//
// The hodge demo on the largest real mesh (ogre, 124k triangles) runs in
// the "slow" build of this suite (test_cli_corpus_large).

#include "cli_support.hpp"

#include <dec/version.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace dec::test {
namespace {

using nlohmann::json;

struct MeshFile {
  std::string path;
  bool closed = false;  // no boundary
  bool large = false;   // its hodge run belongs to the slow suite
  bool real = false;    // from DEC_REAL_MESHES
};

std::vector<MeshFile> surfaces() {
  const std::string m = std::string(DEC_SOURCE_DIR) + "/meshes/";
  std::vector<MeshFile> files = {{m + "sphere.obj", true}, {m + "torus.ply", true}, {m + "disk.off", false}};
  const std::string real = DEC_REAL_MESHES;
  for (const auto& [name, closed, large] : {std::tuple{"alligator.obj", false, false}, {"beetle-alt.obj", false, false},
                                            {"cheburashka.obj", true, false}, {"ogre.obj", false, true},
                                            {"woody.obj", false, false}}) {
    const std::string path = real + "/" + name;
    if (std::filesystem::exists(path)) files.push_back({path, closed, large, true});
  }
  return files;
}

std::vector<std::string> volumes() {
  const std::string m = std::string(DEC_SOURCE_DIR) + "/meshes/";
  return {m + "cube.mesh",  m + "ball.mesh",        m + "solid-torus.mesh",
          m + "hollow-ball.mesh", m + "solid-torus-lloyd.mesh", m + "hollow-ball-lloyd.mesh"};
}

void expect_passed(const json& doc, const std::string& what) {
  ASSERT_TRUE(doc.is_object()) << what;
  EXPECT_EQ(at(doc, "/passed"), true) << what << "\n" << at(doc, "/checks").dump(1);
}

// Spectrum: exactly b0 zero eigenvalues then a gap, on the inner product
// the demo reports.
void check_spectrum(const std::string& path) {
  SCOPED_TRACE(path);
  const json doc = run_json({"harmonic", "spectrum", path, "--json", "--quiet"});
  expect_passed(doc, path);
  const json spectrum = at(doc, "/spectra/0");
  EXPECT_TRUE(at(spectrum, "/inner_product").is_string());
  EXPECT_GE(at(spectrum, "/betti0").get<int>(), 1);
  EXPECT_LE(at(spectrum, "/kernel_gap").get<double>(), 1e-8);
}

// Hodge: the counts are the exact Betti numbers (natural) and relative ones
// (dirichlet), the decomposition reconstructs ω with W-orthogonal parts.
json check_hodge(const std::string& path) {
  SCOPED_TRACE(path);
  const json doc = run_json({"harmonic", "hodge", path, "--json", "--quiet"});
  expect_passed(doc, path);
  if (!doc.is_object()) return doc;
  const json level = at(doc, "/levels/0");
  for (const json& degree : at(level, "/harmonic_forms")) {
    EXPECT_EQ(at(degree, "/natural/count"), at(degree, "/betti")) << degree.dump();
    EXPECT_EQ(at(degree, "/dirichlet/count"), at(degree, "/relative_betti")) << degree.dump();
    EXPECT_EQ(at(degree, "/natural/reliable"), true) << degree.dump();
  }
  EXPECT_LE(at(level, "/decomposition/reconstruction_error").get<double>(), 1e-8);
  return doc;
}

// The Lefschetz check of a hodge run: applicable (and then passed), or not.
bool lefschetz_applicable(const json& doc) {
  for (const json& c : at(doc, "/checks"))
    if (c.value("name", "").find("Lefschetz") != std::string::npos) return c.value("applicable", true);
  ADD_FAILURE() << "no Lefschetz check";
  return false;
}

#ifndef DEC_CORPUS_LARGE

TEST(CliCorpus, SpectrumOnEverySurfaceAndVolume) {
  for (const MeshFile& f : surfaces()) check_spectrum(f.path);
  for (const std::string& v : volumes()) check_spectrum(v);
}

TEST(CliCorpus, HodgeOnEverySurfaceAndVolume) {
  for (const MeshFile& f : surfaces())
    if (!f.large) EXPECT_TRUE(lefschetz_applicable(check_hodge(f.path))) << f.path;  // orientable surfaces
  for (const std::string& v : volumes()) check_hodge(v);
}

TEST(CliCorpus, PoissonWhereThereIsABoundaryAndARefusalWhereNot) {
  for (const MeshFile& f : surfaces()) {
    SCOPED_TRACE(f.path);
    if (f.closed) {
      expect_one_line_error({"harmonic", "poisson", f.path, "--quiet"}, {"no boundary"});
      continue;
    }
    const Result r = run({"harmonic", "poisson", f.path, "--json", "--quiet"});
    if (f.path.find("ogre") != std::string::npos) {  // 39 of its 44 components are closed
      EXPECT_EQ(r.status, 1) << show({"harmonic", "poisson", f.path}, r);
      EXPECT_NE(r.err.find("components have no boundary"), std::string::npos) << r.err;
      continue;
    }
    expect_passed(json_of({"harmonic", "poisson", f.path}, r), f.path);
  }
  for (const std::string& v : volumes()) expect_passed(run_json({"harmonic", "poisson", v, "--json", "--quiet"}), v);
}

TEST(CliCorpus, CavityOnEveryVolumeAndARefusalOnClosedSurfaces) {
  for (const std::string& v : volumes()) {
    SCOPED_TRACE(v);
    const json doc = run_json({"maxwell", "cavity", v, "--json", "--quiet"});
    expect_passed(doc, v);
    EXPECT_TRUE(at(doc, "/spectra/0/inner_product").is_string());
  }
  for (const MeshFile& f : surfaces())
    if (f.closed) expect_one_line_error({"maxwell", "cavity", f.path, "--quiet"}, {"no boundary"});
}

#if DEC_WITH_CGAL
TEST(CliCorpus, ClosedRealSurfacesTetrahedralisedRunTheVolumeDemos) {
  bool any = false;
  for (const MeshFile& f : surfaces()) {
    if (!f.closed || !f.real) continue;
    any = true;
    SCOPED_TRACE(f.path);
    const std::string volume = temp_path("corpus_" + std::filesystem::path(f.path).stem().string() + ".mesh");
    ASSERT_TRUE(run_json({"tetrahedralize", f.path, "-o", volume, "--json"}).is_object());
    // The volume's boundary has the surface's topology (checked exactly by
    // tetrahedralize; here against the surface's own count).
    const json surface_info = run_json({"info", f.path, "--json", "--topology-only"});
    const json volume_info = run_json({"info", volume, "--json", "--topology-only"});
    EXPECT_EQ(at(volume_info, "/complex/euler_characteristic"), 1) << volume_info.dump();  // a ball
    EXPECT_EQ(at(surface_info, "/complex/euler_characteristic"), 2);
    expect_passed(run_json({"maxwell", "cavity", volume, "--json", "--quiet"}), volume);
    check_hodge(volume);
    check_spectrum(volume);
    std::filesystem::remove(volume);
  }
  if (!any) GTEST_SKIP() << "no closed real surface here (" << DEC_REAL_MESHES << "): not applicable";
}
#endif

#else  // the slow build: what the default suite leaves out

TEST(CliCorpusLarge, HodgeOnTheLargestRealMeshes) {
  bool any = false;
  for (const MeshFile& f : surfaces())
    if (f.large) {
      any = true;
      // ogre is not a manifold: Lefschetz duality does not apply, and is
      // reported so rather than passed.
      EXPECT_FALSE(lefschetz_applicable(check_hodge(f.path)));
    }
  if (!any) GTEST_SKIP() << "no large real mesh here: not applicable";
}

#endif

}  // namespace
}  // namespace dec::test
