// `dec harmonic poisson --solver petsc-amg|petsc-jacobi` under mpirun
// (labels cli, mpi): on 1 and 2 ranks the PETSc solves give the serial
// CHOLMOD solution's errors at every level, rank 0 alone prints (one JSON
// document), and what the PETSc solvers do not support is refused in one
// line.

#include "cli_support.hpp"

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
    const auto args = under_mpirun(ranks, {"harmonic", "poisson", "--solver", "petsc-amg,cholmod,petsc-jacobi",
                                           "--refine", "2", "--json"});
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

TEST_F(PetscCli, AClosedMeshIsRefusedInOneLine) {
  const auto args = under_mpirun(1, {"harmonic", "poisson", std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj",
                                     "--solver", "petsc-amg"});
  const dec::test::Result r = run(args);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("dec: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sphere.obj: --solver petsc-amg: a closed mesh"), std::string::npos) << r.err;
}

}  // namespace
