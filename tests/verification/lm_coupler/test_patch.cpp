// Requirements (verification): a straight prismatic bar modelled FE–PD–FE (the PD block
// replaces the whole section over 40 ≤ y ≤ 60 and is tied through its end layers): both solution
// paths (elimination + CHOLMOD, saddle point + UMFPACK) agree to 1e-8 in u and λ, the interface
// forces on each side of the block equal the load that passes through it (to 1e-6), the interface
// zone is exactly the two end layers, and the coupled bar reproduces the FE-only bar within 1 %
// inside the PD zone and 0.5 % at the tip, under axial load and under bending.
//
// The block is the seed's PD (δ = 2Δx, here Δx = 0.5: 8 × 8 particles across the 4 × 4 section)
// with partial volumes and surface_correction: affine. Without the correction the same bar is 3 %
// stiffer at the tip (axial): the PD block's own error near its faces (at δ = 2Δx nearly every
// particle of this section is within δ of a face), not the coupling's; the test prints the ratios.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/scene.hpp"
#include "plugins/osb_pd/pd_body.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

const char* kFe = R"(
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  sq: {type: rectangle, width: 4, height: 4, mesh: {element: L9, divisions: {x: 2, z: 2}}}
bodies:
  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},
         axis: {from: 0, to: 100, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: surface_traction, body: beam, y: 100, total_force: [0, 10, 0]}
probes:
  tip: [0, 100, 0]
  in_pd: [0.25, 50, 0.25]
)";

const char* kCoupledExtra = R"(
  block: {type: osb_pd, material: al, spacing: 0.5, horizon_factor: 2, partial_volumes: true,
          surface_correction: affine, region: {type: box, min: [-2, 39.75, -2], max: [2, 60.25, 2]}}
couplings:
  - {type: lagrange_multiplier, bodies: [beam, block]}
)";

std::string coupled() {
  std::string s = kFe;
  const std::string axis = "axis: {from: 0, to: 100, elements: 10, element: B4}}";
  s.replace(
      s.find(axis), axis.size(),
      "axis: {from: 0, to: 100, elements: 10, element: B4},\n         remove: [{parts: [section], from: 40, to: 60}]}" +
          std::string(kCoupledExtra));
  s.replace(s.find("in_pd: [0.25, 50, 0.25]"), 23, "in_pd: {at: [0.25, 50, 0.25], body: block}");
  return s;
}

RunResult run(const std::string& text, const std::vector<Override>& ov) {
  return test::run_scene_text(test::make_kernel(), text, ov);
}

double u(const RunResult& r, const char* probe, int c) { return r.results.probes.at(probe).displacement[c]; }

}  // namespace

TEST(CouplingPatch, ReproducesTheFeBarAndCarriesTheLoadThroughTheBlock) {
  struct Case {
    const char* name;
    std::vector<Override> set;
    int c;
  };
  for (const Case& c : {Case{"axial", {}, 1}, Case{"bending", {{"loads.0.total_force", "[0, 0, -1]"}}, 2}}) {
    RunResult fe = run(kFe, c.set);
    RunResult cp = run(coupled(), c.set);
    const double tip = u(cp, "tip", c.c) / u(fe, "tip", c.c), in_pd = u(cp, "in_pd", c.c) / u(fe, "in_pd", c.c);
    std::printf("[ coupled / FE-only ] %s: tip %.5f, in PD zone %.5f\n", c.name, tip, in_pd);
    EXPECT_NEAR(tip, 1.0, 0.005) << c.name;
    EXPECT_NEAR(in_pd, 1.0, 0.01) << c.name;
    // The block carries the whole load: what enters at one end leaves at the other.
    const nlohmann::json cj = nlohmann::json(cp.results)["couplings"][0];
    const double load = c.c == 1 ? 10.0 : -1.0;
    EXPECT_NEAR(cj["force_on_particles_below_mid_y"][c.c].get<double>(), -load, 1e-6 * std::abs(load)) << c.name;
    EXPECT_NEAR(cj["force_on_particles_above_mid_y"][c.c].get<double>(), load, 1e-6 * std::abs(load)) << c.name;
    EXPECT_EQ(cj["interface_particles"], 2 * 64);
  }
}

TEST(CouplingPatch, EliminationAndSaddlePointAgree) {
  const std::vector<Override> bend{{"loads.0.total_force", "[0, 0, -1]"}};
  auto saddle = bend;
  saddle.push_back({"solver", "{type: umfpack, constraints: saddle_point}"});
  RunResult e = run(coupled(), bend);
  RunResult s = run(coupled(), saddle);
  EXPECT_EQ(s.results.solver.constraint_method, "saddle_point");
  EXPECT_LT((e.solution.u - s.solution.u).norm() / s.solution.u.norm(), 1e-8);
  ASSERT_EQ(e.solution.lambda.size(), s.solution.lambda.size());
  double lmax = 0, dmax = 0;
  for (std::size_t k = 0; k < e.solution.lambda.size(); ++k) {
    lmax = std::max(lmax, std::abs(s.solution.lambda[k]));
    dmax = std::max(dmax, std::abs(e.solution.lambda[k] - s.solution.lambda[k]));
  }
  EXPECT_LT(dmax, 1e-8 * lmax);
}

// CG preconditioned by the factor of the bond part (solver cg, preconditioner bond_factor): under
// elimination the operator P is reduced with the same W as K; the iteration reaches the direct
// answer on the affine-corrected, partial-volume block. The tolerance is a relative residual; this
// slender coupled system's floor is ≈ 1e-10 (the direct solution's own, at backward error 5e-17).
TEST(CouplingPatch, BondFactorCgUnderEliminationAgreesWithCholmod) {
  const std::vector<Override> bend{{"loads.0.total_force", "[0, 0, -1]"}};
  auto cg = bend;
  cg.push_back({"solver", "{type: cg, preconditioner: bond_factor, tolerance: 1e-9}"});
  RunResult d = run(coupled(), bend);
  RunResult c = run(coupled(), cg);
  EXPECT_EQ(c.results.solver.name, "cg");
  EXPECT_EQ(c.results.solver.constraint_method, "eliminate");
  const double diff = (c.solution.u - d.solution.u).norm() / d.solution.u.norm();
  const long it = c.results.solver.iterations;
  std::printf("[ bond_factor CG, coupled bar ] %ld iterations to 1e-9, u differs from CHOLMOD's by %.2e\n", it, diff);
  EXPECT_LT(diff, 1e-7);
  EXPECT_LE(it, 40);
  EXPECT_LT(double(c.results.assembly.preconditioner_operator->matrix_nnz), 0.6 * double(c.results.assembly.matrix_nnz));
  // Asked for a residual below the floor: accepted once the backward error is at round-off.
  cg.back() = {"solver", "{type: cg, preconditioner: bond_factor, tolerance: 1e-12}"};
  RunResult f = run(coupled(), cg);
  std::printf("[ bond_factor CG, coupled bar ] tolerance 1e-12: residual %.2e, backward error %.2e\n",
              f.results.solver.residual, f.results.solver.backward_error);
  EXPECT_LE(f.results.solver.backward_error, 1e-14);
  EXPECT_GT(f.results.solver.residual, 1e-11);  // the floor: the acceptance path was taken
  EXPECT_LT((f.solution.u - d.solution.u).norm() / d.solution.u.norm(), 1e-9);
}

TEST(CouplingPatch, StressContinuityAcrossTheInterface) {
  // σyy and σyz on planes y = y0 across the block, from the PD side as the force-state flux (every
  // bond crossing the plane carries its force state's force, placed where it crosses:
  // pd::forces_across_plane) and from the FE side as the beam's stress at the interface y = 40.
  // Resultants: the flux is the PD block's own internal force, so it must carry exactly the
  // statics of the cantilever — N = 10 (axial case), V = −1 and M(y0) = 100 − y0 (bending case) —
  // on every plane, to solver accuracy (asserted to 1e-6), independently of either model's
  // stiffness. The beam's sampled σyy at y = 40 integrates to the same N and M within 1 %
  // (asserted; its σyz resultant, printed, is 2 % low: TE-2 shear stress from displacements).
  // Distribution: the PD traction per cell (0.5 × 0.5, one cell per particle column) and the beam's
  // σyy at the cell centres, each against Saint-Venant's σyy = N/A + M(y) z/I, as RMS differences
  // relative to the RMS of the closed form. Asserted: PD below 15 % on the plane just inside the
  // tied end layer (the layer follows the beam's kinematics, its bonds to the block are one-sided),
  // below 10 % at mid-block (measured 8.6 / 10.6 % and 5.9 / 7.9 %, axial / bending: the flux of
  // bonds up to δ long is smeared over neighbouring cells, most in the outer ones); the beam below
  // 2 % (its σyy at y = 40 is slightly perturbed by the tie forces).
  struct Case {
    const char* name;
    std::vector<Override> set;
  };
  for (const Case& c : {Case{"axial", {}}, Case{"bending", {{"loads.0.total_force", "[0, 0, -1]"}}}}) {
    const bool bending = std::string(c.name) == "bending";
    RunResult cp = run(coupled(), c.set);
    const Body& beam = *cp.bodies[0];
    const auto* block = dynamic_cast<const pd::PdBody*>(cp.bodies[1].get());
    ASSERT_NE(block, nullptr);
    const Eigen::VectorXd ub = cp.body_displacement(beam), up = cp.body_displacement(*block);
    const std::span<const double> sb(ub.data(), static_cast<std::size_t>(ub.size()));
    const std::span<const double> sp(up.data(), static_cast<std::size_t>(up.size()));
    // Beam side at y = 40: resultants and σyy at the cell centres.
    constexpr int kCells = 8;
    constexpr double kCell = 0.5, kArea = kCell * kCell;
    double n_fe = 0, v_fe = 0, m_fe = 0;
    std::array<double, kCells * kCells> s_fe{};
    for (int ix = 0; ix < kCells; ++ix)
      for (int iz = 0; iz < kCells; ++iz) {
        const double x = -2 + kCell * (ix + 0.5), z = -2 + kCell * (iz + 0.5);
        s_fe[ix * kCells + iz] = (*beam.sample(Vec3(x, 40, z), sb).stress)[1];
        // Resultants by 2 × 2 Gauss points per cell (exact for the beam's polynomial stresses).
        for (double gx : {-1.0, 1.0})
          for (double gz : {-1.0, 1.0}) {
            const double px = x + gx * kCell / (2 * std::sqrt(3.0)), pz = z + gz * kCell / (2 * std::sqrt(3.0));
            const Vec6 st = *beam.sample(Vec3(px, 40, pz), sb).stress;
            n_fe += st[1] * kArea / 4;
            v_fe += st[5] * kArea / 4;
            m_fe += st[1] * pz * kArea / 4;
          }
      }
    // Saint-Venant: σyy = N/A + M z/I on the 4 × 4 section.
    const double area = 16, inertia = 4.0 * 64.0 / 12.0;
    auto closed_form = [&](double y, double z) { return bending ? (100.0 - y) * z / inertia : 10.0 / area; };
    auto rms_against_closed_form = [&](const std::array<double, kCells * kCells>& s, double y) {
      double d2 = 0, r2 = 0;
      for (int ix = 0; ix < kCells; ++ix)
        for (int iz = 0; iz < kCells; ++iz) {
          const double ref = closed_form(y, -2 + kCell * (iz + 0.5));
          d2 += (s[ix * kCells + iz] - ref) * (s[ix * kCells + iz] - ref);
          r2 += ref * ref;
        }
      return std::sqrt(d2 / r2);
    };
    const double rms_fe = rms_against_closed_form(s_fe, 40);
    EXPECT_LT(rms_fe, 0.02) << c.name;
    if (bending) {
      EXPECT_NEAR(m_fe / 60.0, 1.0, 0.01);
    } else {
      EXPECT_NEAR(n_fe / 10.0, 1.0, 0.01);
    }
    for (double y0 : {40.25, 44.25, 50.25, 56.25}) {
      const auto cut = pd::forces_across_plane(block->model(), sp, 1, y0);
      Vec3 f = Vec3::Zero();
      double m = 0;
      std::array<double, kCells * kCells> s_pd{};
      for (const pd::CutForce& b : cut) {
        f += b.force;
        m += b.force[1] * b.at[2];
        const int ix = std::clamp(int(std::floor((b.at[0] + 2) / kCell)), 0, kCells - 1);
        const int iz = std::clamp(int(std::floor((b.at[2] + 2) / kCell)), 0, kCells - 1);
        s_pd[ix * kCells + iz] += b.force[1] / kArea;
      }
      const double rms = rms_against_closed_form(s_pd, y0);
      std::printf(
          "[ stress continuity ] %s, y0 = %.2f: PD flux N %.6f V %.6f M %.6f (%zu bonds); beam at 40: N %.4f V %.4f "
          "M %.4f; sigma_yy RMS vs Saint-Venant: PD %.1f %%, beam (y = 40) %.1f %%\n",
          c.name, y0, f[1], f[2], m, cut.size(), n_fe, v_fe, m_fe, 100 * rms, 100 * rms_fe);
      if (bending) {
        EXPECT_NEAR(f[2], -1.0, 1e-6) << y0;
        EXPECT_NEAR(m, 100.0 - y0, 1e-6 * 60) << y0;
        EXPECT_NEAR(f[1], 0.0, 1e-6) << y0;
      } else {
        EXPECT_NEAR(f[1], 10.0, 1e-5) << y0;
        EXPECT_NEAR(f[2], 0.0, 1e-6) << y0;
      }
      if (y0 < 41) EXPECT_LT(rms, 0.15) << c.name << " y0 = " << y0;
      if (std::abs(y0 - 50.25) < 1e-9) EXPECT_LT(rms, 0.10) << c.name << " y0 = " << y0;
    }
  }
}

namespace {

/// A PD block (Δx = 0.5, δ = 2Δx, affine) of the 4 × 4 section over [y0, y1].
std::string block(const char* name, double y0, double y1) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "  %s: {type: osb_pd, material: al, spacing: 0.5, horizon_factor: 2, partial_volumes: true,\n"
                "       surface_correction: affine, region: {type: box, min: [-2, %g, -2], max: [2, %g, 2]}}\n",
                name, y0 - 0.25, y1 + 0.25);
  return buf;
}

const char* kHead = R"(
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  sq: {type: rectangle, width: 4, height: 4, mesh: {element: L9, divisions: {x: 2, z: 2}}}
)";

}  // namespace

TEST(CouplingPatch, SeveralBlocksPerBeamAndABeamInSeveralBodies) {
  // (a) one beam with two PD blocks (20..30 and 60..70), two couplings; (b) the beam split into two
  // bodies (0..40 and 60..100) joined only through one block (40..60), each piece tied to it by its
  // own coupling. Both must reproduce the FE-only bar like the single block does — 0.5 % at the tip
  // per block, since each block's own PD error adds to the tip displacement (two blocks: 1 %;
  // measured 0.74 % axial) — and every coupling's interface forces must carry the tip load through.
  const std::string two_blocks =
      std::string(kHead) +
      "bodies:\n"
      "  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},\n"
      "         axis: {from: 0, to: 100, elements: 10, element: B4},\n"
      "         remove: [{parts: [section], from: 20, to: 30}, {parts: [section], from: 60, to: 70}]}\n" +
      block("b1", 20, 30) + block("b2", 60, 70) +
      "couplings:\n  - {type: lagrange_multiplier, bodies: [beam, b1]}\n  - {type: lagrange_multiplier, bodies: [beam, b2]}\n"
      "constraints:\n  - {type: clamp, body: beam, at: {y: 0}}\n"
      "loads:\n  - {type: surface_traction, body: beam, y: 100, total_force: [0, 10, 0]}\n"
      "probes:\n  tip: [0, 100, 0]\n";
  const std::string split =
      std::string(kHead) +
      "bodies:\n"
      "  left: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},\n"
      "         axis: {from: 0, to: 40, elements: 4, element: B4}}\n"
      "  right: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},\n"
      "          axis: {from: 60, to: 100, elements: 4, element: B4}}\n" +
      block("mid", 40, 60) +
      "couplings:\n  - {type: lagrange_multiplier, bodies: [left, mid]}\n  - {type: lagrange_multiplier, bodies: [right, mid]}\n"
      "constraints:\n  - {type: clamp, body: left, at: {y: 0}}\n"
      "loads:\n  - {type: surface_traction, body: right, y: 100, total_force: [0, 10, 0]}\n"
      "probes:\n  tip: {at: [0, 100, 0], body: right}\n";
  for (const auto& [name, text] : {std::pair{"two blocks", two_blocks}, std::pair{"split beam", split}})
    for (int c : {1, 2}) {
      const std::vector<Override> set =
          c == 2 ? std::vector<Override>{{"loads.0.total_force", "[0, 0, -1]"}} : std::vector<Override>{};
      const double load = c == 1 ? 10.0 : -1.0;
      RunResult fe = run(kFe, set);
      RunResult cp = run(text, set);
      const double tip = u(cp, "tip", c) / u(fe, "tip", c);
      std::printf("[ coupled / FE-only ] %s, %s: tip %.5f\n", name, c == 1 ? "axial" : "bending", tip);
      const int blocks = std::string(name) == "two blocks" ? 2 : 1;
      EXPECT_NEAR(tip, 1.0, 0.005 * blocks) << name;
      const nlohmann::json couplings = nlohmann::json(cp.results)["couplings"];
      ASSERT_EQ(couplings.size(), 2u);
      for (const auto& cj : couplings) {
        // Each tie carries the load across: the particles it holds receive it in total (two-sided
        // block: ±load on its two ends; one-sided tie of the split beam: the load once).
        const double below = cj["force_on_particles_below_mid_y"][c].get<double>();
        const double above = cj["force_on_particles_above_mid_y"][c].get<double>();
        EXPECT_NEAR(std::abs(below) + std::abs(above), blocks * std::abs(load), 1e-6 * std::abs(load)) << name;
      }
    }
}

TEST(CouplingPatch, KinematicOnlySpanWithoutABlockIsAClearError) {
  // A kinematic_only span adds no stiffness; with no coupling to hold its nodes the system would be
  // singular. The beam names the problem before any factorization.
  try {
    run(kFe, {{"bodies.beam.kinematic_only", "[{from: 40, to: 60}]"}});
    ADD_FAILURE() << "accepted a kinematic_only span that nothing holds";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("kinematic_only"), std::string::npos) << m;
    EXPECT_NE(m.find("body 'beam'"), std::string::npos) << m;
  }
}
