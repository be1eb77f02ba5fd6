// Requirement: a graded axial mesh (docs/cuf_beam.md, "Axial meshes") buys accuracy where the
// solution needs it. On the seed-like I-beam against the CalculiX C3D20 reference
// (tests/verification/reference/ibeam_ccx), with the refined L9 section of test_ibeam_ccx.cpp, 6 B4
// elements graded 16:1 towards the clamp and the loaded end reach at A and at B an error no larger
// than 20 equal B4 elements with under a third of the DOFs: the axial error sits in the boundary
// layers at both ends (docs/cuf_beam.md, "Clamp boundary layer").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

struct Errors {
  long dofs;
  double a, b;  ///< relative errors of u_z at A and B
};

Errors run(const std::string& axis, double a_ref, double b_ref) {
  const auto r = test::run_shipped_scene("ibeam_l9.yaml", {{"sections.ibeam.mesh.divisions.flange", "[4, 2, 4]"},
                                                           {"sections.ibeam.mesh.divisions.flange_thickness", "2"},
                                                           {"sections.ibeam.mesh.divisions.web", "8"},
                                                           {"bodies.beam.axis", axis}});
  const double a = r["probes"]["A"]["displacement"][2].get<double>(), b = r["probes"]["B"]["displacement"][2].get<double>();
  Errors e{r["dofs"]["total"].get<long>(), a / a_ref - 1, b / b_ref - 1};
  std::printf("[ graded I-beam vs CalculiX ] %s: %ld dofs, error A %+.3f %%, B %+.3f %%\n", axis.c_str(), e.dofs, 100 * e.a,
              100 * e.b);
  return e;
}

}  // namespace

TEST(IBeamGraded, SixGradedElementsMatchTwentyEqualOnesWithAThirdOfTheDofs) {
  std::ifstream in(test::source_path("tests/verification/reference/ibeam_ccx/reference.json"));
  ASSERT_TRUE(in) << "reference.json missing";
  const auto ref = nlohmann::json::parse(in);
  const double a_ref = ref["best_estimate"]["A"]["uz"].get<double>();
  const double b_ref = ref["best_estimate"]["B"]["uz"].get<double>();

  const Errors uniform = run("{from: 0, to: 1000, elements: 20, element: B4}", a_ref, b_ref);
  const Errors graded =
      run("{from: 0, to: 1000, elements: 6, element: B4, grading: {ratio: 16, towards: [ends]}}", a_ref, b_ref);
  // Nearly equal elements as nodes: 6 equal ones end at 5·(1000/6) + 1000/6 < 1000 in floating
  // point, where the load patch's plane (tested without tolerance) then finds no element.
  const Errors uniform6 = run("{from: 0, to: 1000, nodes: [0, 160, 330, 500, 670, 840, 1000], element: B4}", a_ref, b_ref);

  EXPECT_LT(3 * graded.dofs, uniform.dofs);
  EXPECT_LE(std::abs(graded.a), std::abs(uniform.a));
  EXPECT_LE(std::abs(graded.b), std::abs(uniform.b));
  // With as many DOFs, evenly spread elements are far worse where the boundary layers are.
  EXPECT_EQ(uniform6.dofs, graded.dofs);
  EXPECT_GT(std::abs(uniform6.a), 3 * std::abs(graded.a));
}
