// `dec maxwell <cavity|pulse>` as a user runs it (docs/maxwell.md,
// docs/cli-json.md): the cavity's checks (Yee exactness on the structured
// grids, inertia, multiplicities, order), the stiff cases (Galerkin on a
// jittered box, the dielectric slab against its semi-analytic modes, the
// hollow ball's harmonic field), the leapfrog's energy and frequencies,
// the refusal of a step above the bound and the stop of a forced one, the
// CSV/SVG/VTU outputs, the demo's cavity section and bad input as one-line
// errors. Small meshes only.

#include "cli_support.hpp"
#include "vtu_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using nlohmann::json;
using namespace dec::test;

constexpr double pi2 = 9.869604401089358;

json run_quiet_json(const std::vector<std::string>& args) {
  const Result r = run(args);
  EXPECT_EQ(r.err, "") << show(args, r);
  return json_of(args, r);
}

void expect_all_checks_passed(const json& doc) {
  EXPECT_EQ(at(doc, "/passed"), true) << doc.dump(1);
  ASSERT_TRUE(at(doc, "/checks").is_array());
  EXPECT_FALSE(doc["checks"].empty());
  for (const json& c : doc["checks"]) EXPECT_EQ(c.value("passed", false), true) << c.dump();
}

int count_checks(const json& doc, const std::string& fragment) {
  int n = 0;
  for (const json& c : doc["checks"])
    if (c.value("name", "").find(fragment) != std::string::npos) ++n;
  return n;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// -o / --vtu of the cavity: every mode of the finest mesh's first solver,
// named by its number and ω² (as in spectra[].modes), with |E|, E_x, E_y,
// E_z per cell (|E| normalised to a maximum of 1) and E on the edges in
// OUT.1-forms.vtu; two modes are different fields, also within a
// multiplet (orthogonal eigenvectors).
void expect_every_mode_in_the_vtu(const json& doc, const std::string& vtu) {
  const json& spectra = doc["spectra"];
  ASSERT_FALSE(spectra.empty());
  const int finest = spectra.back()["level"].get<int>();
  const json* first = nullptr;
  for (const json& s : spectra)
    if (s["level"] == finest && !first) first = &s;
  const json& modes = (*first)["modes"];
  const VtuFile cells = read_vtu(vtu), edges = read_vtu(vtu_form_path(vtu, 1));
  ASSERT_EQ(at(doc, "/output/vtu/files").size(), 3u) << "OUT.vtu, OUT.1-forms.vtu, OUT.vtm";
  ASSERT_EQ(at(doc, "/output/vtu/fields").size(), 5 * modes.size()) << "|E|, E_x, E_y, E_z, edges per mode";
  const std::size_t width = std::to_string(modes.size()).size();
  std::vector<std::vector<double>> edge_fields;
  for (std::size_t k = 0; k < modes.size(); ++k) {
    std::ostringstream prefix;
    prefix << "mode" << std::setw(static_cast<int>(width)) << std::setfill('0') << k + 1 << std::setfill(' ')
           << "_omega2=" << std::setprecision(6) << modes[k]["omega2"].get<double>() << "_";
    SCOPED_TRACE(prefix.str());
    for (const char* name : {"abs_E", "E_x", "E_y", "E_z"}) {
      ASSERT_EQ(cells.cell_data.count(prefix.str() + name), 1u) << name;
      EXPECT_EQ(static_cast<long long>(cells.cell_data.at(prefix.str() + name).size()), cells.cells) << name;
    }
    const std::vector<double>& magnitude = cells.cell_data.at(prefix.str() + "abs_E");
    EXPECT_NEAR(*std::max_element(magnitude.begin(), magnitude.end()), 1.0, 1e-12);
    ASSERT_EQ(edges.cell_data.count(prefix.str() + "E_edges"), 1u);
    edge_fields.push_back(edges.cell_data.at(prefix.str() + "E_edges"));
    EXPECT_EQ(static_cast<long long>(edge_fields.back().size()), edges.cells);
  }
  EXPECT_EQ(cells.cell_data.size(), 4 * modes.size()) << "nothing but the modes";
  for (std::size_t k = 0; k < edge_fields.size(); ++k)
    for (std::size_t l = k + 1; l < edge_fields.size(); ++l) {
      double difference = 0, size = 0;
      for (std::size_t e = 0; e < edge_fields[k].size(); ++e) {
        difference = std::max(difference, std::abs(edge_fields[k][e] - edge_fields[l][e]));
        size = std::max(size, std::abs(edge_fields[k][e]));
      }
      EXPECT_GT(difference, 1e-3 * size) << "modes " << k + 1 << " and " << l + 1 << " are the same field";
    }
}

}  // namespace

TEST(CliMaxwellCavity, CubeIsYeeExactConvergesAtOrderTwoWithTheRightMultiplicities) {
  const json doc = run_quiet_json({"maxwell", "cavity", "--n", "3", "--refine", "2", "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(count_checks(doc, "Yee"), 3);
  EXPECT_EQ(count_checks(doc, "inertia"), 3);
  EXPECT_EQ(count_checks(doc, "multiplicity"), 1);
  EXPECT_EQ(count_checks(doc, "order"), 1);
  ASSERT_EQ(at(doc, "/spectra").size(), 3u);
  const json& finest = doc["spectra"][2];
  ASSERT_EQ(at(finest, "/modes").size(), 11u);
  // 2π² ×3, 3π² ×2, 5π² ×6 against the exact values; the Yee values sit below them.
  const double expected[] = {2, 2, 2, 3, 3, 5, 5, 5, 5, 5, 5};
  for (int i = 0; i < 11; ++i) {
    const json& m = finest["modes"][i];
    EXPECT_NEAR(m["exact"].get<double>(), expected[i] * pi2, 1e-9 * pi2) << m.dump();
    EXPECT_LT(m["omega2"].get<double>(), m["exact"].get<double>()) << m.dump();
    EXPECT_LT(m["relative_error"].get<double>(), 0.02) << m.dump();
    EXPECT_NEAR(m["omega2"].get<double>(), m["yee"].get<double>(), 1e-10 * m["yee"].get<double>());
  }
  EXPECT_EQ(at(finest, "/inertia/passed"), true);
  EXPECT_GT(at(finest, "/removed_edges").get<int>(), 0);
  EXPECT_GT(at(finest, "/condensed_edges").get<int>(), 0);
}

TEST(CliMaxwellCavity, SquareWithEInThePlaneIsYeeExact) {
  const json doc = run_quiet_json({"maxwell", "cavity", "--domain", "square", "--n", "4", "--refine", "2", "--json",
                                   "--quiet"});
  expect_all_checks_passed(doc);
  const json& modes = doc["spectra"].back()["modes"];
  ASSERT_EQ(modes.size(), 8u) << "π² ×2, 2π², 4π² ×2, 5π² ×2, 8π²";
  const double expected[] = {1, 1, 2, 4, 4, 5, 5, 8};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(modes[i]["exact"].get<double>(), expected[i] * pi2, 1e-9 * pi2);
}

TEST(CliMaxwellCavity, SolversAgreeAndTheOutputsAreWritten) {
  const std::string csv = temp_path("cavity.csv"), plot = temp_path("cavity.svg"), vtu = temp_path("mode.vtu"),
                    slice = temp_path("mode-slice.svg");
  const json doc = run_quiet_json({"maxwell", "cavity", "--n", "3", "--refine", "1", "--solver", "all", "--csv", csv,
                                   "--plot", plot, "--vtu", vtu, "--slice", slice, "--json", "--quiet"});
  expect_all_checks_passed(doc);
  ASSERT_EQ(at(doc, "/runs").size(), 6u) << "2 levels × cholmod, umfpack, ldlt";
  const json& spectra = doc["spectra"];
  for (std::size_t s = 0; s < spectra.size(); ++s)
    for (std::size_t i = 0; i < 11; ++i) {
      const double reference = spectra[s - s % 3]["modes"][i]["omega2"].get<double>();
      EXPECT_NEAR(spectra[s]["modes"][i]["omega2"].get<double>(), reference, 1e-9 * reference);
    }
  const std::string table = read_file(csv);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 7) << table;
  EXPECT_NE(read_file(plot).find("<svg"), std::string::npos);
  const std::string mode = read_file(vtu);
  EXPECT_NE(mode.find("abs_E"), std::string::npos);
  EXPECT_NE(mode.find("E_z"), std::string::npos);
  expect_every_mode_in_the_vtu(doc, vtu);
  const std::string picture = read_file(slice);
  EXPECT_NE(picture.find("<svg"), std::string::npos);
  EXPECT_NE(picture.find("|E|"), std::string::npos);
}

TEST(CliMaxwellPulse, ARunTooShortToSeparateAnyModesIsRefused) {
  // 64 steps: a resolution coarser than every gap between the 11 modes, so
  // "1 of 1 groups matched" could not fail; it is refused before stepping.
  expect_one_line_error({"maxwell", "pulse", "--steps", "64", "--quiet"},
                        {"--steps 64", "merges all 11 modes into one group", "could not fail"});
}

TEST(CliMaxwellCavity, NegativeStarsBreakTheDiagonalStarAndGalerkinConverges) {
  expect_one_line_error({"maxwell", "cavity", "--n", "4", "--refine", "0", "--jitter", "0.3", "--star", "diagonal", "--quiet"},
                        {"jittered 0.3", "negative ⋆1", "not positive definite", "--star galerkin"});
  const json doc = run_quiet_json({"maxwell", "cavity", "--n", "3", "--refine", "2", "--jitter", "0.3", "--star",
                                   "galerkin", "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/spectra/2/condensed_edges"), 0);
  // The default (automatic) sees the negative ⋆1 and takes the Whitney mass.
  const json automatic = run_quiet_json({"maxwell", "cavity", "--n", "3", "--refine", "1", "--jitter", "0.3", "--json",
                                         "--quiet"});
  expect_all_checks_passed(automatic);
  EXPECT_EQ(at(automatic, "/star"), "automatic");
  EXPECT_EQ(at(automatic, "/spectra/1/inner_product"), "galerkin");
  // ... and keeps the diagonal star where it is nonnegative.
  const json box = run_quiet_json({"maxwell", "cavity", "--n", "4", "--refine", "0", "--json", "--quiet"});
  EXPECT_EQ(at(box, "/spectra/0/inner_product"), "diagonal");
}

TEST(CliMaxwellCavity, DielectricSlabOfContrast1e4MatchesItsSemiAnalyticModes) {
  const json doc = run_quiet_json({"maxwell", "cavity", "--material", "slab", "--permittivity", "1e4", "--n", "4",
                                   "--refine", "1", "--json", "--quiet"});
  EXPECT_EQ(at(doc, "/passed"), true) << doc.dump(1);
  EXPECT_NE(at(doc, "/reference").get<std::string>().find("slab"), std::string::npos);
  const json& runs = doc["runs"];
  ASSERT_EQ(runs.size(), 2u);
  const double coarse = runs[0]["error"]["relative_max"].get<double>(), fine = runs[1]["error"]["relative_max"].get<double>();
  EXPECT_LT(fine, 0.06);
  EXPECT_GT(coarse / fine, 3.0) << "second order: about 4";
  // The lowest modes live in the dielectric: ω² about 1e-4 of the empty cube's.
  EXPECT_LT(doc["spectra"][1]["modes"][0]["omega2"].get<double>(), 2 * pi2 * 1e-3);
}

TEST(CliMaxwellCavity, HollowBallHasOneHarmonicFieldKeptOutOfTheSpectrum) {
  const std::string ball = std::string(DEC_SOURCE_DIR) + "/meshes/hollow-ball-lloyd.mesh";
  const json doc = run_quiet_json({"maxwell", "cavity", ball, "--modes", "6", "--json", "--quiet"});
  expect_all_checks_passed(doc);
  const json& s = doc["spectra"][0];
  EXPECT_EQ(at(s, "/harmonic_fields"), 1);
  EXPECT_EQ(at(s, "/inertia/null_space").get<int>(), at(s, "/null_space").get<int>());
  EXPECT_GT(s["modes"][0]["omega2"].get<double>(), 1.0) << "no zero mode reported";
}

TEST(CliMaxwellPulse, EnergyIsConservedAndTheProbeShowsTheDispersionCorrectedFrequencies) {
  const std::string probe = temp_path("probe.csv");
  const json doc = run_quiet_json({"maxwell", "pulse", "--n", "3", "--steps", "20000", "--dt-fraction", "0.9,0.3",
                                   "--probe-csv", probe, "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/stability/0/certificate"), "inertia");
  const double bound = doc["stability"][0]["lambda_max_upper_bound"].get<double>();
  const double ritz = doc["stability"][0]["ritz_value"].get<double>();
  EXPECT_GE(bound, ritz);
  EXPECT_LE(bound, ritz * (1 + 1e-6));
  ASSERT_EQ(at(doc, "/leapfrog").size(), 2u);
  for (const json& run : doc["leapfrog"]) {
    EXPECT_LE(run["staggered_energy_drift"].get<double>(), 1e-10) << run.dump();
    EXPECT_GT(run["naive_energy_oscillation"].get<double>(), 1e-3) << run.dump();
    for (const json& f : run["frequencies"])
      EXPECT_LE(f["mismatch"].get<double>(), run["resolution"].get<double>()) << f.dump();
  }
  // The smaller step is closer to the continuum: the dispersion shift shrinks.
  const json& f_big = doc["leapfrog"][0]["frequencies"][0];
  const json& f_small = doc["leapfrog"][1]["frequencies"][0];
  EXPECT_GT(f_big["leapfrog_predicted"].get<double>() - f_big["omega_h"].get<double>(),
            f_small["leapfrog_predicted"].get<double>() - f_small["omega_h"].get<double>());
  const std::string signal = read_file(probe);
  // Both steps run for the same simulated time: 20000 · 0.9/0.3 steps at 0.3 dt_max.
  EXPECT_EQ(at(doc, "/leapfrog/0/steps"), 20000);
  EXPECT_EQ(at(doc, "/leapfrog/1/steps"), 60000);
  EXPECT_EQ(std::count(signal.begin(), signal.end(), '\n'), 60001) << "header and one row per step of the last run";
}

// More threads than the machine has are capped, and the run says so (256
// threads on 2 cores waited on each other for over a minute).
TEST(CliMaxwellPulse, MoreThreadsThanTheMachineHasAreCappedAndSaid) {
  const unsigned hardware = std::thread::hardware_concurrency();
  if (hardware == 0 || hardware >= 256) GTEST_SKIP() << "not applicable: " << hardware << " hardware threads";
  const json doc = run_quiet_json({"maxwell", "pulse", "--n", "3", "--steps", "2000", "--threads", "256", "--json",
                                   "--quiet"});
  ASSERT_TRUE(doc.is_object());
  ASSERT_EQ(at(doc, "/warnings").size(), 1u);
  EXPECT_NE(at(doc, "/warnings/0").get<std::string>().find("using " + std::to_string(hardware)), std::string::npos)
      << at(doc, "/warnings/0");
  const Result r = run({"maxwell", "pulse", "--n", "3", "--steps", "2000", "--threads", "256", "--quiet"});
  EXPECT_NE(r.err.find("dec: warning: --threads 256"), std::string::npos) << r.err;
}

TEST(CliMaxwellPulse, ACurrentSourceExcitesTheSameFrequencies) {
  const json doc = run_quiet_json({"maxwell", "pulse", "--n", "4", "--excitation", "current", "--steps", "20000",
                                   "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/leapfrog/0/excitation"), "current");
  EXPECT_LE(at(doc, "/leapfrog/0/staggered_energy_drift").get<double>(), 1e-10);
  // On box(12) the source lasts 8τ ≈ 80 steps of 0.9 dt_max.
  expect_one_line_error({"maxwell", "pulse", "--n", "12", "--excitation", "current", "--steps", "64", "--quiet"},
                        {"--steps 64", "current source"});
}

// μ scales ⋆2(1/μ), so λ_max by 1/μ and the bound by √μ.
TEST(CliMaxwellPulse, PermeabilityEntersTheStabilityBound) {
  const json vacuum = run_quiet_json({"maxwell", "pulse", "--n", "3", "--steps", "2000", "--json", "--quiet"});
  const json mu4 = run_quiet_json({"maxwell", "pulse", "--n", "3", "--steps", "2000", "--permeability", "4", "--json",
                                   "--quiet"});
  expect_all_checks_passed(mu4);
  const double dt1 = at(vacuum, "/stability/0/dt_max").get<double>(), dt4 = at(mu4, "/stability/0/dt_max").get<double>();
  EXPECT_NEAR(dt4, 2 * dt1, 1e-9 * dt1);
}

TEST(CliMaxwellPulse, TwoThreadsGiveTheSameRun) {
  const std::vector<std::string> args{"maxwell", "pulse", "--n", "3", "--steps", "5000", "--json", "--quiet"};
  std::vector<std::string> threaded = args;
  threaded.insert(threaded.end(), {"--threads", "2"});
  const json one = run_quiet_json(args), two = run_quiet_json(threaded);
  EXPECT_EQ(at(one, "/leapfrog/0/frequencies"), at(two, "/leapfrog/0/frequencies"));
  EXPECT_EQ(at(one, "/leapfrog/0/staggered_energy_drift"), at(two, "/leapfrog/0/staggered_energy_drift"));
}

TEST(CliMaxwellPulse, AStepAboveTheBoundIsRefusedOrStopped) {
  expect_one_line_error({"maxwell", "pulse", "--n", "3", "--dt-fraction", "1.01", "--quiet"},
                        {"--dt-fraction 1.01", "dt_max", "--force"});
  const std::vector<std::string> args{"maxwell", "pulse", "--n", "3", "--dt-fraction", "1.01", "--force", "--json",
                                      "--quiet"};
  const Result r = run(args);
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_NE(r.err.find("grew"), std::string::npos) << show(args, r);
  const json doc = json::parse(r.out);
  EXPECT_EQ(at(doc, "/passed"), false);
  EXPECT_EQ(at(doc, "/leapfrog/0/status"), "unstable");
  EXPECT_LT(at(doc, "/leapfrog/0/steps").get<long long>(), 100000) << "stopped early";
}

TEST(CliMaxwellErrors, BadInputIsAOneLineError) {
  const std::string sphere = std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj";
  expect_one_line_error({"maxwell", "cavity", sphere}, {"no boundary", "wall"});
  expect_one_line_error({"maxwell", "cavity", "--material", "uniform", "--permittivity", "-2"},
                        {"--permittivity -2", "positive"});
  expect_one_line_error({"maxwell", "cavity", "--permeability", "0"}, {"--permeability 0", "positive"});
  expect_one_line_error({"maxwell", "cavity", "--n", "2", "--refine", "0", "--modes", "40"},
                        {"--modes 40", "nonzero cavity modes"});
  expect_one_line_error({"maxwell", "pulse", "--n", "2", "--dt-fraction", "0"}, {"--dt-fraction 0"});
  expect_one_line_error({"maxwell", "cavity", "--domain", "square", "--split", "ex42"}, {"--split ex42"});
}

TEST(CliMaxwellDemo, DemoHasACavitySection) {
  const json doc = run_quiet_json({"demo", "--json"});
  EXPECT_EQ(at(doc, "/passed"), true) << doc.dump(1);
  EXPECT_EQ(at(doc, "/cavity/problem"), "cavity");
  ASSERT_EQ(at(doc, "/cavity/modes").size(), 11u);
  ASSERT_EQ(at(doc, "/cavity_checks").size(), 2u);
  for (const json& c : doc["cavity_checks"]) EXPECT_EQ(c.value("passed", false), true) << c.dump();
  // A small demo box: the cavity section starts at 8 cells per side.
  const json small = run_quiet_json({"demo", "--n", "2", "--split", "kuhn", "--json"});
  EXPECT_EQ(at(small, "/passed"), true) << small.dump(1);
  EXPECT_EQ(at(small, "/cavity/mesh"), "box(n=8, kuhn)");
}

TEST(CliMaxwellHelp, EverySubcommandHasHelpWithItsOptions) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected{
      {"cavity", {"--modes", "--refine", "--solver", "--star", "--material", "--permittivity", "--vtu", "--slice",
                  "--residual-plot", "--ascii"}},
      {"pulse", {"--dt-fraction", "--steps", "--force", "--probe-csv", "--excitation", "--threads"}},
  };
  for (const auto& [name, options] : expected) {
    const std::vector<std::string> args{"maxwell", name, "--help"};
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << show(args, r);
    for (const std::string& o : options) EXPECT_NE(r.out.find(o), std::string::npos) << o << "\n" << r.out;
  }
}
