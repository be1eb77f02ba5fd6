// Requirement (verification): a PD bar in uniaxial tension has a bulk effective modulus
// within 2 % of E; the error near the free surfaces is reported with and without the surface
// correction, and the bar's apparent modulus converges to E as Δx → 0 at fixed δ/Δx.
// The reference is the closed form of linear elasticity: in the bulk the energy density of the
// fitted strain ε is W = ½ ε:C:ε, and σ_yy = F/A.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "core/assembly.hpp"
#include "core/dof_map.hpp"
#include "core/linear_solver.hpp"
#include "plugins/osb_pd/pd_body.hpp"

using namespace peribeam;
using namespace peribeam::pd;

namespace {

constexpr double kE = 75000, kNu = 0.2, kStress = 10.0;

struct BarResult {
  double bulk_ratio;     // mean PD energy density / continuum energy density, core particles
  double surface_ratio;  // the same for particles within δ of a lateral face (middle third)
  double apparent;       // σ / ε_yy(core fit) / E
};

/// Bar a × L × a (x, y, z), spacing dx, δ = factor·dx; u_y = 0 on the first layer, x and z held at the
/// 4 centre particles of that layer; σ = 10 MPa on the last layer.
BarResult bar(double a, double length, double dx, double factor, bool correction, bool partial = false,
              bool affine = false) {
  ParticleGrid g = grid_in_box({dx, std::nullopt}, Vec3(0, 0, 0), Vec3(a, length, a));
  PdOptions o;
  o.youngs_modulus = kE;
  o.poisson_ratio = kNu;
  o.horizon = factor * dx;
  o.surface_correction = correction;
  o.partial_volumes = partial;
  o.affine_correction = affine;
  PdBody body("bar", g, o);
  DofMap dofs({&body});
  Region first;
  first.bounds[1] = {0, dx};
  for (std::size_t d : body.dofs_in(first, {false, true, false})) dofs.fix(body, d, 0);
  Region centre = first;
  centre.bounds[0] = centre.bounds[2] = {a / 2 - dx, a / 2 + dx};
  for (std::size_t d : body.dofs_in(centre, {true, false, true})) dofs.fix(body, d, 0);
  dofs.finalize();
  Region last;
  last.bounds[1] = {length - dx, length};
  const auto tip = body.particles_in(last, 1e-9);
  Eigen::VectorXd f_all = Eigen::VectorXd::Zero(Eigen::Index(dofs.total_dofs()));
  for (std::size_t p : tip) f_all[Eigen::Index(3 * p + 1)] = kStress * a * a / double(tip.size());
  SystemAssembler as(dofs);
  as.build_pattern();
  Eigen::VectorXd f(Eigen::Index(dofs.free_count()));
  for (std::size_t e = 0; e < dofs.free_count(); ++e)
    f[Eigen::Index(e)] = f_all[Eigen::Index(dofs.global_of_equation(long(e)))];
  as.fill(f);
  Eigen::VectorXd x;
  make_cholmod_solver()->solve(as.matrix(), Storage::upper, f, x);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(Eigen::Index(dofs.total_dofs()));
  for (std::size_t d = 0; d < dofs.total_dofs(); ++d)
    if (dofs.equation(d) >= 0) u[Eigen::Index(d)] = x[dofs.equation(d)];

  // Least-squares affine fit u = H x + c over the core (middle third, >= δ from the lateral faces).
  const double delta = o.horizon;
  std::vector<std::size_t> core, skin;
  for (std::size_t p = 0; p < g.size(); ++p) {
    const Vec3& q = g.positions[p];
    if (q[1] < length / 3 || q[1] > 2 * length / 3) continue;
    const double edge = std::min({q[0], a - q[0], q[2], a - q[2]});
    if (edge >= delta) core.push_back(p);
    else if (edge < delta) skin.push_back(p);
  }
  EXPECT_GT(core.size(), 0u);
  Eigen::MatrixXd m(Eigen::Index(core.size()), 4);
  Eigen::MatrixXd rhs(Eigen::Index(core.size()), 3);
  for (std::size_t k = 0; k < core.size(); ++k) {
    const Vec3& q = g.positions[core[k]];
    m.row(Eigen::Index(k)) << q[0], q[1], q[2], 1.0;
    rhs.row(Eigen::Index(k)) = u.segment<3>(3 * Eigen::Index(core[k])).transpose();
  }
  const Eigen::MatrixXd sol = m.colPivHouseholderQr().solve(rhs);  // 4 × 3: rows x, y, z, 1
  Eigen::Matrix3d h = sol.topRows(3).transpose();                  // H(i, j) = ∂u_i/∂x_j
  const Eigen::Matrix3d eps = 0.5 * (h + h.transpose());
  const double lam = kE * kNu / ((1 + kNu) * (1 - 2 * kNu)), mu = kE / (2 * (1 + kNu));
  const double w_cont = 0.5 * lam * eps.trace() * eps.trace() + mu * (eps.array() * eps.array()).sum();
  auto mean_ratio = [&](const std::vector<std::size_t>& ids) {
    double s = 0;
    for (std::size_t p : ids)
      s += family_energy(body.model(), p, std::span<const double>(u.data(), std::size_t(u.size()))) / g.volumes[p];
    return s / double(ids.size()) / w_cont;
  };
  return {mean_ratio(core), mean_ratio(skin), kStress / eps(1, 1) / kE};
}

}  // namespace

TEST(PdBar, BulkModulusAndSurfaceEffect) {
  // 10 × 30 × 10 mm, Δx = 1, δ = 3Δx. Without partial volumes the cubic lattice's fourth moments are
  // off by 7–11 % at δ = 3Δx (Σξ_x⁴/r² = 0.927·m/5), so the bulk requirement is checked with them on
  // (1 % lattice error); the other variants are reported.
  const BarResult pv = bar(10, 30, 1.0, 3.0, false, true);
  const BarResult pv_corr = bar(10, 30, 1.0, 3.0, true, true);
  const BarResult plain = bar(10, 30, 1.0, 3.0, false, false);
  const BarResult corr = bar(10, 30, 1.0, 3.0, true, false);
  std::printf("bar 10x30x10, dx = 1, delta = 3dx            partial volumes | none\n");
  std::printf("  bulk energy-density ratio E_eff/E, no correction:    %.4f | %.4f\n", pv.bulk_ratio, plain.bulk_ratio);
  std::printf("  bulk energy-density ratio E_eff/E, energy correction: %.4f | %.4f\n", pv_corr.bulk_ratio, corr.bulk_ratio);
  std::printf("  near-surface ratio (within delta of a face), none:   %.4f | %.4f\n", pv.surface_ratio, plain.surface_ratio);
  std::printf("  near-surface ratio, energy correction:               %.4f | %.4f\n", pv_corr.surface_ratio,
              corr.surface_ratio);
  std::printf("  apparent modulus sigma/eps_yy/E, none:               %.4f | %.4f\n", pv.apparent, plain.apparent);
  std::printf("  apparent modulus, energy correction:                 %.4f | %.4f\n", pv_corr.apparent, corr.apparent);
  // Bulk effective modulus within 2 % of E, uncorrected model with partial volumes. The
  // corrected model is only reported: its bond factors average the two ends' factors, so particles
  // closer than 2δ to a face (all of this 10 mm section at δ = 3 mm) are changed too.
  EXPECT_NEAR(pv.bulk_ratio, 1.0, 0.02);
}

TEST(PdBar, ApparentModulusConvergesAtFixedHorizonFactor) {
  // 6 × 24 × 6 mm, δ = 2Δx, Δx = 1, 0.75, 0.5: the surface layer (thickness ∝ Δx) shrinks, so the
  // apparent-modulus error must fall at every refinement.
  double prev = 1e9;
  for (double dx : {1.0, 0.75, 0.5}) {
    const BarResult r = bar(6, 24, dx, 2.0, false);
    const BarResult c = bar(6, 24, dx, 2.0, true);
    std::printf(
        "dx = %.2f: apparent modulus error %+.4f without, %+.4f with correction; near-surface energy ratio %.4f / %.4f\n",
        dx, r.apparent - 1, c.apparent - 1, r.surface_ratio, c.surface_ratio);
    EXPECT_LT(std::abs(r.apparent - 1), prev);
    prev = std::abs(r.apparent - 1);
  }
}

TEST(PdBar, AffineCorrectionGivesTheContinuumModulus) {
  // surface_correction: affine stores the continuum energy of every family's least-squares strain,
  // so uniaxial tension — an affine field — is represented exactly at every particle, faces
  // included, at any δ/Δx, with or without partial volumes. Asserted: bulk and near-surface energy
  // ratios and the apparent modulus within 1 % of E at δ = 2Δx (plain) and δ = 3Δx (partial volumes)
  // — measured 0.3 %, 0.5–0.7 % and 0.2–0.5 %; what remains is the non-affine part of the solution
  // that the clamped end layer and the loaded layer introduce — against 2–40 % for the uncorrected
  // model above.
  for (auto [factor, partial] : {std::pair{2.0, false}, std::pair{3.0, true}}) {
    const BarResult r = bar(10, 30, 1.0, factor, false, partial, true);
    std::printf("affine, delta = %.0fdx, partial volumes %d: bulk %.4f, near-surface %.4f, apparent modulus %.4f\n", factor,
                int(partial), r.bulk_ratio, r.surface_ratio, r.apparent);
    EXPECT_NEAR(r.bulk_ratio, 1.0, 0.01);
    EXPECT_NEAR(r.surface_ratio, 1.0, 0.01);
    EXPECT_NEAR(r.apparent, 1.0, 0.01);
  }
}
