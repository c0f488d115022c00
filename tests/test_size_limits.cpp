// Sizes at the limits of the index type (dec::Index is an int): the
// generators and refine count in 64 bits and refuse, before allocating,
// what an int cannot number; the largest size that fits is not refused.
// Boundaries are checked on the counts, never allocated.

#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/refine.hpp>

#include <gtest/gtest.h>

#include <limits>

#include "test_support.hpp"

using namespace dec;

// The index type is an int: 6n³ tetrahedra fit up to n = 710
// (2,147,466,000) and not from n = 711 (2,156,552,586). The boundary is
// checked on the counts (box_size), never allocated; a refused size is
// refused before anything is allocated, so the test is fast.
TEST(GeneratorLimits, BoxFitsUpTo710AndIsRefusedFrom711) {
  const MeshSize fits = box_size(710);
  EXPECT_EQ(fits.top_simplices, 2'147'466'000LL);
  EXPECT_EQ(fits.vertices, 711LL * 711 * 711);
  EXPECT_NO_THROW(check_index_range(fits, "box", "n = 710"));
  EXPECT_EQ(box_size(711).top_simplices, 2'156'552'586LL);
  test::expect_input_error([] { box(711); }, {"box: n = 711 gives 2,156,552,586 tetrahedra",
                                              "beyond the 2,147,483,647 the index type holds"});
  test::expect_input_error([] { box(1000, CubeSplit::kuhn); }, {"box: n = 1000", "6,000,000,000 tetrahedra"});
}

TEST(GeneratorLimits, CountsBeyond64BitsSaturateAndAreRefused) {
  EXPECT_EQ(box_size(2'147'483'647).top_simplices, std::numeric_limits<long long>::max());
  test::expect_input_error([] { box(2'147'483'647); }, {"box: n = 2147483647 gives more than", "tetrahedra"});
}

TEST(GeneratorLimits, ShellAndTorusSizesMatchTheBuiltMeshes) {
  for (int n : {3, 4, 7})
    for (int wall = 1; n - 2 * wall >= 1; ++wall) {
      const Mesh torus = solid_torus(n, wall), shell = hollow_cube(n, wall);
      const MeshSize t = solid_torus_size(n, wall), s = hollow_cube_size(n, wall);
      EXPECT_EQ(t.top_simplices, torus.simplices.rows()) << "n = " << n << ", wall = " << wall;
      EXPECT_EQ(t.vertices, torus.vertices.rows()) << "n = " << n << ", wall = " << wall;
      EXPECT_EQ(s.top_simplices, shell.simplices.rows()) << "n = " << n << ", wall = " << wall;
      EXPECT_EQ(s.vertices, shell.vertices.rows()) << "n = " << n << ", wall = " << wall;
    }
  const Mesh b = box(5);
  EXPECT_EQ(box_size(5).top_simplices, b.simplices.rows());
  EXPECT_EQ(box_size(5).vertices, b.vertices.rows());
}

TEST(GeneratorLimits, ShellsAreRefusedByTheirOwnName) {
  // hollow_cube(1000, 1) keeps n³ − 998³ = 5,988,008 cubes: it fits.
  EXPECT_NO_THROW(check_index_range(hollow_cube_size(1000, 1), "hollow_cube", "n = 1000, wall = 1"));
  // The boundary of a shell of wall 1: 6(n³ − (n − 2)³) ≤ 2^31 − 1 up to n = 7,724 (2,147,210,256).
  const auto shell_tets = [](long long n) { return 6 * (n * n * n - (n - 2) * (n - 2) * (n - 2)); };
  ASSERT_LE(shell_tets(7724), 2'147'483'647LL);
  ASSERT_GT(shell_tets(7725), 2'147'483'647LL);
  EXPECT_EQ(hollow_cube_size(7724, 1).top_simplices, shell_tets(7724));
  EXPECT_NO_THROW(check_index_range(hollow_cube_size(7724, 1), "hollow_cube", "n = 7724, wall = 1"));
  test::expect_input_error([] { hollow_cube(7725, 1); }, {"hollow_cube: n = 7725, wall = 1 gives", "tetrahedra"});
  // A solid torus of wall 1 keeps n(n² − (n − 2)²) = 4n(n − 1) cubes.
  test::expect_input_error([] { solid_torus(10000, 1); }, {"solid_torus: n = 10000, wall = 1 gives 2,399,760,000 tetrahedra"});
}

TEST(GeneratorLimits, KuhnGridFitsUpToTheLastSideThatFits) {
  // 2n² triangles: n = 32,767 fits (2,147,352,578), 32,768 gives 2^31.
  EXPECT_EQ(kuhn_grid_size(2, 32767).top_simplices, 2'147'352'578LL);
  EXPECT_NO_THROW(check_index_range(kuhn_grid_size(2, 32767), "kuhn_grid", "d = 2, n = 32767"));
  test::expect_input_error([] { kuhn_grid(2, 32768); }, {"kuhn_grid: d = 2, n = 32768 gives 2,147,483,648 triangles"});
  // d = 8: 8!·n^8 simplices; n = 3 fits (264,539,520), n = 4 does not (2,642,411,520).
  EXPECT_EQ(kuhn_grid_size(8, 3).top_simplices, 40320LL * 6561);
  EXPECT_NO_THROW(check_index_range(kuhn_grid_size(8, 3), "kuhn_grid", "d = 8, n = 3"));
  test::expect_input_error([] { kuhn_grid(8, 4); }, {"kuhn_grid: d = 8, n = 4 gives 2,642,411,520 simplices"});
  // A 1-dimensional grid is limited by its vertices: n + 1.
  test::expect_input_error([] { kuhn_grid(1, 2'147'483'647); }, {"2,147,483,648 vertices"});
}

TEST(GeneratorLimits, SurfacesAreRefusedBeforeTheirPositions) {
  // 2n² triangles: n = 32,768 is one past (2^31); positions would be 8.6 GB.
  test::expect_input_error([] { regular_plane(32768); }, {"regular_plane: n = 32768 gives 2,147,483,648 triangles"});
  test::expect_input_error([] { torus_surface(65536, 16384); },
                           {"torus_surface: n_major = 65536, n_minor = 16384 gives 2,147,483,648 triangles"});
}

// Refinement at the limits of the index type: the counts are exact
// (checked against refine itself on small meshes) and the refusal comes
// before anything is allocated.
TEST(RefineLimits, RefinedSizeIsExact) {
  for (const Mesh& mesh : {box(2), hollow_cube(3, 1), icosphere(1), regular_plane(3)})
    for (int levels : {0, 1, 2}) {
      const Mesh refined = refine(mesh, levels);
      const MeshSize size = refined_size(mesh, levels);
      EXPECT_EQ(size.vertices, refined.vertices.rows()) << mesh.source << ", levels = " << levels;
      EXPECT_EQ(size.top_simplices, refined.simplices.rows()) << mesh.source << ", levels = " << levels;
      EXPECT_EQ(size.dimension, refined.dimension());
    }
}

TEST(RefineLimits, OneTetrahedronFitsTenLevelsNotEleven) {
  Mesh tet;
  tet.vertices = (PositionMatrix(4, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1).finished();
  tet.simplices = (IndexMatrix(1, 4) << 0, 1, 2, 3).finished();
  // 8^10 = 1,073,741,824 tetrahedra and (2^10 + 1)(2^10 + 2)(2^10 + 3)/6 vertices fit.
  const MeshSize ten = refined_size(tet, 10);
  EXPECT_EQ(ten.top_simplices, 1LL << 30);
  EXPECT_EQ(ten.vertices, 1025LL * 1026 * 1027 / 6);
  EXPECT_NO_THROW(check_index_range(ten, "refine", "levels = 10"));
  test::expect_input_error([&] { refine(tet, 11); }, {"refine", "levels = 11 gives 8,589,934,592 tetrahedra",
                                                      "beyond the 2,147,483,647 the index type holds"});
  // Two tetrahedra: 2·8^10 = 2^31, one past the largest int.
  const Mesh two = box(1);  // 6 tetrahedra: 6·8^10 > 2^31 − 1, 6·8^9 fits
  EXPECT_NO_THROW(check_index_range(refined_size(two, 9), "refine", "levels = 9"));
  test::expect_input_error([&] { refine(two, 10); }, {"levels = 10 gives 6,442,450,944 tetrahedra"});
}

// The complex's face tables number each top simplex's local k-faces
// (0 < k < n, "face occurrences") in 32 bits: T·C(n+1, k+1) ≤ 4,294,967,295,
// refused exactly and before anything is allocated (it ended in
// std::length_error after the top simplices were copied and sorted).
TEST(ComplexLimits, FaceOccurrencesBeyond32BitsAreRefusedExactly) {
  EXPECT_EQ(max_top_simplices(1), 2'147'483'647LL);  // no faces between: the index type
  EXPECT_EQ(max_top_simplices(2), 1'431'655'765LL);  // 3 edges each
  EXPECT_EQ(max_top_simplices(3), 715'827'882LL);    // 6 edges each
  EXPECT_EQ(max_top_simplices(4), 429'496'729LL);    // 10 edges, 10 triangles each
  EXPECT_EQ(max_top_simplices(21), 0);
  EXPECT_NO_THROW(check_complex_size(715'827'882, 3));
  test::expect_input_error([] { check_complex_size(715'827'883, 3, "big.mesh"); },
                           {"big.mesh: 715,827,883 tetrahedra have 4,294,967,298 edge occurrences (6 each)",
                            "beyond the 4,294,967,295 the face tables number in 32 bits",
                            "at most 715,827,882 tetrahedra"});
  EXPECT_NO_THROW(check_complex_size(1'431'655'765, 2));
  test::expect_input_error([] { check_complex_size(1'431'655'766, 2); },
                           {"1,431,655,766 triangles have 4,294,967,298 edge occurrences (3 each)"});
  test::expect_input_error([] { check_complex_size(2'147'483'648LL, 1); },
                           {"2,147,483,648 edges, beyond the 2,147,483,647 the index type holds"});
  test::expect_input_error([] { check_complex_size(3'000'000'000LL, 3); },
                           {"3,000,000,000 tetrahedra, beyond the 2,147,483,647 the index type holds"});
  // box(710) fits the index type (a Mesh), not the complex's face tables.
  EXPECT_NO_THROW(check_index_range(box_size(710), "box", "n = 710"));
  test::expect_input_error([] { check_complex_size(box_size(710).top_simplices, 3); },
                           {"2,147,466,000 tetrahedra have 12,884,796,000 edge occurrences"});
  EXPECT_NO_THROW(check_complex_size(box_size(492).top_simplices, 3));
  EXPECT_THROW(check_complex_size(box_size(493).top_simplices, 3), InputError);
}

TEST(ComplexLimits, TheConstructorRefusesBeforeAllocating) {
  // 715,827,883 rows that are all one row's storage (outer stride 0): no
  // #T × 4 array exists, and the 11 GB the complex would copy it into is
  // never asked for (the address space is limited to 256 MB more).
  const int row[4] = {0, 1, 2, 3};
  const Eigen::Map<const IndexMatrix, 0, Eigen::OuterStride<>> rows(row, 715'827'883, 4, Eigen::OuterStride<>(0));
  BuildOptions options;
  options.source = "tall.mesh";
  test::with_address_space_limit(std::size_t{256} << 20, [&] {
    test::expect_input_error([&] { SimplicialComplex K(rows, 4, options); },
                             {"tall.mesh: 715,827,883 tetrahedra have 4,294,967,298 edge occurrences",
                              "at most 715,827,882 tetrahedra"});
  });
}

// cube_grid holds one bit per cube and two planes of point ids, never an id
// per grid point: a thin shell's memory is its mesh's (hollow_cube(600, 1):
// 1,207 MB before, 343 MB for its 310 MB of arrays). One layer of a 400³
// grid: the old dense ids alone were 257 MB, the mesh is about 30 MB.
TEST(GeneratorLimits, ThinShellsTakeTheMemoryOfTheirMeshNotOfTheirBox) {
  test::with_address_space_limit(std::size_t{160} << 20, [] {
    const Mesh layer = cube_grid({400, 400, 400}, [](int i, int, int) { return i == 0; }, CubeSplit::example42,
                                 {0, 0, 0}, {1, 1, 1});
    EXPECT_EQ(layer.vertices.rows(), 2 * 401 * 401);
    EXPECT_EQ(layer.simplices.rows(), 6 * 400 * 400);
    EXPECT_EQ(layer.vertices.col(0).maxCoeff(), 1.0 / 400);
  });
}
