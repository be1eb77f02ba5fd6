// Requirements: the natural frequencies of the seed-like I-beam (docs/seed_ibeam.md, ρ = 2.7e-9)
// against a converged CalculiX C3D20 solid (tests/verification/reference/ibeam_ccx_modal, best
// estimates by Richardson extrapolation). Lagrange expansions capture every family, open-section
// torsion included, and refine towards the solid from above; Taylor expansions converge
// monotonically in their bending modes and have no torsional mode near the solid's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

/// CalculiX best estimate (Hz) and uncertainty by mode key ("bending_x_1", "torsion_2", ...).
std::map<std::string, std::pair<double, double>> calculix() {
  std::ifstream in(test::source_path("tests/verification/reference/ibeam_ccx_modal/reference.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  std::map<std::string, std::pair<double, double>> out;
  for (const auto& m : j["best"]["modes"])
    out[m["key"].get<std::string>()] = {m["best_Hz"].get<double>(), m["uncertainty_Hz"].get<double>()};
  return out;
}

/// Each mode of a run keyed by family and order, from its shape at A (the end section's centre,
/// the shear centre): u_x → bending_x, u_z → bending_z, u_y → axial, none → torsion.
std::map<std::string, double> families(const nlohmann::json& r) {
  std::map<std::string, double> out;
  std::map<std::string, int> count;
  for (const auto& m : r["modal"]["modes"]) {
    const auto& a = m["probes"]["A"];
    const double ux = std::abs(a[0].get<double>()), uy = std::abs(a[1].get<double>()), uz = std::abs(a[2].get<double>());
    const std::string f = std::max({ux, uy, uz}) < 0.05 ? "torsion"
                          : ux >= uy && ux >= uz        ? "bending_x"
                          : uz >= uy                    ? "bending_z"
                                                        : "axial";
    out[f + "_" + std::to_string(++count[f])] = m["frequency_hz"].get<double>();
  }
  return out;
}

}  // namespace

// Expected: LE with L9 cells (20 B4) has the solid's first 12 modes in the same families and within
// 1.5 %; L16 cells on the same mesh within 0.5 %; both at or above the solid (a conforming
// displacement model's frequencies are upper bounds) and L16 closer at every mode.
TEST(ModalIBeam, LagrangeMatchesTheSolidInEveryFamily) {
  const auto ccx = calculix();
  const auto l9 = families(test::run_shipped_scene("ibeam_modal_l9.yaml"));
  const auto l16 = families(test::run_shipped_scene(
      "ibeam_modal_l9.yaml",
      {{"sections.ibeam.mesh", "{element: L16, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}"}}));
  ASSERT_EQ(l9.size(), 12u);
  for (const auto& [key, f9] : l9) {
    ASSERT_TRUE(ccx.count(key)) << key << " is not among the solid's modes";
    ASSERT_TRUE(l16.count(key)) << key;
    const auto [ref, unc] = ccx.at(key);
    const double f16 = l16.at(key);
    std::printf("[ modal I-beam ] %-12s L9 %9.3f  L16 %9.3f  CalculiX %9.3f ± %.3f Hz  (%+.3f %%, %+.3f %%)\n", key.c_str(),
                f9, f16, ref, unc, 100 * (f9 / ref - 1), 100 * (f16 / ref - 1));
    EXPECT_NEAR(f9 / ref, 1.0, 0.015) << key;
    EXPECT_NEAR(f16 / ref, 1.0, 0.005) << key;
    EXPECT_GE(f9, ref - unc) << key;
    EXPECT_GE(f16, ref - unc) << key;
    EXPECT_LE(f16, f9) << key;
  }
}

// Expected: TE-2 … TE-5 (nested spaces) lower every one of the first five bending frequencies
// monotonically, TE-5 within 1 % of the solid; no Taylor model up to TE-4 has a mode within 20 % of
// the solid's first torsional mode (the open section's warping needs the section's own shape).
TEST(ModalIBeam, TaylorConvergesInBendingAndMissesOpenSectionTorsion) {
  const auto ccx = calculix();
  const std::vector<std::string> keys{"bending_x_1", "bending_z_1", "bending_x_2", "bending_z_2", "bending_x_3"};
  std::map<std::string, double> previous;
  for (int n = 2; n <= 5; ++n) {
    const nlohmann::json r =
        test::run_shipped_scene("ibeam_modal_te.yaml",
                                {{"bodies.beam.expansion", "{type: taylor, order: " + std::to_string(n) + "}"}});
    const auto f = families(r);
    for (const auto& key : keys) {
      ASSERT_TRUE(f.count(key)) << "TE-" << n << " " << key;
      std::printf("[ modal I-beam ] TE-%d %-12s %9.3f Hz (CalculiX %9.3f)\n", n, key.c_str(), f.at(key), ccx.at(key).first);
      if (previous.count(key)) EXPECT_LE(f.at(key), previous.at(key) * (1 + 1e-12)) << "TE-" << n << " " << key;
      previous[key] = f.at(key);
      if (n == 5) EXPECT_NEAR(f.at(key) / ccx.at(key).first, 1.0, 0.01) << key;
    }
    if (n <= 4)
      for (const auto& m : r["modal"]["modes"])
        EXPECT_GT(std::abs(m["frequency_hz"].get<double>() / ccx.at("torsion_1").first - 1), 0.2)
            << "TE-" << n << " mode " << m["mode"];
  }
}
