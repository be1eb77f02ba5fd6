// Requirement: the pipeline end to end against closed forms, before the physics plugins:
// a chain of springs u(y) = F·y/EA; prescribed displacements; two chains tied by multi-point
// constraints solved by elimination (CHOLMOD) and as a saddle point (UMFPACK), which agree.
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

RunResult run_text(const std::string& text, const std::vector<Override>& overrides = {}) {
  return test::run_scene_text(test::make_kernel(), text, overrides);
}

const char* kTied =
    "bodies:\n"
    "  a: {type: spring_chain, from: 0, to: 10, springs: 4, axial_stiffness: 100, transverse_stiffness: 50}\n"
    "  b: {type: spring_chain, from: 10, to: 20, springs: 3, axial_stiffness: 300, transverse_stiffness: 20}\n"
    "couplings:\n"
    "  - {type: node_tie, master: a, master_point: [0, 10, 0], slave: b, slave_point: [0, 10, 0]}\n"
    "constraints:\n"
    "  - {type: clamp, body: a, at: {y: 0}}\n"
    "loads:\n"
    "  - {type: point_force, body: b, at: [0, 20, 0], force: [0, 6, -2]}\n"
    "probes:\n"
    "  tip: {at: [0, 20, 0], body: b}\n"
    "  joint: {at: [0, 10, 0], body: a}\n";

}  // namespace

TEST(SpringChain, TipLoadMatchesClosedFormEverywhere) {
  RunResult r = run_text(
      "bodies:\n  c: {type: spring_chain, from: 2, to: 12, springs: 8, axial_stiffness: 250, transverse_stiffness: 40}\n"
      "constraints:\n  - {type: clamp, body: c, at: {y: 2}}\n"
      "loads:\n  - {type: point_force, at: [0, 12, 0], force: [1.5, 5, 0]}\n"
      "probes:\n  p: [0, 9.5, 0]\n");
  const Body& c = *r.bodies[0];
  Eigen::VectorXd u = r.body_displacement(c);
  for (std::size_t k = 0; k <= 8; ++k) {
    const double y = 2 + 10.0 * k / 8;
    EXPECT_NEAR(u[3 * k + 1], 5 * (y - 2) / 250, 1e-13);   // F·(y − y0)/EA
    EXPECT_NEAR(u[3 * k + 0], 1.5 * (y - 2) / 40, 1e-13);  // F·(y − y0)/GA
  }
  EXPECT_NEAR(r.results.probes.at("p").displacement[1], 5 * 7.5 / 250, 1e-13);
  EXPECT_LT(r.results.solver.residual, 1e-12);
}

TEST(SpringChain, PrescribedDisplacementIsLifted) {
  // Both ends fixed, the far one displaced by 0.3: uniform strain, u(y) = 0.3·y/L.
  RunResult r = run_text(
      "bodies:\n  c: {type: spring_chain, from: 0, to: 6, springs: 6}\n"
      "constraints:\n  - {type: clamp, body: c, at: {y: 0}}\n"
      "  - {type: fix, body: c, at: {y: 6}, components: [y], value: [0, 0.3, 0]}\n"
      "  - {type: fix, body: c, at: {y: [0, 6]}, components: [x, z]}\n");
  Eigen::VectorXd u = r.body_displacement(*r.bodies[0]);
  for (int k = 0; k <= 6; ++k) EXPECT_NEAR(u[3 * k + 1], 0.3 * k / 6, 1e-13);
}

TEST(SpringChain, TiedChainsAgreeBetweenEliminationAndSaddlePoint) {
  RunResult e = run_text(kTied);
  RunResult s = run_text(kTied, {{"solver", "{type: umfpack, constraints: saddle_point}"}});
  EXPECT_EQ(e.results.solver.constraint_method, "eliminate");
  EXPECT_EQ(s.results.solver.constraint_method, "saddle_point");
  // Series springs: u_tip = F (L_a/EA_a + L_b/EA_b).
  const double uy = 6 * (10.0 / 100 + 10.0 / 300);
  const double uz = -2 * (10.0 / 50 + 10.0 / 20);
  for (const RunResult* r : {&e, &s}) {
    EXPECT_NEAR(r->results.probes.at("tip").displacement[1], uy, 1e-12);
    EXPECT_NEAR(r->results.probes.at("tip").displacement[2], uz, 1e-12);
    EXPECT_NEAR(r->results.probes.at("joint").displacement[1], 6 * 0.1, 1e-12);
    // The multiplier is the force the tie passes to the slave: minus the applied load.
    const auto f = r->results.couplings[0].facts["force_on_slave"];
    EXPECT_NEAR(f[1].get<double>(), -6.0, 1e-9);
    EXPECT_NEAR(f[2].get<double>(), 2.0, 1e-9);
  }
  EXPECT_LT((e.solution.u - s.solution.u).norm() / s.solution.u.norm(), 1e-8);
  EXPECT_EQ(e.results.dofs.multipliers, 3u);
  EXPECT_EQ(e.results.dofs.unknowns_solved, 3u * 5 - 3 + 3 * 4 - 3);
  EXPECT_EQ(s.results.dofs.unknowns_solved, 3u * 5 - 3 + 3 * 4 + 3);
}
