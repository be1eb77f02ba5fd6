// Requirement: the seed-like I-beam against an independent converged 3D solid model
// (CalculiX C3D20, tests/verification/reference/ibeam_ccx: script, numbers, README). A refined LE
// section (L9, flanges [4,2,4] × 2 through the thickness, web 8) is within 2 % at A and at B. The
// 5+5+4 L9 model and TE-1…TE-4 are reported (printed) with their errors, and what explains them is
// asserted: every TE model misses most of B's extra deflection (torsion with restrained warping and
// local flange bending need in-section deformation that low-order polynomials over the whole
// section cannot give), while all models get A — the bending deflection — within 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

double uz(const nlohmann::json& r, const char* probe) { return r["probes"][probe]["displacement"][2].get<double>(); }

}  // namespace

TEST(IBeamCalculix, RefinedLagrangeWithinTwoPercentAndTaylorErrorsExplained) {
  std::ifstream in(test::source_path("tests/verification/reference/ibeam_ccx/reference.json"));
  ASSERT_TRUE(in) << "reference.json missing";
  const auto ref = nlohmann::json::parse(in);
  ASSERT_TRUE(ref["converged"].get<bool>());
  const double a_ref = ref["best_estimate"]["A"]["uz"].get<double>();
  const double b_ref = ref["best_estimate"]["B"]["uz"].get<double>();

  auto fine = test::run_shipped_scene("ibeam_l9.yaml", {{"sections.ibeam.mesh.divisions.flange", "[4, 2, 4]"},
                                                        {"sections.ibeam.mesh.divisions.flange_thickness", "2"},
                                                        {"sections.ibeam.mesh.divisions.web", "8"}});
  EXPECT_NEAR(uz(fine, "A") / a_ref, 1.0, 0.02);  // 2 %
  EXPECT_NEAR(uz(fine, "B") / b_ref, 1.0, 0.02);  // 2 %

  std::printf("[ I-beam vs CalculiX ] model, dofs, error at A, error at B\n");
  std::printf("[ I-beam vs CalculiX ] LE fine, %ld, %+.2f %%, %+.2f %%\n", fine["dofs"]["total"].get<long>(),
              100 * (uz(fine, "A") / a_ref - 1), 100 * (uz(fine, "B") / b_ref - 1));
  auto l9 = test::run_shipped_scene("ibeam_l9.yaml");
  std::printf("[ I-beam vs CalculiX ] L9 5+5+4, %ld, %+.2f %%, %+.2f %%\n", l9["dofs"]["total"].get<long>(),
              100 * (uz(l9, "A") / a_ref - 1), 100 * (uz(l9, "B") / b_ref - 1));
  EXPECT_NEAR(uz(l9, "A") / a_ref, 1.0, 0.01);
  EXPECT_NEAR(uz(l9, "B") / b_ref, 1.0, 0.02);
  for (int n = 1; n <= 4; ++n) {
    auto te = test::run_shipped_scene("ibeam_te" + std::to_string(n) + ".yaml");
    const double ea = uz(te, "A") / a_ref - 1, eb = uz(te, "B") / b_ref - 1;
    std::printf("[ I-beam vs CalculiX ] TE-%d, %ld, %+.2f %%, %+.2f %%\n", n, te["dofs"]["total"].get<long>(), 100 * ea,
                100 * eb);
    EXPECT_LT(std::abs(ea), 0.01) << "TE-" << n << " bending at A";
    EXPECT_LT(eb, -0.15) << "TE-" << n << " should miss B's torsion/local deformation";
  }
}
