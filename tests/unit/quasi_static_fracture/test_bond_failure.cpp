// Requirements: a PD body's bond failure (docs/fracture.md). The critical stretch derived from G_c
// matches Silling & Askari (2005) where the models coincide and a quadrature of its integrals for
// the Gaussian influence; stretch ratios follow a homogeneous strain; no-fail boxes and protected
// (tied) particles keep their bonds; damage is the lost share of the bond volume; a broken bond's
// energy is ½ k_b (s_c r)²; and updating the assembled stiffness element by element as bonds break
// gives what a fresh assembly of the damaged body gives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/assembly.hpp"
#include "core/dof_map.hpp"
#include "plugins/osb_pd/pd_body.hpp"

using namespace peribeam;
using namespace peribeam::pd;

namespace {

constexpr double kE = 1000, kNu = 0.25, kSc = 0.01;

PdOptions options(bool bond_based) {
  PdOptions o;
  o.youngs_modulus = kE;
  o.poisson_ratio = kNu;
  o.horizon = 3;
  o.bond_based = bond_based;
  o.critical_stretch = kSc;
  return o;
}

ParticleGrid block(double a) { return grid_in_box({1.0, std::nullopt}, Vec3(0, 0, 0), Vec3(a, a, a)); }

/// Simpson's rule of f on [0, b] with n (even) intervals.
template <class F>
double simpson(F f, double b, int n) {
  const double h = b / n;
  double s = f(0) + f(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * f(k * h);
  return s * h / 3;
}

}  // namespace

TEST(BondFailure, CriticalStretchFromFractureEnergy) {
  const double gc = 0.7, delta = 2.5, mu = 400;
  // ω = δ/r makes the bond micromodulus constant: Silling & Askari's s_c = sqrt(5 G_c/(9 κ δ)) with
  // κ = 5μ/3 (ν = 1/4, where bond-based and state-based PD agree).
  const double kappa = 5 * mu / 3;
  EXPECT_NEAR(critical_stretch_from_fracture_energy(Influence::inverse_distance, delta, mu, gc),
              std::sqrt(5 * gc / (9 * kappa * delta)), 1e-12);
  EXPECT_NEAR(critical_stretch_from_fracture_energy(Influence::one, delta, mu, gc), std::sqrt(8 * gc / (25 * mu * delta)),
              1e-12);
  // Gaussian: the closed form (incomplete gamma functions) against a quadrature of I₄ and I₅.
  auto w = [&](double r) { return std::exp(-r * r / (delta * delta)); };
  const double i4 = simpson([&](double r) { return w(r) * std::pow(r, 4); }, delta, 2000);
  const double i5 = simpson([&](double r) { return w(r) * std::pow(r, 5); }, delta, 2000);
  EXPECT_NEAR(critical_stretch_from_fracture_energy(Influence::gaussian, delta, mu, gc),
              std::sqrt(4 * gc * i4 / (15 * mu * i5)), 1e-10);
}

TEST(BondFailure, StretchRatiosNoFailAndProtectedParticles) {
  PdOptions o = options(false);
  Region zone;
  zone.bounds[0] = {0, 1.2};  // the particles at x = 0.5
  o.no_fail.push_back(zone);
  PdBody body("b", block(6), o);
  ASSERT_TRUE(body.can_fail());
  const auto x = body.particle_positions();
  const double eps = 0.004;  // u_y = ε y
  std::vector<double> u(3 * x.size(), 0.0);
  for (std::size_t p = 0; p < x.size(); ++p) u[3 * p + 1] = eps * x[p][1];
  std::vector<double> ratio;
  body.stretch_ratios(u, ratio);
  ASSERT_EQ(ratio.size(), body.bond_pair_count());
  double largest = 0;
  for (std::size_t b = 0; b < ratio.size(); ++b) {
    const auto [i, j] = body.bond_ends(b);
    const Vec3 n = (x[j] - x[i]).normalized();
    const bool kept = x[i][0] < 1 || x[j][0] < 1;
    EXPECT_NEAR(ratio[b], kept ? 0.0 : eps * n[1] * n[1] / kSc, 1e-12) << b;
    largest = std::max(largest, ratio[b]);
  }
  EXPECT_NEAR(largest, eps / kSc, 1e-12);
  // Protected particles: their bonds never break, their neighbours' bonds are near the interface.
  const std::size_t tied[] = {static_cast<std::size_t>(body.particle_at(Vec3(5.5, 3.5, 3.5), 1e-9))};
  body.protect_nodes(tied);
  body.stretch_ratios(u, ratio);
  std::size_t near = 0;
  for (std::size_t b = 0; b < ratio.size(); ++b) {
    const auto [i, j] = body.bond_ends(b);
    if (i == tied[0] || j == tied[0]) EXPECT_EQ(ratio[b], 0.0);
    const bool next_to_tied = (x[i] - x[tied[0]]).norm() <= 3 + 1e-9 || (x[j] - x[tied[0]]).norm() <= 3 + 1e-9;
    EXPECT_EQ(body.near_protected(b), next_to_tied) << b;
    near += body.near_protected(b);
  }
  EXPECT_GT(near, 0u);
}

TEST(BondFailure, DamageAndEnergyOfABrokenBond) {
  for (bool bond_based : {false, true}) {
    PdBody body("b", block(5), options(bond_based));
    const auto x = body.particle_positions();
    const std::size_t bond = body.bond_pair_count() / 2;
    const auto [i, j] = body.bond_ends(bond);
    const double r = (x[j] - x[i]).norm();
    // k_b from the bond's 6 × 6 stiffness (its (0, 0) block is k_b n nᵀ).
    std::size_t k = body.families().offset[i];
    while (body.families().neighbour[k] != j) ++k;
    Eigen::Matrix<double, 6, 6> ke;
    bond_pair_stiffness(body.model(), i, k, ke);
    const Vec3 n = (x[j] - x[i]) / r;
    const double kb = n.dot(ke.block<3, 3>(0, 0) * n);
    const std::size_t family_i = body.families().offset[i + 1] - body.families().offset[i];
    const std::size_t family_j = body.families().offset[j + 1] - body.families().offset[j];
    const std::size_t bonds[] = {bond};
    EXPECT_NEAR(body.break_bonds(bonds), 0.5 * kb * (kSc * r) * (kSc * r), 1e-12 * kb);
    EXPECT_TRUE(body.is_broken(bond));
    EXPECT_EQ(body.broken_bond_count(), 1u);
    EXPECT_EQ(body.break_bonds(bonds), 0.0);  // already broken
    const std::vector<double> phi = body.damage();
    for (std::size_t p = 0; p < phi.size(); ++p) {
      // Equal volumes, no partial volumes: one lost bond of the family.
      const double expected = p == i ? 1.0 / double(family_i) : p == j ? 1.0 / double(family_j) : 0.0;
      EXPECT_NEAR(phi[p], expected, 1e-14) << p;
    }
    std::vector<double> ratio;
    body.stretch_ratios(std::vector<double>(3 * x.size(), 1.0), ratio);
    EXPECT_EQ(ratio[bond], 0.0);
  }
}

TEST(BondFailure, ElementUpdatesMatchAFreshAssembly) {
  for (bool bond_based : {false, true}) {
    PdBody body("b", block(5), options(bond_based));
    DofMap dofs({&body});
    Region bottom;
    bottom.bounds[1] = {0, 1};
    for (std::size_t d : body.dofs_in(bottom, {true, true, true})) dofs.fix(body, d, 0);
    Region top;
    top.bounds[1] = {4, 5};
    for (std::size_t d : body.dofs_in(top, {false, true, false})) dofs.fix(body, d, 0.01);  // lifted into f
    dofs.finalize();
    const Eigen::VectorXd f0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.free_count()));
    SystemAssembler updated(dofs);
    updated.build_pattern();
    Eigen::VectorXd f_updated = f0;
    updated.fill(f_updated);
    // Break every bond crossing y = 2.5 with x < 3, a few at a time.
    const auto x = body.particle_positions();
    std::vector<std::size_t> cut;
    for (std::size_t b = 0; b < body.bond_pair_count(); ++b) {
      const auto [i, j] = body.bond_ends(b);
      if ((x[i][1] - 2.5) * (x[j][1] - 2.5) < 0 && x[i][0] < 3) cut.push_back(b);
    }
    ASSERT_GT(cut.size(), 10u);
    for (std::size_t start = 0; start < cut.size(); start += 7) {
      std::vector<std::size_t> batch(cut.begin() + long(start), cut.begin() + long(std::min(start + 7, cut.size())));
      std::vector<std::size_t> elems, one;
      for (std::size_t b : batch) {
        body.bond_elements(b, one);
        elems.insert(elems.end(), one.begin(), one.end());
      }
      std::sort(elems.begin(), elems.end());
      elems.erase(std::unique(elems.begin(), elems.end()), elems.end());
      updated.update(body, elems, -1.0, f_updated);
      body.break_bonds(batch);
      updated.update(body, elems, 1.0, f_updated);
    }
    SystemAssembler fresh(dofs);
    fresh.build_pattern();
    Eigen::VectorXd f_fresh = f0;
    fresh.fill(f_fresh);
    const SparseMatrix diff = updated.matrix() - fresh.matrix();
    double kmax = 0;
    for (Eigen::Index c = 0; c < fresh.matrix().nonZeros(); ++c)
      kmax = std::max(kmax, std::abs(fresh.matrix().valuePtr()[c]));
    double dmax = 0;
    for (Eigen::Index c = 0; c < diff.nonZeros(); ++c) dmax = std::max(dmax, std::abs(diff.valuePtr()[c]));
    EXPECT_LT(dmax, 1e-12 * kmax) << (bond_based ? "bond_pd" : "osb_pd");
    EXPECT_LT((f_updated - f_fresh).lpNorm<Eigen::Infinity>(), 1e-12 * kmax);
    EXPECT_GT(f_fresh.lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_EQ(updated.matrix().nonZeros(), fresh.matrix().nonZeros());  // the pattern stays
  }
}

TEST(BondFailure, LatticeCriticalStretchTendsToTheContinuumOne) {
  // The lattice sum behind `fracture_energy` against the continuum integral: close at δ = 3Δx and
  // closer as δ/Δx grows (the lattice sums converge to the integrals).
  const double gc = 1, mu = 400, delta = 3;
  for (Influence w : {Influence::one, Influence::inverse_distance}) {
    const double cont = critical_stretch_from_fracture_energy(w, delta, mu, gc);
    double previous = 1;
    for (double factor : {3.0, 6.0, 12.0}) {
      const double err = std::abs(lattice_critical_stretch(w, delta, delta / factor, false, mu, gc) / cont - 1);
      std::printf("influence %d, δ = %gΔx: lattice s_c / continuum s_c − 1 = %.4f\n", int(w), factor, err);
      EXPECT_LT(err, factor == 3.0 ? 0.05 : previous);
      previous = err;
    }
    EXPECT_LT(previous, 0.01);
  }
}
