// Requirements (docs/cuf_beam.md, "Axial meshes"): a graded axis puts its element boundaries where
// the geometric progression says — smallest at the chosen ends, the largest `ratio` times the
// smallest — keeps a boundary at every span end, shares elements among pieces by length; explicit
// nodes are used as given; an equal-element axis is the default and gives the numbers it always
// gave; bad axis values are errors located at the scene line.
#include <gtest/gtest.h>

#include <omp.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "plugins/cuf_beam/axial_mesh.hpp"
#include "plugins/cuf_beam/beam_options.hpp"
#include "plugins/cuf_beam/cuf_beam.hpp"
#include "tests/support/meshes.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;
using namespace peribeam::cuf;

namespace {

/// A cantilever of test_rectangle section (no gmsh) with `axis` as its axis map and `extra` body keys.
std::string cantilever(const std::string& axis, const std::string& extra = "") {
  return "materials:\n  m: {youngs_modulus: 1000, poisson_ratio: 0.3}\n"
         "sections:\n  sq: {type: test_rectangle, x: [-1, 1], z: [-1, 1], nx: 2, nz: 2, order: 2}\n"
         "bodies:\n  beam: {type: cuf_beam, section: sq, material: m, expansion: {type: lagrange},\n"
         "         axis: " +
         axis + extra +
         "}\n"
         "constraints:\n  - {type: clamp, body: beam, at: {y: 0}}\n"
         "loads:\n  - {type: point_force, at: [0, 100, 0], force: [0, 0, -1]}\n"
         "probes:\n  tip: [0, 100, 0]\n";
}

std::string error_of(const std::string& text) {
  try {
    test::run_scene_text(test::make_test_kernel(), text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AxialMesh, GeometricGradingTowardsBothEnds) {
  // 4 elements, both ends graded, ratio 4: lengths 1 : 4 : 4 : 1 of 1000.
  const auto ends = graded_element_ends(0, 1000, 4, 4, {}, {0, 1000});
  ASSERT_EQ(ends.size(), 5u);
  const double want[] = {0, 100, 500, 900, 1000};
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(ends[k], want[k]) << k;
  // 5 elements: exponents 0 1 2 1 0, q = 2: lengths 1 : 2 : 4 : 2 : 1 of 10.
  const auto five = graded_element_ends(0, 10, 5, 4, {}, {0, 10});
  const double want5[] = {0, 1, 3, 7, 9, 10};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(five[k], want5[k], 1e-12) << k;
}

TEST(AxialMesh, GradingTowardsOneEndAndAtSpanEnds) {
  // Towards `from` only: 1 : 2 : 4 of 7.
  const auto one = graded_element_ends(0, 7, 3, 4, {}, {0});
  const double want[] = {0, 1, 3, 7};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(one[k], want[k], 1e-12) << k;
  // A span end at 4 cuts [0, 10] into 4 and 6; five elements go 2 and 3 (D'Hondt), equal in each
  // piece since nothing is graded.
  const auto cut = graded_element_ends(0, 10, 5, 1, {4}, {});
  const double want_cut[] = {0, 2, 4, 6, 8, 10};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(cut[k], want_cut[k], 1e-12) << k;
  // Graded towards the span end from both sides: 4 and 6 get 3 elements each (the tie goes to the
  // first piece); in each, the element next to 4 is the smallest, the farthest 3 times longer.
  const auto towards = graded_element_ends(0, 10, 6, 3, {4}, {4});
  ASSERT_EQ(towards.size(), 7u);
  EXPECT_NEAR(towards[3], 4, 1e-12);
  EXPECT_NEAR((towards[1] - towards[0]) / (towards[3] - towards[2]), 3, 1e-12);
  EXPECT_NEAR((towards[6] - towards[5]) / (towards[4] - towards[3]), 3, 1e-12);
  EXPECT_THROW(graded_element_ends(0, 10, 2, 2, {3, 6}, {}), InputError);  // 3 pieces, 2 elements
}

TEST(AxialMesh, UniformAxisUsesTheArithmeticItAlwaysUsed) {
  BeamOptions o;
  o.from = 0.1;
  o.to = 1000.7;
  o.elements = 7;
  o.element_order = 3;
  const AxialMesh m(o);
  ASSERT_TRUE(m.uniform());
  const double le = (o.to - o.from) / o.elements;
  for (int e = 0; e < 7; ++e) {
    EXPECT_EQ(m.start(e), o.from + e * le);  // bit for bit
    EXPECT_EQ(m.length(e), le);
  }
  for (int i = 0; i <= 21; ++i) EXPECT_EQ(m.node_y(i), o.from + (o.to - o.from) * i / (7.0 * 3));
  EXPECT_EQ(m.boundary_at(o.from + 3 * le, 1e-9), 3);
  EXPECT_EQ(m.boundary_at(o.from + 3.5 * le, 1e-9), -1);
  o.element_ends = {0, 1, 3, 7};
  const AxialMesh g(o);
  EXPECT_FALSE(g.uniform());
  EXPECT_EQ(g.elements(), 3);
  EXPECT_DOUBLE_EQ(g.node_y(4), 1 + 2.0 / 3);  // second node of element 1
  EXPECT_EQ(g.element_near(2.5), 1);
  EXPECT_EQ(g.boundary_at(3, 1e-9), 2);
  EXPECT_DOUBLE_EQ(g.min_length(), 1);
  EXPECT_DOUBLE_EQ(g.max_length(), 4);
}

TEST(AxialMesh, SceneGradingKeepsSpanEndsAndNodesAreUsedAsGiven) {
  const Kernel k = test::make_test_kernel();
  // kinematic_only needs a coupled block; a removed part is not possible with one part, so the span
  // is a grading point: the boundary at 40 and 60 must exist.
  const RunResult graded = test::run_scene_text(
      k, cantilever("{from: 0, to: 100, elements: 9, element: B3, grading: {ratio: 4, towards: [ends], at: [40, 60]}}"));
  const auto* beam = dynamic_cast<const CufBeam*>(graded.bodies.at(0).get());
  ASSERT_NE(beam, nullptr);
  const AxialMesh& axis = beam->axis();
  // Pieces 40, 20, 40 get 4, 2, 3 elements (D'Hondt), each graded towards both its ends:
  // 40·(1, 4, 4, 1)/10, 20·(1, 1)/2, 40·(1, 4, 1)/6.
  ASSERT_EQ(axis.elements(), 9);
  const double want[] = {0, 4, 20, 36, 40, 50, 60, 60 + 40.0 / 6, 100 - 40.0 / 6, 100};
  for (int k = 0; k <= 9; ++k) EXPECT_NEAR(axis.node_y(2 * k), want[k], 1e-9) << k;
  EXPECT_GE(axis.boundary_at(40, 1e-9), 0);
  EXPECT_GE(axis.boundary_at(60, 1e-9), 0);

  const RunResult nodes = test::run_scene_text(k, cantilever("{from: 0, to: 100, element: B2, nodes: [0, 5, 20, 100]}"));
  const auto* nb = dynamic_cast<const CufBeam*>(nodes.bodies.at(0).get());
  ASSERT_NE(nb, nullptr);
  EXPECT_EQ(nb->axis().elements(), 3);
  EXPECT_EQ(nb->node_y(1), 5);
  EXPECT_EQ(nb->node_y(2), 20);
  EXPECT_EQ(nodes.results.dofs.total, 4 * 25 * 3);  // 4 beam nodes × 25 L9 section nodes × 3
}

TEST(AxialMesh, GradingRatioOneAndNoGradingGiveTheSameNumbers) {
  omp_set_num_threads(1);  // parallel assembly adds contributions in a scheduling-dependent order
  const Kernel k = test::make_test_kernel();
  const RunResult plain = test::run_scene_text(k, cantilever("{from: 0, to: 100, elements: 5, element: B4}"));
  const RunResult ratio1 =
      test::run_scene_text(k, cantilever("{from: 0, to: 100, elements: 5, element: B4, grading: {ratio: 1}}"));
  const auto& a = plain.results.probes.at("tip").displacement;
  const auto& b = ratio1.results.probes.at("tip").displacement;
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]);  // bit for bit
}

TEST(AxialMesh, BadAxisValuesAreLocated) {
  struct Case {
    std::string axis, line, message;
  };
  const Case cases[] = {
      {"{from: 0, to: 100, element: B2, nodes: [0, 50, 40, 100]}", "scene.yaml:7:", "the nodes must increase"},
      {"{from: 0, to: 100, element: B2, nodes: [0, 50, 90]}", "scene.yaml:7:", "end at 'to'"},
      {"{from: 0, to: 100, elements: 3, nodes: [0, 50, 100]}", "scene.yaml:7:", "either nodes or elements"},
      {"{from: 0, to: 100, elements: 2, grading: {ratio: 2, at: [20, 50, 70]}}", "scene.yaml:7:", "at least"},
      {"{from: 0, to: 100, elements: 4, grading: {ratio: 2, towards: [middle]}}",
       "scene.yaml:7:", "unknown grading target 'middle'"},
      {"{from: 0, to: 100, elements: 4, grading: {ratio: 2, at: [120]}}", "scene.yaml:7:", "outside the axis"},
      {"{from: 0, to: 100, elements: 4, grading: {ratio: 0.5}}", "scene.yaml:7:", "ratio"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(cantilever(c.axis));
    EXPECT_NE(e.find(c.line), std::string::npos) << c.axis << ": " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.axis << ": " << e;
  }
}

TEST(AxialMesh, TractionOnTheEndSectionWhateverTheElementCount) {
  // Node positions are sums of element lengths: with 6 or 11 equal elements the last node misses
  // y = 1000 by an ulp; the traction patch on the end section must still be found.
  const auto ref = test::run_shipped_scene("ibeam_l9.yaml", {{"outputs", "[]"}, {"bodies.beam.axis.elements", "12"}});
  const double want = ref["probes"]["B"]["displacement"][2].get<double>();
  for (const char* n : {"6", "11"}) {
    const auto j = test::run_shipped_scene("ibeam_l9.yaml", {{"outputs", "[]"}, {"bodies.beam.axis.elements", n}});
    EXPECT_NEAR(j["probes"]["B"]["displacement"][2].get<double>(), want, 0.02 * std::abs(want)) << n << " elements";
  }
}
