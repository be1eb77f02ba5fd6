// Requirement: constraints on particle regions, body_force and distributed_force
// loads, and guards that name what is wrong (body, region, particle ids or count) for: δ < Δx, an
// empty region, particles with no bonds, a body with no or too few constraints, and a crack that
// leaves a piece free.
#include <gtest/gtest.h>

#include <fstream>

#include "core/particle_set.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

const char* kHead = R"(
materials:
  m: {type: isotropic, youngs_modulus: 1000, poisson_ratio: 0.2}
)";

/// Runs a scene; returns the error text ("" on success).
std::string run_scene(const std::string& body, const std::string& rest, RunResult* out = nullptr) {
  const auto dir = test::temp_dir("pdscene");
  const auto file = test::write_text(dir / "s.yaml", std::string(kHead) + "bodies:\n  b: " + body + "\n" + rest);
  Kernel k = test::make_kernel();
  try {
    auto scene = k.load(file, {});
    RunOptions o;
    o.out_dir = dir / "out";
    o.verbosity = 0;
    o.show_progress = false;
    auto r = k.run(scene, o);
    if (out) *out = std::move(r);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

const std::string kBlock =
    "{type: osb_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [4, 8, 4]}}";

}  // namespace

TEST(PdScenes, DistributedForceAndClampedLayerSolve) {
  RunResult r;
  const std::string err = run_scene(kBlock, R"(
constraints: [{type: clamp, body: b, at: {y: [0, 2]}}]
loads: [{type: distributed_force, body: b, at: {y: [7, 8]}, total_force: [0, 10, 0]}]
)",
                                    &r);
  ASSERT_EQ(err, "");
  EXPECT_EQ(r.results.bodies.at("b").facts["particles"], 4 * 8 * 4);
  EXPECT_EQ(r.results.bodies.at("b").facts["surface_correction"]["type"], "none");
  // The applied force equals the requested total (relative 1e-12).
  EXPECT_NEAR(r.results.loads.applied_force[1], 10.0, 1e-12);
  // Pulled in +y: the loaded end moves in +y.
  const Eigen::VectorXd u = r.body_displacement(*r.bodies[0]);
  EXPECT_GT(u[3 * (4 * 8 * 4 - 1) + 1], 0);
}

// The bond_factor preconditioner on a whole PD scene: the same displacements as CHOLMOD, in the few
// iterations its spectral bound (κ(P⁻¹K) <= 1/0.8 at ν = 0.2, see the stiffness test) predicts,
// with or without the surface corrections.
TEST(PdScenes, BondFactorCgMatchesTheDirectSolve) {
  const std::string rest = R"(
constraints: [{type: clamp, body: b, at: {y: [0, 2]}}]
loads: [{type: distributed_force, body: b, at: {y: [7, 8]}, total_force: [0, 3, -10]}]
)";
  for (const char* corr : {"none", "energy", "affine"}) {
    std::string body = kBlock;
    body.insert(body.size() - 1, std::string(", surface_correction: ") + corr);
    RunResult d, c;
    ASSERT_EQ(run_scene(body, rest, &d), "");
    ASSERT_EQ(run_scene(body, rest + "solver: {type: cg, preconditioner: bond_factor, tolerance: 1e-10}\n", &c), "");
    EXPECT_EQ(c.results.solver.name, "cg");
    const Eigen::VectorXd ud = d.body_displacement(*d.bodies[0]), uc = c.body_displacement(*c.bodies[0]);
    EXPECT_LT((uc - ud).norm() / ud.norm(), 1e-8) << corr;
    const long it = c.results.solver.iterations;
    std::printf("[ bond_factor CG ] surface_correction %s: %ld iterations to 1e-10\n", corr, it);
    EXPECT_LE(it, std::string(corr) == "none" ? 12 : 30) << corr;
    EXPECT_GT(c.results.solver.factor_nnz, 0) << corr;
  }
}

TEST(PdScenes, BodyForceResultantIsDensityTimesVolume) {
  RunResult r;
  ASSERT_EQ(run_scene(kBlock, R"(
constraints: [{type: clamp, body: b, at: {y: [0, 2]}}]
loads: [{type: body_force, body: b, at: {y: [4, 8]}, force_density: [0, 0, -2]}]
)",
                      &r),
            "");
  // Layers y = 4.5 … 7.5: 4 layers of 16 particles of volume 1: resultant −2·64 (relative 1e-12).
  EXPECT_NEAR(r.results.loads.applied_force[2], -128.0, 1e-10);
}

TEST(PdScenes, GuardsNameWhatIsWrong) {
  const std::string hold = "constraints: [{type: clamp, body: b, at: {y: [0, 2]}}]\n";
  // δ < Δx.
  std::string e =
      run_scene("{type: osb_pd, material: m, spacing: 1, horizon: 0.5, region: {type: box, min: [0, 0, 0], max: [4, 4, 4]}}",
                hold);
  EXPECT_NE(e.find("smaller than the spacing"), std::string::npos) << e;
  EXPECT_NE(e.find("'b'"), std::string::npos) << e;
  e = run_scene(
      "{type: osb_pd, material: m, spacing: 1, horizon_factor: 0.5, region: {type: box, min: [0, 0, 0], max: [4, 4, 4]}}",
      hold);
  EXPECT_NE(e.find("horizon"), std::string::npos) << e;
  // An empty region (a box thinner than Δx between grid points).
  e = run_scene(
      "{type: osb_pd, material: m, spacing: 1, origin: [0, 0, 0], region: {type: box, min: [0.1, 0, 0], max: [0.2, 4, 4]}}",
      hold);
  EXPECT_NE(e.find("no grid point"), std::string::npos) << e;
  // No constraint at all (the kernel's check) and too few (only z fixed: 3 of 6 rigid motions held).
  e = run_scene(kBlock, "");
  EXPECT_NE(e.find("neither constrained"), std::string::npos) << e;
  e = run_scene(kBlock, "constraints: [{type: fix, body: b, at: {y: [0, 2]}, components: [z]}]\n");
  EXPECT_NE(e.find("held against only 3 of its 6"), std::string::npos) << e;
  // A crack through the whole section at y = 4 leaves the upper piece free: the message names the piece.
  e = run_scene(
      "{type: osb_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [4, 8, 4]},"
      " cracks: [{type: plane_patch, vertices: [-1, 4, -1, 5, 4, -1, 5, 4, 5, -1, 4, 5]}]}",
      hold);
  EXPECT_NE(e.find("piece"), std::string::npos) << e;
  EXPECT_NE(e.find("64 particles"), std::string::npos) << e;
  // A line of particles (one particle thick): bonds in one direction only.
  e = run_scene("{type: osb_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [1, 8, 1]}}",
                hold);
  EXPECT_NE(e.find("fewer than three independent directions"), std::string::npos) << e;
  // A load on a region with no particle.
  e = run_scene(kBlock, hold + "loads: [{type: distributed_force, body: b, at: {y: 20}, total_force: [0, 1, 0]}]\n");
  EXPECT_NE(e.find("selects no particle"), std::string::npos) << e;
  // Bond-based PD with ν ≠ 1/4.
  e = run_scene("{type: bond_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [4, 8, 4]}}",
                hold);
  EXPECT_NE(e.find("ν = 1/4"), std::string::npos) << e;
}

TEST(PdScenes, IsolatedParticleIsNamed) {
  // Two closed cubes in one OFF file, the small one 5 mm away holding a single particle.
  const auto dir = test::temp_dir("pdiso");
  std::ofstream o(dir / "two.off");
  o << "OFF\n16 24 0\n";
  auto cube = [&](double a, double s) {
    for (int k = 0; k < 8; ++k) o << s + a * (k & 1) << " " << a * ((k >> 1) & 1) << " " << a * ((k >> 2) & 1) << "\n";
  };
  cube(4, 0);
  cube(1, 9);
  const int t[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (int base : {0, 8})
    for (const auto& f : t) o << "3 " << f[0] + base << " " << f[1] + base << " " << f[2] + base << "\n";
  o.close();
  std::string e = run_scene(
      "{type: osb_pd, material: m, spacing: 1, horizon: 2, origin: [0.5, 0.5, 0.5], region: {type: surface_file, file: " +
          (dir / "two.off").string() + "}}",
      "constraints: [{type: clamp, body: b, at: {x: [0, 1]}}]\n");
  EXPECT_NE(e.find("1 particle(s) have no bonds"), std::string::npos) << e;
  EXPECT_NE(e.find("ids 4"), std::string::npos) << e;
}
