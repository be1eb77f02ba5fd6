// Requirements (verification on the seed-like I-beam, docs/seed_ibeam.md):
//  - DOF counts: TE-1 279, L9 with the 5+5+4-cell section 8091 (10 B4 elements).
//  - Convergence: probe B converges monotonically as the LE section mesh is refined (nested
//    meshes: the displacement-based model only gets softer), and as the TE order rises
//    (TE-2 … TE-6; TE-1 uses the corrected constitutive law and is not nested with them).
//  - Equilibrium: the applied load equals the total traction (30 N).
#include <gtest/gtest.h>

#include <cmath>

#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

double uz(const nlohmann::json& r, const char* probe) { return r["probes"][probe]["displacement"][2].get<double>(); }

}  // namespace

TEST(IBeam, SeedDofCounts) {
  auto te1 = test::run_shipped_scene("ibeam_te1.yaml");
  EXPECT_EQ(te1["dofs"]["per_body"]["beam"], 279);
  auto l9 = test::run_shipped_scene("ibeam_l9.yaml");
  EXPECT_EQ(l9["dofs"]["per_body"]["beam"], 8091);
  EXPECT_EQ(l9["bodies"]["beam"]["section_nodes"], 87);
  EXPECT_EQ(l9["bodies"]["beam"]["section_cells"], 14);
  EXPECT_NEAR(l9["loads"]["applied_force"][2].get<double>(), -30.0, 1e-12);
}

TEST(IBeam, LagrangeConvergesMonotonicallyUnderSectionRefinement) {
  std::vector<double> b, a;
  for (int level : {1, 2, 4}) {
    auto r =
        test::run_shipped_scene("ibeam_l9.yaml", {{"sections.ibeam.mesh.divisions.flange",
                                                   "[" + std::to_string(2 * level) + ", " + std::to_string(level) + ", " +
                                                       std::to_string(2 * level) + "]"},
                                                  {"sections.ibeam.mesh.divisions.flange_thickness", std::to_string(level)},
                                                  {"sections.ibeam.mesh.divisions.web", std::to_string(4 * level)}});
    b.push_back(-uz(r, "B"));
    a.push_back(-uz(r, "A"));
  }
  for (std::size_t k = 1; k < b.size(); ++k) {
    EXPECT_GT(b[k], b[k - 1]) << "level " << k;
    EXPECT_GT(a[k], a[k - 1]) << "level " << k;
  }
  // Converging: the second change is smaller than the first.
  EXPECT_LT(std::abs(b[2] - b[1]), std::abs(b[1] - b[0]));
}

TEST(IBeam, TaylorConvergesMonotonicallyWithOrder) {
  std::vector<double> b;
  for (int n = 2; n <= 6; ++n)
    b.push_back(-uz(test::run_shipped_scene("ibeam_te1.yaml", {{"bodies.beam.expansion.order", std::to_string(n)}}), "B"));
  for (std::size_t k = 1; k < b.size(); ++k) EXPECT_GT(b[k], b[k - 1]) << "TE-" << k + 2;
  // Every TE stays below the refined LE value (TE spaces are smooth over the whole section).
  auto le = test::run_shipped_scene("ibeam_l9.yaml");
  EXPECT_LT(b.back(), -uz(le, "B"));
}
