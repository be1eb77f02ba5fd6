// Requirement (verification): on the I-beam, coupled and FE-only probe values agree within
// 3 %, and both solution paths give the same numbers. The shipped coupled scenes (a 201-layer block,
// 222507 PD DOFs) take about a minute and 5–8 GB each, and their saddle-point system does not fit
// this machine, so ctest runs the same scenes with the block shortened to 400 ≤ y ≤ 420 (21 layers,
// 7749 particles) on a beam of 50 B4 elements (element boundaries every 20 mm); the FE-only
// reference is ibeam_l9.yaml with the same 50 elements. The full-size numbers are in
// docs/coupling.md (A −0.07 %, B +1.4 % against FE-only).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

const std::vector<Override> kShortBlock = {{"bodies.beam.axis.elements", "50"},
                                           {"bodies.crack_zone.region.to", "420.5"},
                                           {"probes.C.at", "[0, 410, 0]"}};

double uz(const nlohmann::json& r, const char* probe) { return r["probes"][probe]["displacement"][2].get<double>(); }

}  // namespace

TEST(CoupledIBeam, AgreesWithTheBeamAndBothPathsGiveTheSameNumbers) {
  const nlohmann::json fe = test::run_shipped_scene("ibeam_l9.yaml", {{"bodies.beam.axis.elements", "50"}});
  // (1) The block replaces the whole section; both solution paths.
  auto replace = kShortBlock;
  replace.push_back({"bodies.beam.remove", "[{parts: [flanges, web], from: 400, to: 420}]"});
  auto saddle = replace;
  saddle.push_back({"solver", "{type: umfpack, constraints: saddle_point}"});
  const nlohmann::json el = test::run_shipped_scene("ibeam_l9_pd_replace.yaml", replace);
  const nlohmann::json sp = test::run_shipped_scene("ibeam_l9_pd_replace.yaml", saddle);
  EXPECT_EQ(el["solver"]["constraint_method"], "eliminate");
  EXPECT_EQ(sp["solver"]["constraint_method"], "saddle_point");
  // (2) The seed's remainder: the beam keeps all parts but top_flange_left and is kinematic_only there.
  auto remainder = kShortBlock;
  remainder.push_back({"bodies.beam.remove", "[{parts: [top_flange_left], from: 400, to: 420}]"});
  remainder.push_back({"bodies.beam.kinematic_only", "[{from: 400, to: 420}]"});
  const nlohmann::json rm = test::run_shipped_scene("ibeam_l9_pd.yaml", remainder);
  for (const char* p : {"A", "B"}) {
    std::printf("[ I-beam ] %s: FE-only %.6f, replace (eliminate) %.6f, replace (saddle point) %.6f, remainder %.6f\n", p,
                uz(fe, p), uz(el, p), uz(sp, p), uz(rm, p));
    EXPECT_NEAR(uz(el, p) / uz(fe, p), 1.0, 0.03) << p;
    EXPECT_NEAR(uz(rm, p) / uz(fe, p), 1.0, 0.03) << p;
    EXPECT_NEAR(uz(sp, p), uz(el, p), 1e-8 * std::abs(uz(el, p))) << p;
  }
  std::printf("[ I-beam ] solve stage: eliminate %.2f s, saddle point %.2f s; remainder %.2f s\n",
              el["stages_seconds"]["solve"].get<double>(), sp["stages_seconds"]["solve"].get<double>(),
              rm["stages_seconds"]["solve"].get<double>());
}
