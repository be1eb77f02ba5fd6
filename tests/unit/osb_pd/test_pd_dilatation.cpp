// Requirement (docs/pd.md): the dilatation a PD body reports is θ = tr ε under a
// homogeneous strain for particles whose family is complete (m computed discretely makes it exact).
#include <gtest/gtest.h>

#include "core/particle_set.hpp"
#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

TEST(PdDilatation, EqualsTraceOfAHomogeneousStrain) {
  Kernel k = test::make_kernel();
  auto dir = test::temp_dir("pd_theta");
  auto scene = std::make_shared<const Scene>(parse_scene(
      "materials: {al: {youngs_modulus: 75000, poisson_ratio: 0.2}}\n"
      "bodies: {b: {type: osb_pd, material: al, spacing: 1, horizon_factor: 2, region: {type: box, min: [0, 0, 0], max: [8, 8, 8]}}}\n"
      "constraints: [{type: clamp, body: b, at: {y: [0, 1]}}]\n",
      (dir / "s.yaml").string(), {}, k.registry()));
  RunOptions o;
  o.out_dir = dir;
  o.verbosity = 0;
  RunResult r = k.run(scene, o);
  const auto* ps = dynamic_cast<const ParticleSet*>(r.bodies[0].get());
  ASSERT_NE(ps, nullptr);
  const auto x = ps->particle_positions();
  // u = ε x with ε = diag(1, 2, -0.5)·1e-3 and a shear part (trace-free): θ = 2.5e-3.
  std::vector<double> u(3 * x.size());
  for (std::size_t p = 0; p < x.size(); ++p) {
    u[3 * p] = 1e-3 * x[p][0] + 4e-4 * x[p][1];
    u[3 * p + 1] = 2e-3 * x[p][1];
    u[3 * p + 2] = -0.5e-3 * x[p][2] + 4e-4 * x[p][0];
  }
  auto fields = ps->particle_state_fields(u);
  ASSERT_EQ(fields.size(), 1u);
  EXPECT_EQ(fields[0].first, "dilatation");
  std::size_t interior = 0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const bool deep = (x[p].array() > 2.4).all() && (x[p].array() < 5.6).all();  // full horizon inside
    if (!deep) continue;
    ++interior;
    EXPECT_NEAR(fields[0].second[p], 2.5e-3, 1e-12) << "particle " << p;
  }
  EXPECT_GT(interior, 0u);
  std::filesystem::remove_all(dir);
}
