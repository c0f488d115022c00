// Uses the installed dec::petsc through find_package(dec): PETSc, SLEPc
// and MPI come with the target. One process (MPI's singleton start).
#include <dec/complex.hpp>
#include <dec/geometry.hpp>
#include <dec/petsc.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  dec::petsc::Session session(&argc, &argv);
  // Two triangles sharing the edge 0-2: a square.
  Eigen::MatrixXd V(4, 3);
  Eigen::MatrixXi F(2, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  F << 0, 1, 2, 0, 2, 3;
  const dec::SimplicialComplex K(F, V);
  const dec::Geometry G(K);
  const dec::petsc::Layout layout(K);
  const dec::petsc::Assembly assembly(G, layout);
  const dec::petsc::Vector star = assembly.hodge_star(0);
  const double difference = (assembly.gather(0, star.get()) - G.hodge_star(0)).cwiseAbs().maxCoeff();
  const bool ok = difference < 1e-15;
  std::printf("%s: dec::petsc assembles ⋆0 of a square as the serial Geometry (difference %g)\n",
              ok ? "ok" : "FAILED", difference);
  return ok ? 0 : 1;
}
