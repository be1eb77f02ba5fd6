// Requirement: the assembled OSB-PD stiffness is symmetric and equals
// central finite differences of the internal force on small random grids (every influence function,
// with and without partial volumes, cracks and the surface correction); the internal force is the
// gradient of the energy of docs/pd.md written out independently here; at ν = 1/4 the OSB and
// bond-based matrices are equal; under an affine field, particles whose horizon and whose neighbours'
// horizons lie inside the body carry zero net force.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>
#include <random>

#include "plugins/osb_pd/pd_body.hpp"

using namespace peribeam;
using namespace peribeam::pd;

namespace {

/// A random subset (70 %) of a jittered-free 5×4×4 lattice of spacing 1, plus a filled core so the grid
/// stays connected.
ParticleGrid random_grid(unsigned seed) {
  std::mt19937 gen(seed);
  std::bernoulli_distribution keep(0.7);
  ParticleGrid g;
  g.spacing = 1;
  for (long j = 0; j < 4; ++j)
    for (long k = 0; k < 4; ++k)
      for (long i = 0; i < 5; ++i) {
        const bool core = i >= 1 && i <= 3 && j >= 1 && j <= 2 && k >= 1 && k <= 2;
        if (!core && !keep(gen)) continue;
        g.positions.emplace_back(double(i), double(j), double(k));
        g.index.push_back({i, j, k});
      }
  g.volumes.assign(g.size(), 1.0);
  return g;
}

/// The assembled stiffness K, or with `preconditioner` the operator P of the bond_factor preconditioner.
Eigen::MatrixXd dense_stiffness(const PdBody& b, bool preconditioner = false) {
  const Eigen::Index n = static_cast<Eigen::Index>(b.dof_count());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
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
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (std::size_t c = 0; c < nodes.size(); ++c)
        k.block<3, 3>(3 * Eigen::Index(nodes[a]), 3 * Eigen::Index(nodes[c])) +=
            ke.block<3, 3>(3 * Eigen::Index(a), 3 * Eigen::Index(c));
  }
  return k;
}

Eigen::VectorXd force(const PdBody& b, const Eigen::VectorXd& u) {
  Eigen::VectorXd f(u.size());
  internal_force(b.model(), std::span<const double>(u.data(), std::size_t(u.size())),
                 std::span<double>(f.data(), std::size_t(f.size())));
  return f;
}

/// The energy Σ_i V_i W_i of docs/pd.md written directly from the formulas (no correction factors).
double design_energy(const PdBody& b, const Eigen::VectorXd& u, double kb, double mu) {
  const Families& f = b.families();
  const auto x = b.particle_positions();
  const auto v = b.particle_volumes();
  const Model& md = b.model();
  double total = 0;
  for (std::size_t i = 0; i < f.particle_count(); ++i) {
    double m = 0, theta = 0;
    std::vector<double> e, r, w;
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const std::size_t j = f.neighbour[k];
      const Vec3 xi = x[j] - x[i];
      const Vec3 n = xi.normalized();
      const Vec3 du = u.segment<3>(3 * Eigen::Index(j)) - u.segment<3>(3 * Eigen::Index(i));
      r.push_back(xi.norm());
      e.push_back(n.dot(du));
      w.push_back(md.omega[k] * f.beta[k] * v[j]);
      m += w.back() * r.back() * r.back();
    }
    for (std::size_t q = 0; q < e.size(); ++q) theta += 3.0 / m * w[q] * r[q] * e[q];
    double dev = 0;
    for (std::size_t q = 0; q < e.size(); ++q) dev += w[q] * std::pow(e[q] - theta * r[q] / 3.0, 2);
    total += v[i] * (0.5 * kb * theta * theta + 15.0 * mu / (2.0 * m) * dev);
  }
  return total;
}

struct Case {
  Influence influence;
  bool partial, crack, correction;
};

}  // namespace

TEST(PdStiffness, EqualsFiniteDifferencesOfInternalForce) {
  const Influence infl[] = {Influence::one, Influence::inverse_distance, Influence::gaussian};
  unsigned seed = 1;
  for (Influence in : infl)
    for (bool partial : {false, true})
      for (bool crack : {false, true})
        for (int corr : {0, 1, 2}) {  // none, energy, affine
          PdOptions o;
          o.youngs_modulus = 70e3;
          o.poisson_ratio = 0.2;
          o.horizon = 1.8;
          o.influence = in;
          o.partial_volumes = partial;
          o.surface_correction = corr == 1;
          o.affine_correction = corr == 2;
          // A crack patch across the middle of x (between lattice planes x = 1 and 2), not cutting the body apart.
          if (crack)
            o.cracks.push_back(
                polygon_crack({Vec3(1.5, -1, -1), Vec3(1.5, 2.5, -1), Vec3(1.5, 2.5, 1.6), Vec3(1.5, -1, 1.6)}, "c"));
          // A random grid may leave a corner particle with coplanar bonds (rejected by the guard): draw again.
          std::unique_ptr<PdBody> bp;
          while (!bp) {
            try {
              bp = std::make_unique<PdBody>("fd", random_grid(seed++), o);
            } catch (const PdInputError&) {
            }
          }
          const PdBody& b = *bp;
          if (crack) EXPECT_GT(b.bonds_cut(), 0u);
          const Eigen::MatrixXd k = dense_stiffness(b);
          const double kmax = k.cwiseAbs().maxCoeff();
          // Symmetric to round-off (1e-12 of the largest entry).
          EXPECT_LE((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-12 * kmax);
          // Central differences of the (linear) internal force: exact up to round-off, h = 1e-3.
          const Eigen::Index n = k.rows();
          Eigen::MatrixXd fd(n, n);
          const double h = 1e-3;
          for (Eigen::Index c = 0; c < n; ++c) {
            Eigen::VectorXd up = Eigen::VectorXd::Zero(n), um = up;
            up[c] = h;
            um[c] = -h;
            fd.col(c) = (force(b, up) - force(b, um)) / (2 * h);
          }
          EXPECT_LE((k - fd).cwiseAbs().maxCoeff(), 1e-9 * kmax)
              << "influence " << int(in) << " partial " << partial << " crack " << crack << " correction " << corr;
          // Positive semi-definite: smallest eigenvalue >= −1e-10·max (W >= 0).
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(k, Eigen::EigenvaluesOnly);
          EXPECT_GE(es.eigenvalues()[0], -1e-10 * es.eigenvalues()[n - 1]);
          // Six rigid modes exactly (the grid is one piece): eigenvalue 7 is well above zero.
          EXPECT_GT(es.eigenvalues()[6], 1e-8 * es.eigenvalues()[n - 1]);
          if (!corr) {
            // The force is the gradient of the OSB energy (docs/pd.md) (central differences, h = 1e-4 on
            // a random u of size 1e-2; the energy is quadratic, so the error is round-off: 1e-6 relative).
            std::mt19937 gen(seed);
            std::uniform_real_distribution<double> d(-1e-2, 1e-2);
            Eigen::VectorXd u(n);
            for (Eigen::Index q = 0; q < n; ++q) u[q] = d(gen);
            const Eigen::VectorXd f = force(b, u);
            const double kb = 70e3 / (3 * (1 - 0.4)), mu = 70e3 / (2 * 1.2);
            for (Eigen::Index q = 0; q < n; q += 7) {
              Eigen::VectorXd up = u, um = u;
              up[q] += 1e-4;
              um[q] -= 1e-4;
              const double g = (design_energy(b, up, kb, mu) - design_energy(b, um, kb, mu)) / 2e-4;
              EXPECT_NEAR(f[q], g, 1e-6 * f.cwiseAbs().maxCoeff());
            }
          }
        }
}

TEST(PdStiffness, QuarterPoissonRatioOsbEqualsBondBased) {
  for (Influence in : {Influence::one, Influence::inverse_distance})
    for (bool partial : {false, true}) {
      PdOptions o;
      o.youngs_modulus = 200e3;
      o.poisson_ratio = 0.25;
      o.horizon = 2.0;
      o.influence = in;
      o.partial_volumes = partial;
      PdBody osb("osb", random_grid(7), o);
      o.bond_based = true;
      PdBody bb("bb", random_grid(7), o);
      const Eigen::MatrixXd a = dense_stiffness(osb), b = dense_stiffness(bb);
      // Equal to round-off: K_b − 5μ/3 = 0 at ν = 1/4 (relative 1e-12 of the largest entry).
      EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12 * a.cwiseAbs().maxCoeff());
    }
}

// The bond_factor preconditioner P is OSB without the dilatation coupling. Per family, with
// s_j = ω β V_j, Σ s_j r_j e_j = (m/3) θ and Σ s_j r_j² = m, so W = P_i + (K_b/2 − 5μ/6) θ², and by
// Cauchy–Schwarz θ² <= (9/m) Σ s_j e_j² = (6/(5μ)) P_i. Hence every eigenvalue of P⁻¹K lies between 1
// and ρ = 3K_b/(5μ) = 2(1+ν)/(5(1−2ν)), whatever the family (truncated, partial volumes, cracked,
// either influence function). Checked on the clamped random grids (dense generalized eigenproblem).
TEST(PdStiffness, BondPreconditionerBoundsTheStiffness) {
  unsigned seed = 40;
  for (double nu : {0.0, 0.2, 0.25, 0.3, 0.45})
    for (Influence in : {Influence::one, Influence::inverse_distance})
      for (bool partial : {false, true}) {
        PdOptions o;
        o.youngs_modulus = 70e3;
        o.poisson_ratio = nu;
        o.horizon = 2.0;
        o.influence = in;
        o.partial_volumes = partial;
        if (partial)
          o.cracks.push_back(
              polygon_crack({Vec3(2.5, -1, -1), Vec3(2.5, 1.5, -1), Vec3(2.5, 1.5, 5), Vec3(2.5, -1, 5)}, "c"));
        std::unique_ptr<PdBody> bp;
        for (int attempt = 0; !bp && attempt < 50; ++attempt) {
          try {
            bp = std::make_unique<PdBody>("pc", random_grid(seed++), o);
          } catch (const PdInputError&) {
          }
        }
        ASSERT_TRUE(bp) << "no valid random grid in 50 draws";
        const PdBody& b = *bp;
        const Eigen::MatrixXd k = dense_stiffness(b), p = dense_stiffness(b, true);
        // Clamp the particles at x = 0 (a random grid need not fill that plane; the Cholesky test
        // below checks that what is there holds the rigid modes).
        std::vector<Eigen::Index> free;
        for (std::size_t q = 0; q < b.node_count(); ++q)
          if (b.particle_positions()[q][0] > 0.5)
            for (int c = 0; c < 3; ++c) free.push_back(Eigen::Index(3 * q + c));
        const Eigen::MatrixXd kf = k(free, free), pf = p(free, free);
        // (GeneralizedSelfAdjointEigenSolver does not report a failed Cholesky factor of pf.)
        ASSERT_EQ(Eigen::LLT<Eigen::MatrixXd>(pf).info(), Eigen::Success)
            << "P is not positive definite on the clamped grid";
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(kf, pf, Eigen::EigenvaluesOnly);
        ASSERT_EQ(ges.info(), Eigen::Success);
        const double rho = 2 * (1 + nu) / (5 * (1 - 2 * nu));
        const double lo = std::min(1.0, rho), hi = std::max(1.0, rho);
        const Eigen::VectorXd ev = ges.eigenvalues();
        EXPECT_GE(ev.minCoeff(), lo * (1 - 1e-9)) << "nu " << nu << " influence " << int(in) << " partial " << partial;
        EXPECT_LE(ev.maxCoeff(), hi * (1 + 1e-9)) << "nu " << nu << " influence " << int(in) << " partial " << partial;
        // And P is not K in disguise: off ν = 1/4 the spectrum nearly spans the bound (pure dilatation).
        if (std::abs(nu - 0.25) > 1e-12) EXPECT_GT(ev.maxCoeff() - ev.minCoeff(), 0.9 * (hi - lo));
        else EXPECT_LE((k - p).cwiseAbs().maxCoeff(), 1e-12 * k.cwiseAbs().maxCoeff());
      }
}

TEST(PdStiffness, AffineFieldPatchTest) {
  // 11³ particles, δ = 2Δx: particles at >= 2δ from every face (indices 4…6) have complete families and
  // so do all their neighbours; their net force under u = H x + c must vanish.
  ParticleGrid g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(10, 10, 10));
  Eigen::Matrix3d hm;
  hm << 1e-3, 2e-4, -3e-4, 5e-4, -7e-4, 1e-4, -2e-4, 6e-4, 4e-4;
  const Vec3 c(0.1, -0.2, 0.3);
  for (Influence in : {Influence::one, Influence::inverse_distance, Influence::gaussian})
    for (bool partial : {false, true}) {
      PdOptions o;
      o.youngs_modulus = 75e3;
      o.poisson_ratio = 0.2;
      o.horizon = 2.0;
      o.influence = in;
      o.partial_volumes = partial;
      PdBody b("patch", g, o);
      Eigen::VectorXd u(3 * Eigen::Index(g.size()));
      for (std::size_t p = 0; p < g.size(); ++p) u.segment<3>(3 * Eigen::Index(p)) = hm * g.positions[p] + c;
      const Eigen::VectorXd f = force(b, u);
      const double fmax = f.cwiseAbs().maxCoeff();  // near-surface particles: the scale of the forces
      ASSERT_GT(fmax, 0);
      const double reach = partial ? 2.5 : 2.0;
      int checked = 0;
      for (std::size_t p = 0; p < g.size(); ++p) {
        const auto& ix = g.index[p];
        bool deep = true;
        for (int a = 0; a < 3; ++a) deep = deep && ix[a] >= 2 * reach && ix[a] <= 10 - 2 * reach;
        if (!deep) continue;
        ++checked;
        // Zero to round-off: 1e-12 of the largest nodal force.
        EXPECT_LE(f.segment<3>(3 * Eigen::Index(p)).cwiseAbs().maxCoeff(), 1e-12 * fmax) << "particle " << p;
      }
      EXPECT_GT(checked, 0);
      // The complete family's dilatation equals tr H exactly (cubic symmetry): checked through θ-energy.
    }
}

TEST(PdStiffness, AffineCorrectionIsExactForAffineFields) {
  // surface_correction: affine. Every family — complete or cut by the faces — stores exactly the
  // continuum energy V_i ½ ε:C:ε of an affine field u = H x + c; the plain OSB family does not (on the
  // lattice its sums are off in the bulk and far off near faces).
  ParticleGrid g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(8, 8, 8));
  Eigen::Matrix3d hm;
  hm << 1e-3, 2e-4, -3e-4, 5e-4, -7e-4, 1e-4, -2e-4, 6e-4, 4e-4;
  const Vec3 c(0.1, -0.2, 0.3);
  const double e = 75e3, nu = 0.2, lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
  const Eigen::Matrix3d eps = 0.5 * (hm + hm.transpose());
  const double w_exact = 0.5 * lambda * eps.trace() * eps.trace() + mu * (eps.array() * eps.array()).sum();
  for (Influence in : {Influence::one, Influence::inverse_distance})
    for (bool partial : {false, true}) {
      PdOptions o;
      o.youngs_modulus = e;
      o.poisson_ratio = nu;
      o.horizon = 2.0;
      o.influence = in;
      o.partial_volumes = partial;
      o.affine_correction = true;
      PdBody b("affine", g, o);
      o.affine_correction = false;
      PdBody plain("plain", g, o);
      Eigen::VectorXd u(3 * Eigen::Index(g.size()));
      for (std::size_t p = 0; p < g.size(); ++p) u.segment<3>(3 * Eigen::Index(p)) = hm * g.positions[p] + c;
      const std::span<const double> su(u.data(), std::size_t(u.size()));
      ASSERT_EQ(b.model().affine.size(), g.size());
      double worst_plain = 0;
      for (std::size_t p = 0; p < g.size(); ++p) {
        ASSERT_EQ(b.model().affine[p], 1) << "particle " << p;  // every family here spans 3D
        const double w = family_energy(b.model(), p, su) / g.volumes[p];
        EXPECT_NEAR(w / w_exact, 1.0, 1e-10) << "particle " << p;
        worst_plain = std::max(worst_plain, std::abs(family_energy(plain.model(), p, su) / g.volumes[p] / w_exact - 1));
      }
      EXPECT_GT(worst_plain, 0.05);
      // θ reported for outputs is tr ε̂ = tr H.
      const std::vector<double> theta = dilatations(b.model(), su);
      for (double t : theta) EXPECT_NEAR(t, hm.trace(), 1e-12);
    }
}
