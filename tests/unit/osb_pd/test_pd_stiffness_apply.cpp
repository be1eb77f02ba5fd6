// Requirement: the matrix-free PD stiffness (StiffnessApply, pd::apply_stiffness: K·u from the bond
// lists, never storing K) equals the assembled K·u to 1e-12 relative on random vectors, for an
// intact and a pre-cracked block, OSB and bond-based, with every surface correction and partial
// volumes, and after bonds break (the bond arrays are prepared again).
#include <gtest/gtest.h>

#include <random>

#include "geometry/particle_grid.hpp"
#include "plugins/osb_pd/pd_body.hpp"

using namespace peribeam;
using namespace peribeam::pd;

namespace {

/// K assembled from the body's element matrices (dense: the test blocks have 240 particles).
Eigen::MatrixXd assembled(const PdBody& b) {
  const auto n = static_cast<Eigen::Index>(b.dof_count());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::size_t> nodes;
  Eigen::MatrixXd ke;
  for (std::size_t e = 0; e < b.element_count(); ++e) {
    b.element_nodes(e, nodes);
    b.element_matrix(e, ke);
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (std::size_t c = 0; c < nodes.size(); ++c)
        k.block<3, 3>(3 * Eigen::Index(nodes[a]), 3 * Eigen::Index(nodes[c])) +=
            ke.block<3, 3>(3 * Eigen::Index(a), 3 * Eigen::Index(c));
  }
  return k;
}

Eigen::VectorXd matrix_free_ku(const PdBody& b, const Eigen::VectorXd& u) {
  Eigen::VectorXd f(u.size());
  const StiffnessApply& s = b;
  s.apply_stiffness(std::span<const double>(u.data(), std::size_t(u.size())),
                    std::span<double>(f.data(), std::size_t(f.size())));
  return f;
}

/// Largest ‖K_mf u − K u‖ / ‖K u‖ over three random vectors.
double worst_difference(const PdBody& b, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  double worst = 0;
  const Eigen::MatrixXd k = assembled(b);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd u(Eigen::Index(b.dof_count()));
    for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = d(gen);
    const Eigen::VectorXd ref = k * u;
    worst = std::max(worst, (matrix_free_ku(b, u) - ref).norm() / ref.norm());
  }
  return worst;
}

PdOptions options(bool bond_based, bool crack, int correction, bool partial) {
  PdOptions o;
  o.youngs_modulus = 75e3;
  o.poisson_ratio = bond_based ? 0.25 : 0.2;
  o.horizon = 2.0;
  o.bond_based = bond_based;
  o.partial_volumes = partial;
  o.surface_correction = correction == 1;
  o.affine_correction = correction == 2;
  // A crack between the lattice planes x = 3 and 4, over part of the block's height.
  if (crack)
    o.cracks.push_back(polygon_crack({Vec3(3.5, -1, -1), Vec3(3.5, 6, -1), Vec3(3.5, 6, 2.5), Vec3(3.5, -1, 2.5)}, "c"));
  return o;
}

}  // namespace

TEST(PdStiffnessApply, EqualsTheAssembledStiffnessTimesRandomVectors) {
  // The reference assembles 240 small dense family matrices: Eigen's threaded products on them cost
  // more in OpenMP's waits than they compute when the cores are shared.
  Eigen::setNbThreads(1);
  const ParticleGrid g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(7, 5, 4));  // 8 × 6 × 5 particles
  unsigned seed = 3;
  for (bool bond_based : {false, true})
    for (bool crack : {false, true})
      for (int correction : {0, 1, 2})
        for (bool partial : {false, true}) {
          if (bond_based && correction != 0) continue;  // the corrections are OSB's
          const PdBody b("block", g, options(bond_based, crack, correction, partial));
          if (crack) EXPECT_GT(b.bonds_cut(), 0u);
          const double diff = worst_difference(b, seed++);
          EXPECT_LE(diff, 1e-12) << "bond_based " << bond_based << " crack " << crack << " correction " << correction
                                 << " partial volumes " << partial;
          EXPECT_GT(b.stiffness_apply_bytes(), 0.0);
        }
}

TEST(PdStiffnessApply, FollowsBrokenBonds) {
  Eigen::setNbThreads(1);
  const ParticleGrid g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(7, 5, 4));
  for (bool bond_based : {false, true}) {
    PdOptions o = options(bond_based, false, 0, false);
    o.critical_stretch = 1e-3;
    PdBody b("block", g, o);
    EXPECT_LE(worst_difference(b, 11), 1e-12);  // prepares the bond arrays
    std::vector<std::size_t> broken;
    for (std::size_t k = 0; k < b.bond_pair_count(); k += 7) broken.push_back(k);
    b.break_bonds(broken);
    EXPECT_LE(worst_difference(b, 12), 1e-12) << "bond_based " << bond_based;
  }
}

namespace {

/// y = A u summed element by element: K (element matrices) or P (preconditioner elements).
Eigen::VectorXd element_product(const PdBody& b, const Eigen::VectorXd& u, bool preconditioner) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(u.size());
  std::vector<std::size_t> nodes;
  Eigen::MatrixXd ke;
  const std::size_t count = preconditioner ? b.preconditioner_element_count() : b.element_count();
  for (std::size_t e = 0; e < count; ++e) {
    if (preconditioner) {
      b.preconditioner_element_nodes(e, nodes);
      b.preconditioner_element_matrix(e, ke);
    } else {
      b.element_nodes(e, nodes);
      b.element_matrix(e, ke);
    }
    Eigen::VectorXd ue(Eigen::Index(3 * nodes.size()));
    for (std::size_t a = 0; a < nodes.size(); ++a)
      ue.segment<3>(3 * Eigen::Index(a)) = u.segment<3>(3 * Eigen::Index(nodes[a]));
    const Eigen::VectorXd fe = ke * ue;
    for (std::size_t a = 0; a < nodes.size(); ++a)
      y.segment<3>(3 * Eigen::Index(nodes[a])) += fe.segment<3>(3 * Eigen::Index(a));
  }
  return y;
}

}  // namespace

// Requirement: a body shared out over processes (PdOptions::ranks, what `mpirun` does) gives, on
// the rows of the particles a rank owns, the whole body's K·u (matrix-free and assembled) and P·u
// to 1e-12, reading only the displacements it says it needs; every particle has one owner.
TEST(PdStiffnessApply, SharedOutRowsEqualTheWholeBody) {
  Eigen::setNbThreads(1);
  // 6 × 18 × 5 particles; the grid's layers run along y, so the three ranges are slabs of 6 layers.
  const ParticleGrid g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(5, 17, 4));
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> d(-1, 1);
  Eigen::VectorXd u(Eigen::Index(3 * g.size()));
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = d(gen);
  struct Config {
    bool bond_based, crack;
    int correction;
    bool partial;
  };
  for (const Config c : {Config{false, false, 0, false}, Config{false, true, 1, true}, Config{false, true, 2, false},
                         Config{true, true, 0, true}}) {
    const PdOptions o = options(c.bond_based, c.crack, c.correction, c.partial);
    const PdBody whole("block", g, o);
    const Eigen::VectorXd ku = matrix_free_ku(whole, u), ku_e = element_product(whole, u, false),
                          pu = element_product(whole, u, true);
    std::vector<int> owners(g.size(), -1);
    for (int r = 0; r < 3; ++r) {
      PdOptions po = o;
      po.rank = r;
      po.ranks = 3;
      const PdBody part("block", g, po);
      // Only what the rank reads: the displacements elsewhere are zero.
      Eigen::VectorXd u_seen = Eigen::VectorXd::Zero(u.size());
      std::size_t seen = 0;
      for (std::size_t p = 0; p < g.size(); ++p)
        if (part.node_needed(p)) u_seen.segment<3>(3 * Eigen::Index(p)) = u.segment<3>(3 * Eigen::Index(p)), ++seen;
      EXPECT_LT(seen, g.size()) << "rank " << r << ": the ghosts should not cover the whole block";
      const Eigen::VectorXd f = matrix_free_ku(part, u_seen), f_e = element_product(part, u_seen, false),
                            q = element_product(part, u_seen, true);
      double worst = 0;
      for (std::size_t p = 0; p < g.size(); ++p) {
        if (part.node_owner(p) != r) continue;
        EXPECT_EQ(owners[p], -1);
        owners[p] = r;
        const auto row = 3 * Eigen::Index(p);
        worst = std::max({worst, (f.segment<3>(row) - ku.segment<3>(row)).norm() / ku.norm(),
                          (f_e.segment<3>(row) - ku_e.segment<3>(row)).norm() / ku_e.norm(),
                          (q.segment<3>(row) - pu.segment<3>(row)).norm() / pu.norm()});
      }
      EXPECT_LE(worst, 1e-12) << "rank " << r << " bond_based " << c.bond_based << " crack " << c.crack << " correction "
                              << c.correction << " partial " << c.partial;
    }
    for (std::size_t p = 0; p < g.size(); ++p) EXPECT_NE(owners[p], -1) << p;
  }
}
