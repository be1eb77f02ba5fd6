// Requirement: numerical stability on hard cases. Every case states its expected
// behaviour next to it and checks it; each prints one line "[hard] case: value, reference, error,
// backward error, rcond" so the numbers stay visible (collected in docs/hard_cases.md).
// References are closed forms (Euler–Bernoulli / Timoshenko, thin-tube torsion, affine fields that
// a peridynamic lattice reproduces exactly) or exact statements (a singular model is refused).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "core/assembly.hpp"
#include "core/dof_map.hpp"
#include "core/linear_solver.hpp"
#include "core/scene.hpp"
#include "plugins/osb_pd/pd_body.hpp"
#include "tests/support/meshes.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

constexpr double kE = 70000, kNu = 0.3;

nlohmann::json run_scene(const std::string& text, const std::vector<Override>& overrides = {}) {
  return test::run_scene_text(test::make_test_kernel(), text, overrides).results;
}

double tip_w(const nlohmann::json& r) { return -r["probes"]["tip"]["displacement"][2].get<double>(); }

/// Prints one line of the hard-case table and returns the relative error.
double report(const std::string& name, double value, double reference, const nlohmann::json& r) {
  const double err = value / reference - 1;
  std::printf("[hard] %-44s value %.6e  ref %.6e  err %+.2e  backward %.1e  rcond %.1e\n", name.c_str(), value, reference,
              err, r["solver"]["backward_error"].get<double>(), r["solver"]["rcond"].get<double>());
  return err;
}

/// Square h × h cantilever along y of length L under a tip shear of 1 N (test_rectangle: no gmsh).
std::string cantilever(double h, double l, double nu, const std::string& expansion, int elements, const std::string& element,
                       const std::string& integration, int cells = 2) {
  const std::string half = std::to_string(h / 2);
  return "materials:\n  m: {type: isotropic, youngs_modulus: 70000, poisson_ratio: " + std::to_string(nu) +
         "}\n"
         "sections:\n  sq: {type: test_rectangle, x: [-" +
         half + ", " + half + "], z: [-" + half + ", " + half + "], nx: " + std::to_string(cells) +
         ", nz: " + std::to_string(cells) +
         ", order: 2}\n"
         "bodies:\n  beam: {type: cuf_beam, section: sq, material: m, expansion: " +
         expansion + ",\n         axis: {from: 0, to: " + std::to_string(l) + ", elements: " + std::to_string(elements) +
         ", element: " + element + ", integration: " + integration +
         "}}\n"
         "constraints:\n  - {type: clamp, body: beam, at: {y: 0}}\n"
         "loads:\n  - {type: surface_traction, body: beam, y: " +
         std::to_string(l) +
         ", total_force: [0, 0, -1]}\n"
         "probes:\n  tip: [0, " +
         std::to_string(l) + ", 0]\n  top_mid: [0, " + std::to_string(l / 2) + ", " + half + "]\n";
}

/// Timoshenko tip deflection of a square cantilever under a tip shear P = 1 (κ of the rectangle).
double timoshenko(double h, double l, double nu, double kappa_override = 0) {
  const double i = h * h * h * h / 12, a = h * h, g = kE / (2 * (1 + nu));
  const double kappa = kappa_override > 0 ? kappa_override : 10 * (1 + nu) / (12 + 11 * nu);
  return l * l * l / (3 * kE * i) + l / (kappa * g * a);
}

}  // namespace

// ---- 1. Very slender beams, L/h = 1000: shear locking and its cure ---------------------------------
// Expected: with full axial integration B2 locks completely (tip deflection < 1 % of Euler–Bernoulli
// at 5 and 20 elements); B3 and B4 lock mildly once the expansion has a quadratic term (TE-2: more
// than 0.5 % too stiff at 5 elements). `integration: selective` cures it: B3/B4 within 1e-4 of
// Euler–Bernoulli (+ shear, 1e-6 here), B2 within 1e-4 of the selectively integrated linear
// element's closed form w_h/w = 1 − 1/(4n²) (n elements). The system's condition number grows like
// (L/h)⁴ (rcond tiny), yet the backward error stays at round-off (< 1e-14): the solve is stable, only
// the relative residual (~ε·cond) is large.
TEST(HardCases, SlenderBeamShearLockingAndCure) {
  const double h = 0.1, l = 100;
  for (int n : {5, 20}) {
    for (const char* el : {"B2", "B3", "B4"}) {
      for (int order : {1, 2}) {
        // TE-1 (Poisson-corrected) has a uniform shear strain: κ = 1.
        const double ref = timoshenko(h, l, kNu, order == 1 ? 1.0 : 0);
        const std::string ex = "{type: taylor, order: " + std::to_string(order) + "}";
        auto full = run_scene(cantilever(h, l, kNu, ex, n, el, "full", 1));
        auto sel = run_scene(cantilever(h, l, kNu, ex, n, el, "selective", 1));
        const std::string tag = std::string(el) + " TE-" + std::to_string(order) + " n=" + std::to_string(n);
        const double e_full = report("slender " + tag + " full", tip_w(full), ref, full);
        const double e_sel = report("slender " + tag + " selective", tip_w(sel), ref, sel);
        EXPECT_LT(full["solver"]["backward_error"].get<double>(), 1e-14) << tag;
        EXPECT_LT(sel["solver"]["backward_error"].get<double>(), 1e-14) << tag;
        if (std::string(el) == "B2") {
          EXPECT_LT(tip_w(full), 0.01 * ref) << tag;                            // locked
          EXPECT_NEAR(tip_w(sel) / ref, 1 - 1.0 / (4.0 * n * n), 1e-4) << tag;  // cured
        } else {
          if (order == 2 && n == 5) {
            EXPECT_LT(e_full, -0.005) << tag;  // mild locking
          }
          EXPECT_NEAR(e_sel, 0, 1e-4) << tag;  // cured
        }
      }
    }
  }
}

// ---- 2. Nearly incompressible material in TE and LE ------------------------------------------------
// Expected: bending of a slender cantilever (L/h = 100) is governed by E alone. Away from the clamp
// the bending strain ε_yy at mid-span on the top fibre equals M z/(E I) within 0.2 % for TE-2, TE-3
// and LE (L9, 2 × 2 cells) at ν = 0.45, 0.49, 0.499: no volumetric or Poisson locking. The tip
// deflection stays within 1 % of Timoshenko, 0.6 % to 1 % too stiff: the full 3D law at the clamp
// restrains the Poisson contraction over about one depth, and that boundary layer stiffens as ν → ½
// (it is physics of the clamped 3D solid, not a discretization error; 40 B4 elements resolve it).
// The bulk modulus grows like 1/(1 − 2ν) (50× from 0.45 to 0.499): rcond falls by more than 10×,
// and the backward error stays at round-off.
TEST(HardCases, NearlyIncompressibleBeams) {
  const double h = 1, l = 100;
  for (const char* ex : {"{type: taylor, order: 2}", "{type: taylor, order: 3}", "{type: lagrange}"}) {
    double rcond_045 = 0;
    for (double nu : {0.45, 0.49, 0.499}) {
      auto r = run_scene(cantilever(h, l, nu, ex, 40, "B4", "full"));
      char tag[96];
      std::snprintf(tag, sizeof tag, "nu=%.3f %s", nu, ex);
      const double err = report(tag, tip_w(r), timoshenko(h, l, nu), r);
      EXPECT_NEAR(err, 0, 0.01) << tag;
      // ε_yy = M z / (E I) with M = P (L − y) at y = L/2, z = h/2.
      const double eps = r["probes"]["top_mid"]["strain"][1].get<double>();
      const double eps_ref = 1.0 * (l / 2) * (h / 2) / (kE * h * h * h * h / 12);  // tension on top
      const double e_eps = report(std::string(tag) + " strain", eps, eps_ref, r);
      EXPECT_NEAR(e_eps, 0, 0.002) << tag;
      EXPECT_LT(r["solver"]["backward_error"].get<double>(), 1e-14) << tag;
      if (nu == 0.45) rcond_045 = r["solver"]["rcond"].get<double>();
      if (nu == 0.499) {
        EXPECT_LT(r["solver"]["rcond"].get<double>(), rcond_045 / 10) << tag;
      }
    }
  }
}

// ---- 3. Thin walls in LE: a circular tube with t/r = 1/100 -----------------------------------------
// Expected: LE with one L9 cell through the thickness and 32 around (cells 20 times longer than
// thick) gives the Saint-Venant twist T L/(G J), J = π(r_o⁴ − r_i⁴)/2, within 1 %, and the tip
// deflection in bending within 1 % of Timoshenko (I = π(r_o⁴ − r_i⁴)/4, thin-tube κ = 2(1+ν)/(4+3ν)).
TEST(HardCases, ThinWalledTubeLE) {
  const double r_out = 1.0, r_in = 0.99, l = 20, g = kE / (2 * (1 + kNu));
  const std::string head = R"(
materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3}
sections:
  tube: {type: test_annulus, r_in: 0.99, r_out: 1.0, nr: 1, nt: 32, order: 2}
bodies:
  shaft: {type: cuf_beam, section: tube, material: al, expansion: {type: lagrange},
          axis: {from: 0, to: 20, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: shaft, at: {y: 0}}
)";
  // Torsion: four tangential forces of 1 N at r_out on the free end.
  auto t = run_scene(head + R"(
loads:
  - {type: point_force, at: [1, 20, 0], force: [0, 0, 1]}
  - {type: point_force, at: [-1, 20, 0], force: [0, 0, -1]}
  - {type: point_force, at: [0, 20, 1], force: [-1, 0, 0]}
  - {type: point_force, at: [0, 20, -1], force: [1, 0, 0]}
probes:
  top: [0, 10, 1]
)");
  const double j = std::numbers::pi * (std::pow(r_out, 4) - std::pow(r_in, 4)) / 2;
  const double twist = 4 * r_out * 1.0 * (l / 2) / (g * j);  // about −y at mid-span
  const double e_t =
      report("thin tube t/r=1/100 torsion", -t["probes"]["top"]["displacement"][0].get<double>() / r_out, twist, t);
  EXPECT_NEAR(e_t, 0, 0.01);
  // Bending: a tip shear of 1 N spread over the end section.
  auto b = run_scene(head + R"(
loads:
  - {type: surface_traction, body: shaft, y: 20, total_force: [0, 0, -1]}
probes:
  tip: [1, 20, 0]
)");
  const double i = j / 2, a = std::numbers::pi * (r_out * r_out - r_in * r_in), kappa = 2 * (1 + kNu) / (4 + 3 * kNu);
  const double w = l * l * l / (3 * kE * i) + l / (kappa * g * a);
  const double e_b = report("thin tube t/r=1/100 bending", tip_w(b), w, b);
  EXPECT_NEAR(e_b, 0, 0.01);
  EXPECT_LT(b["solver"]["backward_error"].get<double>(), 1e-14);
}

// ---- 4. High Taylor orders, N = 8..10 ---------------------------------------------------------------
// Expected: the scaled, centred monomials keep TE-8..TE-10 usable: tip deflection of the L/h = 100
// cantilever within 0.5 % of Timoshenko (the same as TE-2), backward error at round-off, and rcond
// not more than ~1e4 below TE-2's (unscaled monomials x^a z^b of order 10 would lose ~20 digits).
TEST(HardCases, HighTaylorOrders) {
  const double h = 1, l = 100;
  auto te2 = run_scene(cantilever(h, l, kNu, "{type: taylor, order: 2}", 20, "B4", "full"));
  const double rcond2 = te2["solver"]["rcond"].get<double>();
  report("TE-2 (baseline for conditioning)", tip_w(te2), timoshenko(h, l, kNu), te2);
  for (int n : {8, 9, 10}) {
    auto r = run_scene(cantilever(h, l, kNu, "{type: taylor, order: " + std::to_string(n) + "}", 20, "B4", "full"));
    const double err = report("TE-" + std::to_string(n), tip_w(r), timoshenko(h, l, kNu), r);
    EXPECT_NEAR(err, 0, 0.005) << n;
    EXPECT_LT(r["solver"]["backward_error"].get<double>(), 1e-14) << n;
    EXPECT_GT(r["solver"]["rcond"].get<double>(), 1e-4 * rcond2) << n;
  }
}

// ---- 5. Peridynamics: nearly incompressible, δ = Δx and δ = 4Δx -----------------------------------
namespace {

struct PatchResult {
  double error;  // max |u − H x| over the free particles / max |H x|
  SolveStats stats;
  std::size_t free_particles;
};

/// Patch test: a cube of n³ particles; every particle closer than `layer` to the surface is given
/// the affine displacement u = H x, the others are solved for. With layer >= 2 × (family reach),
/// every free particle and each of its neighbours has a complete family, so the lattice's forces
/// cancel for an affine field by symmetry and u = H x is the exact solution: any error is the solve's.
PatchResult patch_test(int n, double factor, double nu, bool partial, double layer, const Eigen::Matrix3d& h) {
  const double dx = 1;
  pd::PdOptions o;
  o.youngs_modulus = kE;
  o.poisson_ratio = nu;
  o.horizon = factor * dx;
  o.partial_volumes = partial;
  pd::PdBody body("cube", grid_in_box({dx, std::nullopt}, Vec3::Zero(), Vec3::Constant(n * dx)), o);
  const auto x = body.particle_positions();
  DofMap dofs({&body});
  std::vector<std::size_t> free;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const double edge = std::min(x[p].minCoeff(), n * dx - x[p].maxCoeff());
    if (edge < layer) {
      const Vec3 u = h * x[p];
      for (int c = 0; c < 3; ++c) dofs.fix(body, 3 * p + c, u[c]);
    } else {
      free.push_back(p);
    }
  }
  dofs.finalize();
  SystemAssembler as(dofs);
  as.build_pattern();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(Eigen::Index(dofs.free_count()));
  as.fill(f);  // moves the prescribed values to the right-hand side
  PatchResult r;
  r.free_particles = free.size();
  Eigen::VectorXd sol;
  r.stats = make_cholmod_solver()->solve(as.matrix(), Storage::upper, f, sol);
  double err = 0, scale = 0;
  for (std::size_t p : free) {
    const Vec3 exact = h * x[p];
    Vec3 got;
    for (int c = 0; c < 3; ++c) got[c] = sol[dofs.equation(3 * p + c)];
    err = std::max(err, (got - exact).lpNorm<Eigen::Infinity>());
    scale = std::max(scale, exact.lpNorm<Eigen::Infinity>());
  }
  r.error = err / scale;
  return r;
}

void print_patch(const std::string& name, const PatchResult& r) {
  std::printf("[hard] %-44s free %zu  err %.2e  backward %.1e  rcond %.1e\n", name.c_str(), r.free_particles, r.error,
              r.stats.backward_error, r.stats.rcond);
}

Eigen::Matrix3d affine_gradient() {
  Eigen::Matrix3d h;
  h << 1e-3, 2e-4, -3e-4,  //
      5e-4, -7e-4, 1e-4,   //
      -2e-4, 3e-4, 4e-4;
  return h;
}

}  // namespace

// Expected: the lattice reproduces an affine field exactly (to 1e-9 relative) for ν = 0.2, 0.45,
// 0.49, 0.499 at δ = 2Δx; the bulk term K_b = E/(3(1 − 2ν)) makes rcond fall by about
// 1/(1 − 2ν) (the error ~ ε·cond grows, CHOLMOD's rcond estimate falls), yet the backward error
// stays at round-off. The same holds at δ = 4Δx (257-particle
// families) — checked with a rigid motion, which every family reproduces (a thinner fixed layer,
// so the block stays small) — and at δ = Δx with partial volumes (family reach 1.5Δx).
TEST(HardCases, PeridynamicPatchTests) {
  const Eigen::Matrix3d h = affine_gradient();
  double rcond_02 = 0;
  for (double nu : {0.2, 0.45, 0.49, 0.499}) {
    auto r = patch_test(12, 2, nu, false, 4, h);  // reach 2, layer 2 × 2: 4³ free particles
    print_patch("PD patch delta=2dx nu=" + std::to_string(nu), r);
    EXPECT_LT(r.error, 1e-9) << nu;
    EXPECT_LT(r.stats.backward_error, 1e-14) << nu;
    if (nu == 0.2) rcond_02 = r.stats.rcond;
    // CHOLMOD's estimate (diagonal of L) sees K_b only partly in this Dirichlet-bounded block:
    // it falls 3.5× from ν = 0.2 to 0.499 (the error, ~ε·cond, grows 20×).
    if (nu == 0.499) {
      EXPECT_LT(r.stats.rcond, rcond_02 / 2) << "K_b grows like 1/(1 − 2ν)";
    }
  }
  auto r1 = patch_test(10, 1, 0.3, true, 3, h);  // partial volumes: reach 1.5, layer 3
  print_patch("PD patch delta=dx partial volumes", r1);
  EXPECT_LT(r1.error, 1e-9);
  // δ = 4Δx: infinitesimal rigid motion u = c + ω × x (any family reproduces it; fixed layer δ).
  Eigen::Matrix3d w;
  w << 0, -3e-4, 2e-4, 3e-4, 0, -1e-4, -2e-4, 1e-4, 0;
  auto r4 = patch_test(10, 4, 0.3, false, 4, w);  // 2³ free
  print_patch("PD rigid rotation delta=4dx", r4);
  EXPECT_LT(r4.error, 1e-9);
  EXPECT_LT(r4.stats.backward_error, 1e-14);
}

namespace {

const char* kPdHead = R"(
materials:
  m: {type: isotropic, youngs_modulus: 1000, poisson_ratio: 0.2}
bodies:
)";
const char* kPdRest = R"(
constraints: [{type: clamp, body: b, at: {y: [0, 2]}}]
loads: [{type: distributed_force, body: b, at: {y: [7, 8]}, total_force: [0, 10, 0]}]
probes:
  end: {at: [2, 7.5, 2], body: b}
)";

}  // namespace

// Expected: δ = Δx without partial volumes is refused before any work (InputError at the horizon
// key, naming the body and the mechanism) — it used to reach CHOLMOD and fail there as "not
// positive definite ... is every body constrained?". With partial volumes it runs, and warns (on
// stderr and in results.json `warnings`) that the lattice error is large; δ = 3Δx does not warn.
TEST(HardCases, PeridynamicHorizonOfOneSpacing) {
  Kernel k = test::make_test_kernel();
  const std::string box = "region: {type: box, min: [0, 0, 0], max: [4, 8, 4]}}";
  try {
    test::run_scene_text(k, std::string(kPdHead) + "  b: {type: osb_pd, material: m, spacing: 1, horizon_factor: 1, " + box +
                                kPdRest);
    FAIL() << "δ = Δx without partial volumes was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.yaml:5:"), std::string::npos) << what;
    EXPECT_NE(what.find("PD body 'b'"), std::string::npos) << what;
    EXPECT_NE(what.find("mechanism"), std::string::npos) << what;
  }
  auto warned =
      test::run_scene_text(k, std::string(kPdHead) +
                                  "  b: {type: osb_pd, material: m, spacing: 1, horizon_factor: 1, partial_volumes: true, " +
                                  box + kPdRest)
          .results;
  ASSERT_EQ(warned.warnings.size(), 1u);
  EXPECT_NE(warned.warnings[0].find("< 2Δx"), std::string::npos) << warned.warnings[0];
  auto quiet =
      test::run_scene_text(k, std::string(kPdHead) + "  b: {type: osb_pd, material: m, spacing: 1, horizon_factor: 3, " +
                                  box + kPdRest)
          .results;
  EXPECT_TRUE(quiet.warnings.empty());
}

// Expected: a crack through the whole section cuts the loaded end loose: the run stops with exit
// code 1 (numerical failure, found before any factorization), the message names the body, the piece
// and its particle count, and no results.json is written.
TEST(HardCases, CrackThatFreesAPieceIsAClearError) {
  const auto dir = test::temp_dir("hard_crack");
  const auto scene = test::write_text(
      dir / "crack.yaml",
      std::string(kPdHead) +
          "  b: {type: osb_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [4, 8, 4]},\n"
          "      cracks: [{type: plane_patch, vertices: [-1, 4, -1, 5, 4, -1, 5, 4, 5, -1, 4, 5]}]}\n" +
          kPdRest);
  auto r = test::run_peribeam("run '" + scene.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("'b'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("piece"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("64 particles"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "results.json"));
  std::filesystem::remove_all(dir);
}

// ---- 6. Coupling: material contrast 1e6, one-layer interface zones, redundant constraints ---------
namespace {

// A 4 × 4 bar, 0 ≤ y ≤ 100, TE-2; a PD block (Δx = 1, δ = 2Δx, 16 particles per layer) replaces the
// section over 40..60, tied through its end layers y = 40 and 60 (small, so the suite stays fast).
const char* kBar = R"(
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
  pd: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  sq: {type: test_rectangle, x: [-2, 2], z: [-2, 2], nx: 2, nz: 2, order: 2}
bodies:
  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},
         axis: {from: 0, to: 100, elements: 10, element: B4}, remove: [{parts: [all], from: 40, to: 60}]}
  block: {type: osb_pd, material: pd, spacing: 1, horizon_factor: 2,
          region: {type: box, min: [-2, 39.5, -2], max: [2, 60.5, 2]}}
couplings:
  - {type: lagrange_multiplier, bodies: [beam, block]}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: surface_traction, body: beam, y: 100, total_force: [0, 10, 0]}
probes:
  tip: [0, 100, 0]
)";

double tip_v(const nlohmann::json& r) { return r["probes"]["tip"]["displacement"][1].get<double>(); }

}  // namespace

// Expected (contrast): with the block 1e6 times stiffer than the beam the bar's tip moves as an
// 80-long beam, F·80/(E A), within 0.5 %. With it 1e6 times softer the block takes the stretch and
// the beam's ends act on it as rigid plates: its elongation scales exactly with 1/E_pd (the tip
// moves 10× as far at 1e-6 as at 1e-5, to 1e-4), and it is stiffer than F·20/(E_pd A): this
// coarse block (4 particles across, δ = 2Δx) has a large lattice/surface error (36 % measured), and
// the rigid end plates restrain its contraction. Either way the interface forces balance the load to 1e-6 and the backward
// error stays below 1e-12 while rcond falls by orders of magnitude.
TEST(HardCases, MaterialContrastAcrossTheCoupling) {
  const double f = 10, a = 16, e = 75000;
  std::map<double, double> tip;
  for (double contrast : {1e6, 1e-5, 1e-6}) {
    auto r = run_scene(kBar, {{"materials.pd.youngs_modulus", std::to_string(e * contrast)}});
    const double ref = contrast > 1 ? f * 80 / (e * a) : f * 20 / (e * contrast * a);
    char tag[64];
    std::snprintf(tag, sizeof tag, "contrast E_pd/E_beam = %g", contrast);
    const double err = report(tag, tip_v(r), ref, r);
    tip[contrast] = tip_v(r);
    if (contrast > 1) {
      EXPECT_NEAR(err, 0, 0.005) << tag;
    } else {
      EXPECT_LT(err, 0) << tag;
    }
    const auto& cj = r["couplings"][0];
    EXPECT_NEAR(cj["force_on_particles_below_mid_y"][1].get<double>(), -f, 1e-6 * f) << tag;
    EXPECT_NEAR(cj["force_on_particles_above_mid_y"][1].get<double>(), f, 1e-6 * f) << tag;
    EXPECT_LT(r["solver"]["backward_error"].get<double>(), 1e-12) << tag;
  }
  EXPECT_NEAR(tip[1e-6] / tip[1e-5], 10, 1e-3);
}

// Expected (interface zones): a block tied through one particle layer at each end (2 × 16
// particles) carries the load through (interface forces = ±F to 1e-6) and acts in series with the
// beam: its tip displacement equals the 80-long beam's (the 1e6-stiff block run) plus the block's
// own elongation at E (the 1e-6-soft block run × 1e-6, where the beam ends are rigid plates) within
// 0.5 %. A block overlapping the beam by 5 mm at each end (2 × 6 × 16 interface particles) also
// balances the load, and is stiffer still: in the overlaps beam and block carry the load in parallel.
TEST(HardCases, OneLayerInterfaceZones) {
  const double f = 10, e = 75000;
  auto one = run_scene(kBar);
  auto thick = run_scene(kBar, {{"bodies.block.region", "{type: box, min: [-2, 34.5, -2], max: [2, 65.5, 2]}"}});
  auto stiff = run_scene(kBar, {{"materials.pd.youngs_modulus", std::to_string(e * 1e6)}});
  auto soft = run_scene(kBar, {{"materials.pd.youngs_modulus", std::to_string(e * 1e-6)}});
  EXPECT_EQ(one["couplings"][0]["interface_particles"], 2 * 16);
  EXPECT_EQ(thick["couplings"][0]["interface_particles"], 2 * 6 * 16);
  const double series = tip_v(stiff) + 1e-6 * tip_v(soft);
  EXPECT_NEAR(report("one-layer interface vs series beam + block", tip_v(one), series, one), 0, 0.005);
  report("5 mm overlap vs series beam + block", tip_v(thick), series, thick);
  EXPECT_LT(tip_v(thick), tip_v(one));
  for (const auto* r : {&one, &thick}) {
    const auto& cj = (*r)["couplings"][0];
    EXPECT_NEAR(cj["force_on_particles_below_mid_y"][1].get<double>(), -f, 1e-6 * f);
    EXPECT_NEAR(cj["force_on_particles_above_mid_y"][1].get<double>(), f, 1e-6 * f);
    EXPECT_LT((*r)["solver"]["backward_error"].get<double>(), 1e-12);
  }
}

// Expected (redundant constraints): a second clamp on the same dofs, and a fix of a component the
// clamp already holds, change nothing (the same u to 1e-12). Contradictory or impossible ones are
// refused as bad input (exit 2): two different values for one dof, a fix on a particle the coupling
// ties, and the same coupling given twice — each located at the constraint or coupling that conflicts.
TEST(HardCases, RedundantConstraints) {
  auto base = run_scene(kBar);
  auto twice = run_scene(kBar, {{"constraints",
                                 "[{type: clamp, body: beam, at: {y: 0}}, {type: clamp, body: beam, at: {y: 0}},"
                                 " {type: fix, body: beam, at: {y: 0}, components: [z]}]"}});
  EXPECT_NEAR(tip_v(twice) / tip_v(base), 1, 1e-12);
  EXPECT_EQ(twice["dofs"]["fixed"], base["dofs"]["fixed"]);
  auto refused = [&](const std::vector<Override>& set, const std::string& text) {
    try {
      run_scene(kBar, set);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_FALSE(e.where().file.empty()) << "no FILE:LINE:COL: " << e.what();  // names the constraint or coupling
    }
  };
  refused(
      {{"constraints",
        "[{type: clamp, body: beam, at: {y: 0}}, {type: fix, body: beam, at: {y: 0}, components: [z], value: [0, 0, 1]}]"}},
      "two different values");
  refused({{"constraints",
            "[{type: clamp, body: beam, at: {y: 0}}, {type: fix, body: block, at: {y: 40}, components: [x]}]"}},
          "which a constraint already fixes");
  refused({{"couplings",
            "[{type: lagrange_multiplier, bodies: [beam, block]}, {type: lagrange_multiplier, bodies: [beam, block]}]"}},
          "couplings 0 and 1 both constrain");
}

// Expected (material contrast inside one section, `part_materials`): the seed-like I-beam with its
// web 1e6 times stiffer than the flanges behaves as the web alone — the same beam with the flanges
// removed over the whole length, loaded on the web — to 1e-4 at the tip (the flanges add a
// stiffness of order 1e-6·I_flanges/I_web ≈ 7e-6), for LE (L9) and TE-3; the solve stays
// backward stable (< 1e-12) while rcond drops with the contrast. The web alone is checked against
// Timoshenko for a 3 × 41 rectangle (within 2 %: the clamp's 3D boundary layer stiffens it).
TEST(HardCases, MaterialContrastBetweenSectionParts) {
  const double e = 75000, nu = 0.2, contrast = 1e6, l = 1000, f = 30;
  auto scene = [&](const std::string& expansion, bool web_only) {
    return "materials:\n"
           "  soft: {type: isotropic, youngs_modulus: " +
           std::to_string(e) +
           ", poisson_ratio: 0.2}\n"
           "  stiff: {type: isotropic, youngs_modulus: " +
           std::to_string(e * contrast) +
           ", poisson_ratio: 0.2}\n"
           "sections:\n"
           "  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,\n"
           "          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}\n"
           "bodies:\n"
           "  beam: {type: cuf_beam, section: ibeam, material: soft, expansion: " +
           expansion +
           ",\n"
           "         axis: {from: 0, to: 1000, elements: 10, element: B4},\n" +
           (web_only ? std::string("         remove: [{parts: [flanges], from: 0, to: 1000}],\n") : std::string()) +
           "         part_materials: [{parts: [web], material: stiff}]}\n"
           "constraints:\n  - {type: clamp, body: beam, at: {y: 0}}\n"
           "loads:\n  - {type: surface_traction, body: beam, y: 1000, patch: {x: [-1.5, 1.5], z: [-20.5, 20.5]},\n"
           "     total_force: [0, 0, -30]}\n"
           "probes:\n  tip: {at: [0, 1000, 0], body: beam}\n";
  };
  auto tip = [](const nlohmann::json& r) { return r["probes"]["tip"]["displacement"][2].get<double>(); };
  const double ew = e * contrast, g = ew / (2 * (1 + nu)), iw = 3.0 * 41 * 41 * 41 / 12, aw = 3.0 * 41;
  const double timoshenko = -(f * l * l * l / (3 * ew * iw) + f * l / (10 * (1 + nu) / (12 + 11 * nu) * g * aw));
  for (const std::string ex : {"{type: lagrange}", "{type: taylor, order: 3}"}) {
    const auto both = run_scene(scene(ex, false));
    const auto web = run_scene(scene(ex, true));
    const double err = report("contrast 1e6 web/flanges, " + ex, tip(both), tip(web), both);
    EXPECT_NEAR(err, 0, 1e-4) << ex;
    EXPECT_LT(both["solver"]["backward_error"].get<double>(), 1e-12) << ex;
    EXPECT_NEAR(report("web alone vs Timoshenko, " + ex, tip(web), timoshenko, web), 0, 0.02) << ex;
  }
}
