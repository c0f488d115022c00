// The demos' study framework (apps/study.hpp, study_runner.hpp): mesh
// sequences, shape classes, the runner's failed rows, and the result's views.

#include "study.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/version.hpp>
#if DEC_WITH_SUITESPARSE
#include "study_runner.hpp"
#endif

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace dec::cli::study {
namespace {

Mesh triangle(double apex_x, double apex_y) {
  Mesh m;
  m.vertices.resize(3, 2);
  m.vertices << 0, 0, 1, 0, apex_x, apex_y;
  m.simplices.resize(1, 3);
  m.simplices << 0, 1, 2;
  m.source = "triangle";
  return m;
}

TEST(ShapeClass, TrianglesByTheirLargestAngle) {
  const ShapeClass equilateral = shape_class(triangle(0.5, std::sqrt(3.0) / 2).complex());
  EXPECT_EQ(equilateral.name, "acute");
  EXPECT_NEAR(equilateral.largest_angle, 60, 1e-9);
  const ShapeClass right = shape_class(triangle(0, 1).complex());
  EXPECT_EQ(right.name, "non-obtuse");
  EXPECT_NEAR(right.largest_angle, 90, 1e-9);
  const ShapeClass obtuse = shape_class(triangle(0.5, 0.1).complex());
  EXPECT_EQ(obtuse.name, "obtuse");
  EXPECT_EQ(obtuse.obtuse, 1);
  EXPECT_GT(obtuse.largest_angle, 150);
  EXPECT_NE(obtuse.str().find("1 of 1 obtuse"), std::string::npos);
}

TEST(ShapeClass, TetrahedraByTheirLargestDihedralAngle) {
  // The Kuhn cube's six tetrahedra have right dihedral angles (and 60°,
  // 45° ones): non-obtuse, as their P1 stiffness is an M-matrix.
  const ShapeClass kuhn = shape_class(kuhn_grid(3, 2).complex());
  EXPECT_EQ(kuhn.name, "non-obtuse");
  EXPECT_NEAR(kuhn.largest_angle, 90, 1e-9);
  // A regular tetrahedron: every dihedral angle is arccos(1/3) ≈ 70.53°.
  Mesh regular;
  regular.vertices.resize(4, 3);
  regular.vertices << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  regular.simplices.resize(1, 4);
  regular.simplices << 0, 1, 2, 3;
  const ShapeClass r = shape_class(regular.complex());
  EXPECT_EQ(r.name, "acute");
  EXPECT_NEAR(r.largest_angle, std::acos(1.0 / 3) * 180 / 3.14159265358979323846, 1e-9);
  // A flattened one (apex just above the base's centroid) is obtuse.
  regular.vertices.row(3) << 0, 0, -0.3;
  EXPECT_EQ(shape_class(regular.complex()).name, "obtuse");
  // No class for edges.
  Mesh path;
  path.vertices.resize(2, 1);
  path.vertices << 0, 1;
  path.simplices.resize(1, 2);
  path.simplices << 0, 1;
  EXPECT_TRUE(shape_class(path.complex()).name.empty());
}

TEST(MeshSequence, RefinesTheFileAndAppliesTheTransformsToEveryLevel) {
  Transforms t;
  t.scale = 2;
  t.translate = 1;
  const MeshSequence sequence(triangle(0.5, 0.8), {}, 3, t);
  ASSERT_TRUE(sequence.from_file());
  EXPECT_EQ(sequence.levels(), 3);
  for (int l = 0; l < 3; ++l) {
    const Mesh m = sequence.level(l);
    EXPECT_EQ(m.simplices.rows(), 1 << (2 * l)) << l;  // each level splits every triangle in four
    EXPECT_NE(m.source.find("scaled 2 translated 1"), std::string::npos) << m.source;
    EXPECT_DOUBLE_EQ(m.vertices.col(0).minCoeff(), 1) << l;  // x = 0 → 2·0 + 1
    EXPECT_DOUBLE_EQ(m.vertices.col(0).maxCoeff(), 3) << l;
  }
  // A file sphere stays a sphere under refinement.
  const MeshSequence sphere(icosphere(1), {}, 2, {});
  EXPECT_NEAR(sphere_radius(sphere.level(1).complex()), 1, 1e-12);
  // Without a file, the built-in mesh of each level.
  const MeshSequence builtin({}, [](int level) { return kuhn_grid(2, 2 << level); }, 2, {});
  EXPECT_FALSE(builtin.from_file());
  EXPECT_EQ(builtin.level(1).simplices.rows(), 2 * 4 * 4);
  Transforms wrong;
  wrong.stretch = {1, 2, 3};
  test::expect_input_error([&] { MeshSequence(triangle(0, 1), {}, 1, wrong).level(0); }, {"--stretch", "(2)"});
}

TEST(Study, NotesWhenRefinementChangesTheShapeClassAndBothViewsSayIt) {
  Study study;
  study.command = "harmonic";
  study.problem = "test";
  const Mesh right = triangle(0, 1), obtuse = triangle(0.5, 0.1);
  study.levels.push_back(describe_level(0, right, right.complex()));
  study.levels.push_back(describe_level(1, right, right.complex()));
  EXPECT_TRUE(study.notes().empty());  // the same class: no note
  const Row row = study.add_level(2, obtuse, obtuse.complex(), 7, 0.5);
  EXPECT_EQ(row.problem, "test");
  EXPECT_EQ(row.level, 2);
  EXPECT_EQ(row.dofs, 7);
  EXPECT_EQ(row.vertices, 3);
  EXPECT_EQ(row.build_s, 0.5);
  EXPECT_EQ(row.h, study.levels.back().h);
  ASSERT_EQ(study.notes().size(), 1u);
  EXPECT_NE(study.notes()[0].find("level 1 non-obtuse"), std::string::npos) << study.notes()[0];
  EXPECT_NE(study.notes()[0].find("level 2 obtuse"), std::string::npos) << study.notes()[0];
  const nlohmann::json doc = study.to_json();
  EXPECT_EQ(doc["notes"].size(), 1u);
  EXPECT_EQ(doc["shape_classes"][2]["class"], "obtuse");
  EXPECT_EQ(doc["passed"], true);  // no check failed
  std::ostringstream text;
  study.print_runs(text, "err");
  EXPECT_NE(text.str().find("note: refinement changed the mesh's shape class"), std::string::npos);
  study.checks.push_back({"a check", false, "it failed"});
  EXPECT_FALSE(study.passed());
  EXPECT_EQ(study.to_json()["passed"], false);
}

TEST(FittedOrders, LevelsBelowTheAsymptoticRangeAreNotApplicable) {
  std::vector<Row> rows;
  for (int l = 0; l < 3; ++l) {
    Row r;
    r.solver = "s";
    r.level = l;
    r.h = 1.0 / (1 << l);
    r.dofs = 10 << (2 * l);  // 10, 40, 160: all below 1000
    r.relative_l2 = r.h * r.h;
    rows.push_back(r);
  }
  std::vector<Check> checks;
  const Orders orders = fitted_orders(rows, "order of ", &checks);
  EXPECT_FALSE(orders.at("s").has_value());
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_FALSE(checks[0].applicable);
  for (Row& r : rows) r.dofs *= 1000;
  checks.clear();
  const Orders fitted = fitted_orders(rows, "order of ", &checks);
  ASSERT_TRUE(fitted.at("s").has_value());
  EXPECT_NEAR(*fitted.at("s"), 2, 1e-12);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_TRUE(checks[0].applicable && checks[0].passed);
}

#if DEC_WITH_SUITESPARSE
struct Level {
  Row row;
};

TEST(RunLevels, AFailedSolveIsARowAndTheOthersGoOn) {
  const MeshSequence sequence({}, [](int level) { return kuhn_grid(2, 1 << level); }, 2, {});
  Progress progress("test", 4, false);
  std::vector<Row> rows;
  std::vector<int> finished;
  run_levels(
      sequence, {"good", "bad"}, progress, rows,
      [](int level, const Mesh& mesh) {
        Level L;
        L.row.level = level;
        L.row.mesh = mesh.source;
        L.row.build_s = 1;
        L.row.note = "star note";
        return L;
      },
      [](Level&, const std::string& name, Row& row) {
        row.factor_s = 2;
        if (name == "bad") throw solvers::SolverError("did not converge");
        row.solve_s = 3;
      },
      [&](Level&, int level) { finished.push_back(level); });
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(finished, (std::vector<int>{0, 1}));
  for (int l = 0; l < 2; ++l) {
    const Row &good = rows[2 * l], &bad = rows[2 * l + 1];
    EXPECT_EQ(good.level, l);
    EXPECT_EQ(good.status, "ok");
    EXPECT_EQ(good.total_s, 6);
    EXPECT_EQ(bad.solver, "bad");
    EXPECT_EQ(bad.status, "failed");
    EXPECT_EQ(bad.note, "did not converge; star note");
    EXPECT_EQ(bad.total_s, 3);  // build + the factor time it reached
  }
}
#endif

}  // namespace
}  // namespace dec::cli::study
