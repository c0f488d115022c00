// Every demo on every mesh users bring: the sample meshes in meshes/ and the
// real scans and models of DEC_REAL_MESHES (when that folder is here), with
// default options, as a new user runs them. Each run must return a result
// whose checks pass, or — where the demo does not apply (a closed surface
// has no boundary for poisson, no wall for a cavity) — refuse in one line
// saying why. Closed real surfaces are also tetrahedralised (CGAL) and the
// volume demos run on the result.
//
// The spectral harmonic bases on the largest real mesh (ogre, 124k
// triangles: about a minute of Lanczos runs) are compared with the default
// projected ones in the "slow" build of this suite (test_cli_corpus_large).

#include "cli_support.hpp"
#include "vtu_support.hpp"

#include <dec/version.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace dec::test {
namespace {

using nlohmann::json;

struct MeshFile {
  std::string path;
  bool closed = false;  // no boundary
  bool large = false;   // its spectral hodge run belongs to the slow suite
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

// -o OUT.vtu: the file holds the fields the JSON document lists, one value
// per point (degree 0), cell (degree n) or k-simplex (OUT.k-forms.vtu), all
// finite; returns the main file and the k-form files by degree.
std::map<int, VtuFile> read_output(const json& doc, const std::string& out, int n) {
  std::map<int, VtuFile> files;
  const json output = at(doc, "/output");
  if (!output.is_object()) return files;
  files[0] = read_vtu(out);
  for (const json& f : at(output, "/fields")) {
    const int k = f["degree"].get<int>();
    const std::string name = f["name"].get<std::string>();
    if (k > 0 && k < n && !files.count(k)) files[k] = read_vtu(vtu_form_path(out, k));
    const VtuFile& file = files[k > 0 && k < n ? k : 0];
    const auto& arrays = k == 0 ? file.point_data : file.cell_data;
    const auto found = arrays.find(name);
    if (found == arrays.end()) {
      ADD_FAILURE() << out << ": no " << name << " (degree " << k << ")";
      continue;
    }
    EXPECT_EQ(static_cast<long long>(found->second.size()), k == 0 ? file.points : file.cells) << name;
    bool finite = true;
    for (double v : found->second) finite = finite && std::isfinite(v);
    EXPECT_TRUE(finite) << name;
  }
  return files;
}

// Poisson with -o: u, and where the solution is known u_exact and an error
// field that is their difference, no larger than the run's max error.
void check_poisson_output(const std::string& path) {
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_poisson.vtu");
  const json doc = run_json({"harmonic", "poisson", path, "--json", "--quiet", "-o", out});
  std::map<int, VtuFile> files = read_output(doc, out, 2);
  ASSERT_EQ(files.size(), 1u);
  const auto& p = files[0].point_data;
  ASSERT_EQ(p.count("u"), 1u);
  if (p.count("u_exact")) {
    double worst = 0, largest = 0;
    for (std::size_t v = 0; v < p.at("u").size(); ++v) {
      if (std::isnan(p.at("u")[v])) continue;  // a row no simplex uses
      worst = std::max(worst, std::abs(p.at("u")[v] - p.at("u_exact")[v] - p.at("error")[v]));
      largest = std::max(largest, std::abs(p.at("error")[v]));
    }
    EXPECT_LE(worst, 1e-12 * std::max(1.0, largest));
    EXPECT_LE(largest, at(doc, "/runs/0/error/max").get<double>() * (1 + 1e-12));
  }
  std::filesystem::remove(out);
}

// Spectrum: exactly b0 zero eigenvalues then a gap, on the inner product
// the demo reports.
void check_spectrum(const std::string& path) {
  SCOPED_TRACE(path);
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_spectrum.vtu");
  const json doc = run_json({"harmonic", "spectrum", path, "--json", "--quiet", "-o", out});
  expect_passed(doc, path);
  std::map<int, VtuFile> files = read_output(doc, out, 2);
  ASSERT_EQ(files.size(), 1u);
  for (int i = 0; i < at(doc, "/modes").get<int>(); ++i)
    EXPECT_EQ(files[0].point_data.count("mode_" + std::to_string(i)), 1u) << i;
  std::filesystem::remove(out);
  const json spectrum = at(doc, "/spectra/0");
  EXPECT_TRUE(at(spectrum, "/inner_product").is_string());
  EXPECT_GE(at(spectrum, "/betti0").get<int>(), 1);
  EXPECT_LE(at(spectrum, "/kernel_gap").get<double>(), 1e-8);
}

// Hodge: the counts are the exact Betti numbers (natural) and relative ones
// (dirichlet), the decomposition reconstructs ω with W-orthogonal parts.
json check_hodge(const std::string& path) {
  SCOPED_TRACE(path);
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_hodge.vtu");
  const json doc = run_json({"harmonic", "hodge", path, "--json", "--quiet", "-o", out});
  expect_passed(doc, path);
  if (!doc.is_object()) return doc;
  // The parts read back sum to ω on every edge (the 1-form file), to
  // round-off of ω's size; the cell vectors are there.
  std::map<int, VtuFile> files = read_output(doc, out, static_cast<int>(at(doc, "/levels/0/harmonic_forms").size()) - 1);
  EXPECT_EQ(files.count(1), 1u);
  const auto& edges = files[1].cell_data;
  EXPECT_EQ(edges.count("omega"), 1u);
  if (!edges.count("omega")) return doc;
  double worst = 0, size = 0;
  for (std::size_t e = 0; e < edges.at("omega").size(); ++e) {
    const double w = edges.at("omega")[e];
    worst = std::max(worst, std::abs(w - edges.at("exact")[e] - edges.at("coexact")[e] - edges.at("harmonic")[e]));
    size = std::max(size, std::abs(w));
  }
  EXPECT_LE(worst, 1e-9 * size);
  EXPECT_EQ(files[0].cell_data.count("omega_x"), 1u);
  for (const std::string& f : {out, vtu_form_path(out, 1), vtu_form_path(out, 2), out.substr(0, out.size() - 4) + ".vtm"})
    std::filesystem::remove(f);
  const json level = at(doc, "/levels/0");
  for (const json& degree : at(level, "/harmonic_forms")) {
    EXPECT_EQ(at(degree, "/natural/count"), at(degree, "/betti")) << degree.dump();
    EXPECT_EQ(at(degree, "/dirichlet/count"), at(degree, "/relative_betti")) << degree.dump();
    EXPECT_EQ(at(degree, "/natural/reliable"), true) << degree.dump();
  }
  EXPECT_LE(at(level, "/decomposition/reconstruction_error").get<double>(), 1e-8);
  return doc;
}

// Maxwell's -o/--vtu: every field the JSON lists ({vtu: {files, fields}})
// is in its file with a value per cell (degree n) or edge (the 1-form
// file), all finite; returns the files read, the main one first.
std::vector<VtuFile> read_maxwell_output(const json& doc, const std::string& out) {
  std::vector<VtuFile> files;
  const json vtu = at(doc, "/output/vtu");
  EXPECT_TRUE(vtu.is_object()) << doc.dump().substr(0, 400);
  if (!vtu.is_object()) return files;
  files.push_back(read_vtu(out));
  files.push_back(read_vtu(vtu_form_path(out, 1)));
  for (const json& f : at(vtu, "/fields")) {
    const std::string name = f["name"].get<std::string>();
    const VtuFile& file = files[f["degree"].get<int>() == 1 ? 1 : 0];
    const auto found = file.cell_data.find(name);
    if (found == file.cell_data.end()) {
      ADD_FAILURE() << out << ": no " << name;
      continue;
    }
    EXPECT_EQ(static_cast<long long>(found->second.size()), file.cells) << name;
    bool finite = true;
    for (double v : found->second) finite = finite && std::isfinite(v);
    EXPECT_TRUE(finite) << name;
  }
  for (const json& path : at(vtu, "/files")) std::filesystem::remove(path.get<std::string>());
  return files;
}

// The cavity with -o: passes its checks, and writes |E| of every mode.
void check_cavity(const std::string& path) {
  SCOPED_TRACE(path);
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_cavity.vtu");
  const json doc = run_json({"maxwell", "cavity", path, "--json", "--quiet", "-o", out});
  expect_passed(doc, path);
  EXPECT_TRUE(at(doc, "/spectra/0/inner_product").is_string());
  const std::vector<VtuFile> files = read_maxwell_output(doc, out);
  if (files.empty()) return;
  int modes = 0;
  for (const auto& [name, values] : files[0].cell_data) modes += name.size() > 6 && name.substr(name.size() - 6) == "_abs_E";
  EXPECT_EQ(modes, at(doc, "/modes").get<int>());
}

// The leapfrog with --vtu, a short run: energy conserved, frequencies
// found, E read back. A run too short to tell the modes apart is refused
// (its frequency check could not fail); then it runs 15 times longer.
void check_pulse(const std::string& path) {
  SCOPED_TRACE(path);
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_pulse.vtu");
  std::vector<std::string> args{"maxwell", "pulse", path, "--json", "--quiet", "--steps", "2000", "--vtu", out};
  Result r = run(args);
  const auto too_short = [](const Result& x) { return x.status != 0 && x.err.find("could not fail") != std::string::npos; };
  if (too_short(r)) {
    args[6] = "30000";
    r = run(args);
  }
  if (too_short(r)) {
    // Modes closer than 30,000 steps resolve (a finely tetrahedralised
    // scan: a small Δt): the refusal is the right answer, one line that
    // names --steps, and nothing is written.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("--steps 30000"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    return;
  }
  const json doc = json_of(args, r);
  expect_passed(doc, path);
  const std::vector<VtuFile> files = read_maxwell_output(doc, out);
  if (!files.empty()) EXPECT_EQ(files[0].cell_data.count("abs_E"), 1u);
}

// Laplace with -o on a mesh with boundary: two boundary loops (surfaces)
// or boundary surfaces (volumes) held at 0 and 1 where there are two or
// more — u read back stays in [0, 1] up to round-off where the stiffness
// is an M-matrix (surfaces: automatic's intrinsic Delaunay weights are
// ≥ 0) — else the whole boundary at 1, whose solution is u ≡ 1 exactly
// (the constants span the stiffness's kernel) on every mesh.
void check_laplace(const std::string& path, bool surface) {
  SCOPED_TRACE(path);
  const json info = run_json({"info", path, "--json", "--topology-only"});
  const std::size_t loops = at(info, "/boundary_loops").size();
  ASSERT_GE(loops, 1u);
  const std::string out = temp_path("corpus_" + std::to_string(::getpid()) + "_laplace.vtu");
  std::vector<std::string> args{"harmonic", "laplace", path, "--json", "--quiet", "-o", out};
  for (const char* part : loops >= 2 ? std::vector<const char*>{"loop:0=0", "loop:1=1"} : std::vector<const char*>{"boundary=1"})
    args.insert(args.end(), {"--dirichlet", part});
  const json doc = run_json(args);
  expect_passed(doc, path);
  std::map<int, VtuFile> files = read_output(doc, out, surface ? 2 : 3);
  ASSERT_EQ(files[0].point_data.count("u"), 1u);
  double lo = 1e300, hi = -1e300;
  for (double u : files[0].point_data.at("u")) lo = std::min(lo, u), hi = std::max(hi, u);
  if (loops == 1) {
    EXPECT_NEAR(lo, 1, 1e-10);
    EXPECT_NEAR(hi, 1, 1e-10);
  } else {
    EXPECT_LT(lo, hi);  // the two parts' data are both there
    if (surface) {
      EXPECT_GE(lo, -1e-12);
      EXPECT_LE(hi, 1 + 1e-12);
    }
  }
  std::filesystem::remove(out);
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
  for (const MeshFile& f : surfaces()) {
    // ogre is not a manifold: Lefschetz duality does not apply, and is
    // reported so rather than passed; the other surfaces are orientable
    // manifolds.
    const bool manifold = f.path.find("ogre") == std::string::npos;
    EXPECT_EQ(lefschetz_applicable(check_hodge(f.path)), manifold) << f.path;
  }
  for (const std::string& v : volumes()) check_hodge(v);
}

TEST(CliCorpus, PoissonWithDirichletDataOrMeanZeroOnClosedSurfaces) {
  for (const MeshFile& f : surfaces()) {
    SCOPED_TRACE(f.path);
    if (f.closed) {  // the mean-zero problem
      const json doc = run_json({"harmonic", "poisson", f.path, "--json", "--quiet"});
      expect_passed(doc, f.path);
      EXPECT_NE(at(doc, "/solution").get<std::string>().find("mean(u) = 0"), std::string::npos);
      continue;
    }
    const Result r = run({"harmonic", "poisson", f.path, "--json", "--quiet"});
    if (f.path.find("ogre") != std::string::npos) {  // 39 of its 44 components are closed
      EXPECT_EQ(r.status, 1) << show({"harmonic", "poisson", f.path}, r);
      EXPECT_NE(r.err.find("components have no boundary"), std::string::npos) << r.err;
      continue;
    }
    expect_passed(json_of({"harmonic", "poisson", f.path}, r), f.path);
    check_poisson_output(f.path);
  }
  for (const std::string& v : volumes()) expect_passed(run_json({"harmonic", "poisson", v, "--json", "--quiet"}), v);
}

TEST(CliCorpus, LaplaceOnEveryMeshWithABoundary) {
  for (const MeshFile& f : surfaces()) {
    if (f.closed) continue;
    if (f.path.find("ogre") != std::string::npos) {
      // 39 of its 44 components are closed: no part holds them, and the
      // refusal says so (instead of a solver's failed pivot).
      expect_one_line_error({"harmonic", "laplace", f.path, "--dirichlet", "loop:0=0", "--dirichlet", "loop:1=1"},
                            {"components hold no --dirichlet part", "--component N"});
      continue;
    }
    check_laplace(f.path, true);
  }
  for (const std::string& v : volumes()) check_laplace(v, false);
}

TEST(CliCorpus, CavityAndPulseOnEveryVolumeAndARefusalOnClosedSurfaces) {
  for (const std::string& v : volumes()) check_cavity(v), check_pulse(v);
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
    check_cavity(volume);
    check_pulse(volume);
    check_hodge(volume);
    check_spectrum(volume);
    std::filesystem::remove(volume);
  }
  if (!any) GTEST_SKIP() << "no closed real surface here (" << DEC_REAL_MESHES << "): not applicable";
}
#endif

#else  // the slow build: what the default suite leaves out

TEST(CliCorpusLarge, SpectralHarmonicBasesAgreeWithTheProjectedOnesOnTheLargestRealMeshes) {
  // The Lanczos route (--harmonic-method spectral) on ogre: the same exact
  // counts and a reconstruction as good as the default's projected bases.
  bool any = false;
  for (const MeshFile& f : surfaces())
    if (f.large) {
      any = true;
      SCOPED_TRACE(f.path);
      const json spectral =
          run_json({"harmonic", "hodge", f.path, "--json", "--quiet", "--harmonic-method", "spectral"});
      expect_passed(spectral, f.path);
      const json projected = run_json({"harmonic", "hodge", f.path, "--json", "--quiet"});
      expect_passed(projected, f.path);
      const json a = at(spectral, "/levels/0/harmonic_forms"), b = at(projected, "/levels/0/harmonic_forms");
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        for (const char* bc : {"natural", "dirichlet"}) {
          EXPECT_EQ(a[k][bc]["count"], b[k][bc]["count"]) << k << " " << bc;
          EXPECT_EQ(a[k][bc]["method"], "spectral");
          EXPECT_EQ(b[k][bc]["method"], "projection");
        }
      EXPECT_LE(at(spectral, "/levels/0/decomposition/reconstruction_error").get<double>(), 1e-8);
    }
  if (!any) GTEST_SKIP() << "no large real mesh here: not applicable";
}

#endif

}  // namespace
}  // namespace dec::test
