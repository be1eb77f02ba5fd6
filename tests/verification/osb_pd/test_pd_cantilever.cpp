// Requirement (verification): a PD cantilever block against a converged 3D solid model
// computed independently (CalculiX C3D20, tests/verification/reference/pd_cantilever/); document
// the remaining difference and its cause.
//
// The scene share/scenes/pd_cantilever.yaml (10 × 40 × 10 mm, Δx = 1, δ = 2Δx, OSB-PD without
// partial volumes or surface correction, clamped through a fictitious layer y ∈ [−δ, 0], 100 N in −z
// spread over the slab y ∈ [39, 40]) is compared with the continuum block clamped on y = 0 under
// the same uniform body force on the slab (reference.json, converged to < 0.2 %).
//
// The PD block is much stiffer than the continuum (PD/CalculiX 0.781 at Δx = 1, 0.828 at Δx = 0.5;
// 0.865 with partial volumes, 0.884 with the energy correction, 0.940 with both). Known causes, none of
// which a tolerance could be derived from a priori:
//  - surface effect: within δ of a free face the families are truncated and, at δ = 2Δx on the
//    cubic lattice, too stiff (tests/verification/osb_pd/test_pd_bar.cpp); bending loads exactly the
//    outer fibres, and the skin of thickness δ = 2 mm is 40 % of this 10 mm section;
//  - the nonlocal clamp: bonds reach up to δ into the fixed layer, which clamps the particles of
//    y ∈ [0, δ] harder than a local clamp on the face y = 0;
//  - the lattice error of the bulk moduli at δ = 2Δx without partial volumes (does not vanish at
//    fixed δ/Δx).
// So the test asserts the claims that follow from these causes and can fail: (1) the PD block is
// stiffer than the continuum (every cause stiffens), and (2) halving Δx at fixed δ/Δx (skin and
// clamp-layer effects ∝ Δx) brings the PD slab deflection closer to the CalculiX value. No
// tolerance on the Δx = 1 difference is asserted; its value is printed and documented in
// docs/pd.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/particle_set.hpp"
#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

nlohmann::json reference() {
  std::ifstream in(test::source_path("tests/verification/reference/pd_cantilever/reference.json"));
  return nlohmann::json::parse(in);
}

struct PdResult {
  double tip_uz;        // the scene's probe `tip`
  double slab_mean_uz;  // volume mean of u_z over the particles of the loaded slab y ∈ [39, 40]
};

PdResult run_block(double dx, const char* correction = "none") {
  Kernel k = test::make_kernel();
  const auto dir = test::temp_dir("verif_pd_cantilever");
  const double delta = 2 * dx;
  std::vector<Override> ov{{"bodies.block.surface_correction", correction}};
  if (dx != 1.0) {
    char buf[200];
    ov.push_back({"bodies.block.spacing", std::to_string(dx)});
    std::snprintf(buf, sizeof buf, "[0, %.17g, 0]", -delta);
    ov.push_back({"bodies.block.region.min", buf});
    std::snprintf(buf, sizeof buf, "[%.17g, 0]", -delta);
    ov.push_back({"constraints.0.at.y", buf});
    // (5.5, 39.5, 5.5) is a cell corner at Δx = 0.5: probe a particle instead.
    std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", 5.5 - dx / 2, 39.5 + dx / 2, 5.5 - dx / 2);
    ov.push_back({"probes.tip.at", buf});
    // 96000 unknowns: CG preconditioned by the factor of the bond part (range δ) takes a few
    // seconds; incomplete Cholesky took ~35 s, the direct solve ~100 s (the same u_z to 7 digits).
    ov.push_back({"solver", "{type: cg, preconditioner: bond_factor, tolerance: 1e-9}"});
  }
  auto scene = k.load(test::source_path("share/scenes/pd_cantilever.yaml"), ov);
  RunOptions o;
  o.out_dir = dir / "out";
  o.verbosity = 0;
  o.show_progress = false;
  RunResult r = k.run(scene, o);
  const auto& body = *r.bodies.at(0);
  const auto* ps = dynamic_cast<const ParticleSet*>(&body);
  EXPECT_NE(ps, nullptr);
  const Eigen::VectorXd u = r.body_displacement(body);
  Region slab;
  slab.bounds[1] = {39, 40};
  double s = 0, v = 0;
  for (std::size_t p : ps->particles_in(slab, 1e-9 * dx)) {
    s += ps->particle_volumes()[p] * u[Eigen::Index(3 * p + 2)];
    v += ps->particle_volumes()[p];
  }
  EXPECT_NEAR(v, 100.0, 1e-9);
  PdResult out{r.results.probes.at("tip").displacement[2], s / v};
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace

TEST(PdCantilever, AgainstCalculixAndConvergesUnderRefinement) {
  const nlohmann::json ref = reference();
  ASSERT_TRUE(ref["converged"].get<bool>());
  const double ccx_tip = ref["reference"]["tip"]["uz"];
  const double ccx_slab1 = ref["reference"]["slab_particle_mean_uz"]["dx_1"];
  const double ccx_slab05 = ref["reference"]["slab_particle_mean_uz"]["dx_0.5"];

  const PdResult c = run_block(1.0);
  const PdResult f = run_block(0.5);
  const double ratio_tip = c.tip_uz / ccx_tip;
  const double ratio1 = c.slab_mean_uz / ccx_slab1, ratio05 = f.slab_mean_uz / ccx_slab05;
  std::printf("CalculiX C3D20: tip u_z %.6e, slab mean at the dx = 1 / 0.5 particles %.6e / %.6e mm\n", ccx_tip, ccx_slab1,
              ccx_slab05);
  std::printf("PD dx = 1:   tip u_z %.6e (PD/ccx %.4f), slab mean %.6e (PD/ccx %.4f)\n", c.tip_uz, ratio_tip, c.slab_mean_uz,
              ratio1);
  std::printf("PD dx = 0.5: slab mean %.6e (PD/ccx %.4f)\n", f.slab_mean_uz, ratio05);

  // (1) Every known cause stiffens: the PD block deflects less than the continuum, in the same
  // direction (no tolerance: a sign claim).
  EXPECT_GT(ratio_tip, 0.0);
  EXPECT_LT(ratio_tip, 1.0);
  EXPECT_GT(ratio1, 0.0);
  EXPECT_LT(ratio1, 1.0);
  // (2) Refinement at fixed δ/Δx shrinks the skin and clamp-layer effects: the gap to CalculiX
  // falls (a claim that can fail; the lattice part of the error stays, so no rate is asserted).
  EXPECT_LT(std::abs(ratio05 - 1), std::abs(ratio1 - 1));
}

TEST(PdCantilever, AffineCorrectionAgainstCalculix) {
  // surface_correction: affine makes every family exact for affine fields (faces included), which
  // removes the surface and lattice stiffening above. What remains is of the other sign and first
  // order in δ: in bending the strain varies across a family, and the one-sided family of a surface
  // particle fits the strain at its centroid, about δ/3 inside the outer fibre, so the block is
  // softer than the continuum. Asserted: within 5 % of CalculiX at Δx = 1 (measured 4 %, against
  // 22 % without the correction), and closer at Δx = 0.5 (δ halves).
  const nlohmann::json ref = reference();
  const double ccx_slab1 = ref["reference"]["slab_particle_mean_uz"]["dx_1"];
  const double ccx_slab05 = ref["reference"]["slab_particle_mean_uz"]["dx_0.5"];
  const PdResult c = run_block(1.0, "affine");
  const PdResult f = run_block(0.5, "affine");
  const double ratio1 = c.slab_mean_uz / ccx_slab1, ratio05 = f.slab_mean_uz / ccx_slab05;
  std::printf("PD affine dx = 1:   tip u_z %.6e (PD/ccx %.4f), slab mean PD/ccx %.4f\n", c.tip_uz,
              c.tip_uz / ref["reference"]["tip"]["uz"].get<double>(), ratio1);
  std::printf("PD affine dx = 0.5: slab mean PD/ccx %.4f\n", ratio05);
  EXPECT_LT(std::abs(ratio1 - 1), 0.05);
  EXPECT_LT(std::abs(ratio05 - 1), std::abs(ratio1 - 1));
}
