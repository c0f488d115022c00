// Uses the installed dec through find_package(dec) and dec::dec only.
#include <dec/complex.hpp>
#include <dec/version.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdio>
#include <cstring>

int main() {
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
    failures += !ok;
  };

  std::printf("dec %s (CGAL=%d assimp=%d SuiteSparse=%d)\n", dec::version, DEC_WITH_CGAL, DEC_WITH_ASSIMP,
              DEC_WITH_SUITESPARSE);
  char expected[64];
  std::snprintf(expected, sizeof expected, "%d.%d.%d", DEC_VERSION_MAJOR, DEC_VERSION_MINOR, DEC_VERSION_PATCH);
  check(std::strcmp(expected, dec::version) == 0, "version macros agree with dec::version");

  // Two triangles sharing the edge 0-2: a square.
  Eigen::MatrixXd V(4, 3);
  Eigen::MatrixXi F(2, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  F << 0, 1, 2, 0, 2, 3;
  dec::SimplicialComplex K(F, V);

  check(K.num_simplices(0) == 4 && K.num_simplices(1) == 5 && K.num_simplices(2) == 2, "4 vertices, 5 edges, 2 faces");
  dec::SparseMatrix d0 = K.coboundary(0);
  dec::SparseMatrix d1 = K.coboundary(1);
  check(d0.rows() == 5 && d0.cols() == 4 && d1.rows() == 2 && d1.cols() == 5, "d0 is 5x4, d1 is 2x5");
  dec::SparseMatrix dd = d1 * d0;
  dd.prune(0.0);
  check(dd.nonZeros() == 0, "d1 * d0 == 0");
  check(K.euler_characteristic() == 1, "Euler characteristic 1");

  return failures == 0 ? 0 : 1;
}
