#pragma once
/// Per-bond quantities shared by the kernel files (pd_families.cpp, pd_corrections.cpp,
/// pd_energy.cpp, pd_force_flux.cpp). Internal to the plugin: the kernels' interface is
/// pd_kernels.hpp.
#include <Eigen/Dense>
#include <algorithm>
#include <span>

#include "plugins/osb_pd/pd_kernels.hpp"

namespace peribeam::pd::detail {

/// Partial-volume factor of a bond of length r (1 inside δ − Δx/2, linear to 0 at δ + Δx/2).
inline double partial_volume(double r, double delta, double dx) {
  if (r <= delta - 0.5 * dx) return 1.0;
  return std::clamp((delta + 0.5 * dx - r) / dx, 0.0, 1.0);
}

/// Per-bond quantities of particle i's family shared by the energy, force and stiffness.
struct BondTerms {
  Vec3 n;
  double r, s, c;  // s = ω G^S β V_j, c = (3/m_i) ω G^D r β V_j
};

/// Calls fn(k, j, terms) for each bond of particle i: k counts the family from 0, j is the neighbour.
template <class Fn>
void for_bonds(const Model& model, std::size_t i, Fn&& fn) {
  const Families& f = *model.families;
  const double mi = model.m[i];
  for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
    const std::size_t j = f.neighbour[k];
    const Vec3 xi = model.x[j] - model.x[i];
    const double r = xi.norm();
    const double gs = model.g_deviatoric.empty() ? 1.0 : model.g_deviatoric[k];
    const double gd = model.g_dilatation.empty() ? 1.0 : model.g_dilatation[k];
    const double wbv = model.omega[k] * f.beta[k] * model.volume[j];
    fn(k - f.offset[i], j, BondTerms{xi / r, r, wbv * gs, 3.0 / mi * wbv * gd * r});
  }
}

using Vec6d = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// B_j / r_j of a bond direction n (see affine_correction).
inline Vec6d strain_row(const Vec3& n) {
  Vec6d b;
  b << n[0] * n[0], n[1] * n[1], n[2] * n[2], n[0] * n[1], n[0] * n[2], n[1] * n[2];
  return b;
}

/// M = Σ s_j B_j B_jᵀ of family i (s without the surface factors: affine excludes them).
inline Mat6 strain_moment(const Model& model, std::size_t i) {
  Mat6 m = Mat6::Zero();
  for_bonds(model, i, [&](std::size_t, std::size_t, const BondTerms& b) {
    const Vec6d bj = b.r * strain_row(b.n);
    m.noalias() += b.s * bj * bj.transpose();
  });
  return m;
}

/// H = M⁻¹ D M⁻¹ − α M⁻¹ of family i: the energy is (α/2) Σ s e² + ½ yᵀ H y with y = Σ s_j B_j e_j.
inline Mat6 affine_h(const Model& model, std::size_t i) {
  const double kb = model.bulk_modulus, mu = model.shear_modulus, lambda = kb - 2.0 * mu / 3.0;
  Mat6 d = Mat6::Zero();
  d.topLeftCorner<3, 3>().setConstant(lambda);
  for (int k = 0; k < 3; ++k) d(k, k) += 2 * mu;
  for (int k = 3; k < 6; ++k) d(k, k) = mu;
  const Mat6 minv = strain_moment(model, i).inverse();
  return minv * d * minv - (15.0 * mu / model.m[i]) * minv;
}

/// Particle i takes the affine-exact energy (affine_correction marked it).
inline bool is_affine(const Model& model, std::size_t i) { return !model.affine.empty() && model.affine[i]; }

/// Scalar extension e_ij = n·(u_j − u_i) of the bond i → j with unit direction n.
inline double extension(std::span<const double> u, std::size_t i, std::size_t j, const Vec3& n) {
  double e = 0;
  for (int a = 0; a < 3; ++a) e += n[a] * (u[3 * j + a] - u[3 * i + a]);
  return e;
}

/// y = Σ_j s_j B_j e_j of family i (the right-hand side of its least-squares strain, M ε̂ = y).
inline Vec6d strain_moments_of(const Model& model, std::size_t i, std::span<const double> u) {
  Vec6d y = Vec6d::Zero();
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
    y += (b.s * extension(u, i, j, b.n) * b.r) * strain_row(b.n);
  });
  return y;
}

}  // namespace peribeam::pd::detail
