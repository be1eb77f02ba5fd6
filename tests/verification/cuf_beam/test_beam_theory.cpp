// Requirements (verification): CUF beams against closed forms.
//  - slender square cantilever (L/h = 100) under a tip shear: TE-2, TE-3 and LE (L9) tip deflection
//    within 0.5 % of Timoshenko; TE-1 with the Poisson correction within 0.5 % of Euler–Bernoulli
//    plus shear; TE-1 without it locks (stiffer by more than 10 %).
//  - uniform axial load: strain u_y(L) − u_y(L/2) = F (L/2)/(EA) within 0.1 % (away from the clamp).
//  - torsion of a thin circular tube (LE): twist at mid-span within 1 % of T y/(G J).
//  - slender beams with B2 lock in shear with full integration; selective integration cures it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/scene.hpp"
#include "tests/support/meshes.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

nlohmann::json run_scene(const std::string& text, const std::vector<Override>& overrides = {}) {
  return test::run_scene_text(test::make_test_kernel(), text, overrides).results;
}

double probe(const nlohmann::json& r, const std::string& name, int c) {
  return r["probes"][name]["displacement"][c].get<double>();
}

constexpr double kE = 70000, kNu = 0.3, kL = 100, kP = 1;

const char* kCantilever = R"(
materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3}
sections:
  sq: {type: test_rectangle, x: [-0.5, 0.5], z: [-0.5, 0.5], nx: 2, nz: 2, order: 2}
bodies:
  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},
         axis: {from: 0, to: 100, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: surface_traction, body: beam, y: 100, total_force: [0, 0, -1]}
probes:
  tip: [0, 100, 0]
  mid: [0, 50, 0]
)";

}  // namespace

TEST(BeamTheory, SlenderCantileverMatchesTimoshenko) {
  const double i = 1.0 / 12, a = 1.0, g = kE / (2 * (1 + kNu));
  const double kappa = 10 * (1 + kNu) / (12 + 11 * kNu);  // Timoshenko's rectangle factor
  const double eb = kP * kL * kL * kL / (3 * kE * i);
  const double timoshenko = eb + kP * kL / (kappa * g * a);
  const double eb_shear_te1 = eb + kP * kL / (g * a);  // TE-1: uniform shear strain (κ = 1)
  struct Case {
    std::string name;
    std::vector<Override> set;
    double reference;
  };
  const std::vector<Case> cases{
      {"TE-2", {}, timoshenko},
      {"TE-3", {{"bodies.beam.expansion.order", "3"}}, timoshenko},
      {"LE-L9", {{"bodies.beam.expansion", "{type: lagrange}"}}, timoshenko},
      {"TE-1 corrected", {{"bodies.beam.expansion.order", "1"}}, eb_shear_te1},
  };
  for (auto c : cases) {
    // A full 3D law at a clamp restrains the Poisson contraction: a boundary layer about h long
    // that 10 B4 elements of length 10h miss by 0.6 % (TE-2 and LE alike; 40 elements: 0.17 %,
    // 80: 0.11 %). 40 elements resolve it well enough for the 0.5 % check.
    c.set.push_back({"bodies.beam.axis.elements", "40"});
    auto r = run_scene(kCantilever, c.set);
    const double w = -probe(r, "tip", 2);
    EXPECT_NEAR(w / c.reference, 1.0, 0.005) << c.name << ": " << w << " vs " << c.reference;  // 0.5 %
  }
  // Poisson locking: TE-1 with the full 3D law is markedly too stiff.
  auto locked =
      run_scene(kCantilever, {{"bodies.beam.expansion.order", "1"}, {"bodies.beam.expansion.poisson_correction", "off"}});
  EXPECT_LT(-probe(locked, "tip", 2), 0.9 * eb);
  auto corrected = run_scene(kCantilever, {{"bodies.beam.expansion.order", "1"}});
  EXPECT_EQ(corrected["bodies"]["beam"]["poisson_correction"], true);
}

TEST(BeamTheory, AxialLoadStrainAwayFromClamp) {
  const double f = 1000, ea = kE * 1.0;
  for (const char* expansion : {"{type: taylor, order: 1}", "{type: taylor, order: 2}", "{type: lagrange}"}) {
    auto r = run_scene(kCantilever, {{"bodies.beam.expansion", expansion}, {"loads.0.total_force", "[0, 1000, 0]"}});
    const double du = probe(r, "tip", 1) - probe(r, "mid", 1);
    EXPECT_NEAR(du / (f * 50 / ea), 1.0, 0.001) << expansion;  // 0.1 %
  }
}

TEST(BeamTheory, TorsionOfCircularTube) {
  const double r_in = 0.8, r_out = 1.0, l = 20, force = 10;
  const std::string scene = R"(
materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3}
sections:
  tube: {type: test_annulus, r_in: 0.8, r_out: 1.0, nr: 2, nt: 16, order: 2}
bodies:
  shaft: {type: cuf_beam, section: tube, material: al, expansion: {type: lagrange},
          axis: {from: 0, to: 20, elements: 8, element: B4}}
constraints:
  - {type: clamp, body: shaft, at: {y: 0}}
loads:
  - {type: point_force, at: [1, 20, 0], force: [0, 0, 10]}
  - {type: point_force, at: [-1, 20, 0], force: [0, 0, -10]}
  - {type: point_force, at: [0, 20, 1], force: [-10, 0, 0]}
  - {type: point_force, at: [0, 20, -1], force: [10, 0, 0]}
probes:
  top: [0, 10, 1]
  side: [1, 10, 0]
)";
  auto r = run_scene(scene);
  const double torque = -4 * r_out * force;  // about +y
  const double g = kE / (2 * (1 + kNu));
  const double j = std::numbers::pi * (std::pow(r_out, 4) - std::pow(r_in, 4)) / 2;
  const double expected = torque * (l / 2) / (g * j);
  // Rotation θ about y: u_x = θ z, u_z = −θ x.
  EXPECT_NEAR(probe(r, "top", 0) / r_out / expected, 1.0, 0.01);    // 1 %
  EXPECT_NEAR(-probe(r, "side", 2) / r_out / expected, 1.0, 0.01);  // 1 %
  (void)l;
}

TEST(BeamTheory, ShearLockingOfSlenderB2AndItsCure) {
  // L/h = 1000 with 20 B2 elements: full integration locks, selective integration recovers the
  // Euler–Bernoulli deflection within 1 %.
  const double h = 0.1, l = 100, i = h * h * h * h / 12;
  const double eb = kP * l * l * l / (3 * kE * i);
  const std::vector<Override> base{{"sections.sq.x", "[-0.05, 0.05]"},
                                   {"sections.sq.z", "[-0.05, 0.05]"},
                                   {"bodies.beam.axis.element", "B2"},
                                   {"bodies.beam.axis.elements", "20"},
                                   {"bodies.beam.expansion.order", "1"}};
  auto full = run_scene(kCantilever, base);
  auto sel = base;
  sel.push_back({"bodies.beam.axis.integration", "selective"});
  auto cured = run_scene(kCantilever, sel);
  EXPECT_LT(-probe(full, "tip", 2), 0.5 * eb);           // locked
  EXPECT_NEAR(-probe(cured, "tip", 2) / eb, 1.0, 0.01);  // cured, 1 %
}

TEST(BeamTheory, UniformLineLoadMatchesClosedForm) {
  // q along the whole slender cantilever: w(L) = q L⁴/(8 E I) (+ shear q L²/(2 κ G A), ~1e-4 here).
  const double q = 0.01, i = 1.0 / 12, g = kE / (2 * (1 + kNu)), kappa = 10 * (1 + kNu) / (12 + 11 * kNu);
  const double expected = q * std::pow(kL, 4) / (8 * kE * i) + q * kL * kL / (2 * kappa * g);
  auto r = run_scene(kCantilever,
                     {{"bodies.beam.axis.elements", "40"},
                      {"loads.0",
                       "{type: line_load, body: beam, at: [0, 0], from: 0, to: 100, force_per_length: [0, 0, -0.01]}"}});
  EXPECT_NEAR(-probe(r, "tip", 2) / expected, 1.0, 0.005);  // 0.5 %
  EXPECT_NEAR(r["loads"]["applied_force"][2].get<double>(), -q * kL, 1e-12);
}
