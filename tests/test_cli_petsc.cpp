// The demos' PETSc solvers under mpirun (labels cli, mpi): `dec harmonic
// poisson --solver petsc-amg|petsc-jacobi`, `dec harmonic spectrum
// --solver slepc` and `dec maxwell cavity --backend petsc`. On 1 and 2
// ranks they give the serial solvers' errors and eigenvalues at every
// level, rank 0 alone prints (one JSON document), and what the PETSc
// solvers do not support is refused in one line.

#include "cli_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

using dec::test::at;
using dec::test::json_of;
using dec::test::run;
using nlohmann::json;

std::vector<std::string> under_mpirun(int ranks, std::vector<std::string> args) {
  std::vector<std::string> all{"-n", std::to_string(ranks), "--oversubscribe", DEC_PROGRAM};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

class PetscCli : public ::testing::Test {
 protected:
  void SetUp() override {  // OpenMPI refuses root unless told
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
};

TEST_F(PetscCli, PoissonOnOneAndTwoRanksMatchesTheSerialSolve) {
  for (int ranks : {1, 2}) {
    const auto args = under_mpirun(
        ranks, {"harmonic", "poisson", "--solver", "petsc-amg,cholmod,petsc-jacobi", "--refine", "2", "--json"});
    const json doc = json_of(args, run(args));  // one document: rank 0 alone prints
    EXPECT_EQ(at(doc, "/passed"), true) << doc.dump();
    std::map<std::pair<int, std::string>, double> error;
    std::map<int, int> amg_iterations;
    for (const json& r : at(doc, "/runs")) {
      const std::string solver = r.at("solver");
      error[{r.at("level").get<int>(), solver.substr(0, solver.find(' '))}] = r.at("error").at("relative_l2");
      if (solver.rfind("petsc-amg", 0) == 0) amg_iterations[r.at("level")] = r.at("iterations");
      if (ranks == 2 && solver.rfind("petsc", 0) == 0) EXPECT_NE(solver.find(" x2"), std::string::npos) << solver;
    }
    for (int level = 0; level <= 2; ++level) {
      const double serial = error.at({level, "cholmod"});
      EXPECT_NEAR(error.at({level, "petsc-amg"}), serial, 1e-8 * serial) << ranks << " ranks, level " << level;
      EXPECT_NEAR(error.at({level, "petsc-jacobi"}), serial, 1e-8 * serial) << ranks << " ranks, level " << level;
      EXPECT_LE(amg_iterations.at(level), 12) << "BoomerAMG, level " << level;
    }
  }
}

// The eigenvalues of each run of a spectrum or cavity document, by level
// and solver (its name without " xP").
std::map<std::pair<int, std::string>, std::vector<double>> eigenvalues(const json& doc, const char* list,
                                                                       const char* value) {
  std::map<std::pair<int, std::string>, std::vector<double>> all;
  for (const json& s : at(doc, "/spectra")) {
    const std::string solver = s.at("solver");
    std::vector<double>& v = all[{s.at("level").get<int>(), solver.substr(0, solver.find(' '))}];
    for (const json& m : s.at(list)) v.push_back(m.at(value));
  }
  return all;
}

double largest_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double scale = 0, worst = 0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst / scale;
}

// SLEPc's Krylov–Schur (shift-and-invert, MUMPS) beside Spectra's Lanczos
// on CHOLMOD: the same Laplace–Beltrami eigenvalues of the icospheres to
// 1e-10 of the largest, the deflated check passed, on 1 and 2 ranks.
TEST_F(PetscCli, SpectrumWithSlepcMatchesTheSerialEigenvalues) {
  for (int ranks : {1, 2}) {
    const auto args =
        under_mpirun(ranks, {"harmonic", "spectrum", "--solver", "slepc,cholmod", "--refine", "1", "--json"});
    const json doc = json_of(args, run(args));
    EXPECT_EQ(at(doc, "/passed"), true) << doc.dump();
    const auto values = eigenvalues(doc, "eigenvalues", "value");
    for (int level = 0; level <= 1; ++level)
      EXPECT_LT(largest_relative_difference(values.at({level, "slepc"}), values.at({level, "cholmod"})), 1e-10)
          << ranks << " ranks, level " << level;
    for (const json& s : at(doc, "/spectra")) EXPECT_EQ(s.at("verified"), true) << s.dump();
  }
}

// `--backend petsc`: the cavity's resonances by SLEPc with the divergence
// projection and MUMPS's inertia count, against the serial run (Spectra's
// Lanczos, CHOLMOD) — the condensed diagonal star on the Kuhn cube and the
// Galerkin (Nédélec) one on a jittered one — to 1e-10 relative, every
// check passed (Yee's values, the Sylvester count, the divergence).
TEST_F(PetscCli, CavityWithThePetscBackendMatchesTheSerialModes) {
  const std::vector<std::vector<std::string>> cases = {
      {"--refine", "1"}, {"--refine", "0", "--n", "5", "--star", "galerkin", "--jitter", "0.2"}};
  for (const std::vector<std::string>& options : cases) {
    std::vector<std::string> serial_args{"maxwell", "cavity", "--json", "--solver", "cholmod"};
    serial_args.insert(serial_args.end(), options.begin(), options.end());
    const auto serial_run = under_mpirun(1, serial_args);
    const auto serial = eigenvalues(json_of(serial_run, run(serial_run)), "modes", "omega2");
    for (int ranks : {1, 2}) {
      std::vector<std::string> petsc_args{"maxwell", "cavity", "--json", "--backend", "petsc"};
      petsc_args.insert(petsc_args.end(), options.begin(), options.end());
      const auto args = under_mpirun(ranks, petsc_args);
      const json doc = json_of(args, run(args));
      EXPECT_EQ(at(doc, "/passed"), true) << doc.dump();
      const auto values = eigenvalues(doc, "modes", "omega2");
      for (const auto& [key, v] : values) {
        EXPECT_EQ(key.second, "slepc");
        EXPECT_LT(largest_relative_difference(v, serial.at({key.first, "cholmod"})), 1e-10)
            << ranks << " ranks, level " << key.first << ", " << options.back();
      }
      for (const json& s : at(doc, "/spectra")) EXPECT_EQ(s.at("inertia").at("method"), "mumps-ldlt");
    }
  }
}

TEST_F(PetscCli, TheBackendRunsOnlyPetscSolvers) {
  const auto args = under_mpirun(1, {"harmonic", "poisson", "--backend", "petsc", "--solver", "cholmod"});
  const dec::test::Result r = run(args);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("dec: error: --backend petsc with --solver cholmod: not a PETSc solver"), std::string::npos)
      << r.err;
}

TEST_F(PetscCli, AClosedMeshIsRefusedInOneLine) {
  const auto args = under_mpirun(
      1, {"harmonic", "poisson", std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj", "--solver", "petsc-amg"});
  const dec::test::Result r = run(args);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("dec: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sphere.obj: --solver petsc-amg: a closed mesh"), std::string::npos) << r.err;
}

}  // namespace
