// The energy and stiffness of pd_kernels.hpp: influence and weighted volumes, the family energy,
// strain and dilatation, and the family and bond-pair stiffness.

#include "plugins/osb_pd/pd_kernels.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "plugins/osb_pd/pd_bond_terms.hpp"

namespace peribeam::pd {

using namespace detail;

double influence(Influence kind, double r, double delta) {
  switch (kind) {
    case Influence::one: return 1.0;
    case Influence::inverse_distance: return delta / r;
    case Influence::gaussian: return std::exp(-(r * r) / (delta * delta));
  }
  return 1.0;
}

void weighted_volumes(Model& model) {
  const Families& f = *model.families;
  const std::size_t n = f.particle_count();
  model.omega.resize(f.bond_count());
  model.m.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const std::size_t j = f.neighbour[k];
      const double r = (model.x[j] - model.x[i]).norm();
      model.omega[k] = influence(model.influence, r, model.delta);
      model.m[i] += model.omega[k] * r * r * f.beta[k] * model.volume[j];
    }
}

double family_energy(const Model& model, std::size_t i, std::span<const double> u) {
  const Families& f = *model.families;
  if (f.offset[i + 1] == f.offset[i]) return 0;
  const double alpha = 15.0 * model.shear_modulus / model.m[i];
  auto ext = [&](std::size_t j, const Vec3& n) { return extension(u, i, j, n); };
  if (is_affine(model, i)) {
    const Vec6d y = strain_moments_of(model, i, u);
    double see = 0;
    for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { see += b.s * ext(j, b.n) * ext(j, b.n); });
    return model.volume[i] * (0.5 * alpha * see + 0.5 * y.dot(affine_h(model, i) * y));
  }
  double theta = 0;
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { theta += b.c * ext(j, b.n); });
  double dev = 0;
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
    const double d = model.bond_based ? ext(j, b.n) : ext(j, b.n) - theta * b.r / 3.0;
    dev += b.s * d * d;
  });
  const double w = (model.bond_based ? 0.0 : 0.5 * model.bulk_modulus * theta * theta) + 0.5 * alpha * dev;
  return model.volume[i] * w;
}

bool family_strain(const Model& model, std::size_t i, std::span<const double> u, Vec6& strain) {
  const Families& f = *model.families;
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
  const Vec3 ui(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
  for (std::size_t m = f.offset[i]; m < f.offset[i + 1]; ++m) {
    const std::size_t j = f.neighbour[m];
    const Vec3 xi = model.x[j] - model.x[i];
    const Vec3 eta = Vec3(u[3 * j], u[3 * j + 1], u[3 * j + 2]) - ui;
    const double w = model.omega[m] * f.beta[m] * model.volume[j];
    k += w * xi * xi.transpose();
    b += w * eta * xi.transpose();
  }
  // A family whose bonds do not span 3D has no strain of its own.
  if (!(std::abs(k.determinant()) > 1e-12 * std::pow(k.trace() / 3, 3))) return false;
  const Eigen::Matrix3d g = b * k.inverse();
  strain << g(0, 0), g(1, 1), g(2, 2), g(0, 1) + g(1, 0), g(0, 2) + g(2, 0), g(1, 2) + g(2, 1);
  return true;
}

std::vector<double> dilatations(const Model& model, std::span<const double> u) {
  const std::size_t n = model.x.size();
  std::vector<double> theta(n, 0.0);
  if (model.bond_based) return theta;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double t = 0;
    if (is_affine(model, i)) {
      // θ = tr ε̂ of the fitted strain.
      const Vec6d eps = strain_moment(model, i).ldlt().solve(strain_moments_of(model, i, u));
      t = eps[0] + eps[1] + eps[2];
    } else {
      for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { t += b.c * extension(u, i, j, b.n); });
    }
    theta[i] = t;
  }
  return theta;
}

void family_stiffness(const Model& model, std::size_t i, Eigen::MatrixXd& ke) {
  const Families& f = *model.families;
  const std::size_t nb = f.offset[i + 1] - f.offset[i];
  const Eigen::Index dim = static_cast<Eigen::Index>(3 * (nb + 1));
  ke.setZero(dim, dim);
  if (nb == 0) return;
  const double vi = model.volume[i];
  const double alpha = 15.0 * model.shear_modulus / model.m[i];
  Eigen::VectorXd g, h;
  if (!model.bond_based) {
    g.setZero(dim);
    h.setZero(dim);
  }
  // The bond part V_i α s_j a_j a_jᵀ of bond j (node offset o in ke), common to every energy.
  auto add_bond_part = [&](Eigen::Index o, const BondTerms& b) {
    const Eigen::Matrix3d nn = (vi * alpha * b.s) * (b.n * b.n.transpose());
    ke.block<3, 3>(0, 0) += nn;
    ke.block<3, 3>(o, o) += nn;
    ke.block<3, 3>(0, o) -= nn;
    ke.block<3, 3>(o, 0) -= nn;
  };
  if (is_affine(model, i)) {
    // K_i = V_i [α Σ s_j a_j a_jᵀ + G H Gᵀ], column k of G = Σ_j s_j B_jk a_j.
    Eigen::Matrix<double, Eigen::Dynamic, 6> gm = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(dim, 6);
    for_bonds(model, i, [&](std::size_t k, std::size_t, const BondTerms& b) {
      const Eigen::Index o = static_cast<Eigen::Index>(3 * (k + 1));
      add_bond_part(o, b);
      const Vec6d bj = (b.s * b.r) * strain_row(b.n);
      gm.block<3, 6>(o, 0) += b.n * bj.transpose();
      gm.block<3, 6>(0, 0) -= b.n * bj.transpose();
    });
    ke.noalias() += vi * (gm * affine_h(model, i) * gm.transpose());
    return;
  }
  double q = 0;
  for_bonds(model, i, [&](std::size_t k, std::size_t, const BondTerms& b) {
    const Eigen::Index o = static_cast<Eigen::Index>(3 * (k + 1));
    add_bond_part(o, b);
    if (!model.bond_based) {
      g.segment<3>(o) += b.c * b.n;
      g.segment<3>(0) -= b.c * b.n;
      h.segment<3>(o) += (b.s * b.r / 3.0) * b.n;
      h.segment<3>(0) -= (b.s * b.r / 3.0) * b.n;
      q += b.s * b.r * b.r;
    }
  });
  if (model.bond_based) return;
  // Dense part: rank-one in g plus the symmetric g–h cross terms (h = (m/9)·g without correction).
  ke.noalias() += (vi * (model.bulk_modulus + alpha * q / 9.0)) * (g * g.transpose());
  ke.noalias() -= (vi * alpha) * (h * g.transpose() + g * h.transpose());
}

double bond_pair_modulus(const Model& model, std::size_t i, std::size_t k) {
  const Families& f = *model.families;
  const std::size_t j = f.neighbour[k];
  const double gs = model.g_deviatoric.empty() ? 1.0 : model.g_deviatoric[k];
  // Both families hold this bond with the same ω, β and G (all symmetric in i, j).
  return model.omega[k] * gs * f.beta[k] * model.volume[i] * model.volume[j] * 15.0 * model.shear_modulus *
         (1.0 / model.m[i] + 1.0 / model.m[j]);
}

double critical_stretch_from_fracture_energy(Influence influence, double delta, double shear_modulus,
                                             double fracture_energy) {
  // I_k = ∫₀^δ ω r^k dr in closed form: ω = 1 gives δ^(k+1)/(k+1), ω = δ/r gives δ^(k+1)/k, the
  // Gaussian (δ^(k+1)/2) γ((k+1)/2, 1) with the lower incomplete gamma function at 1.
  double i4 = 0, i5 = 0;
  switch (influence) {
    case Influence::one: i4 = 1.0 / 5, i5 = 1.0 / 6; break;
    case Influence::inverse_distance: i4 = 1.0 / 4, i5 = 1.0 / 5; break;
    case Influence::gaussian: {
      const double e1 = std::exp(-1.0);
      const double g_half = std::sqrt(std::numbers::pi) * std::erf(1.0);  // γ(1/2, 1)
      const double g_3half = 0.5 * g_half - e1;                           // γ(3/2, 1) = ½γ(1/2, 1) − e⁻¹
      const double g_5half = 1.5 * g_3half - e1;                          // γ(5/2, 1)
      const double g_3 = 2.0 - 5.0 * e1;                                  // γ(3, 1) = 2 − 5/e
      i4 = 0.5 * g_5half, i5 = 0.5 * g_3;
      break;
    }
  }
  // I₄/I₅ carries 1/δ (the δ^(k+1) factors above are left out of both).
  return std::sqrt(4.0 * fracture_energy * i4 / (15.0 * shear_modulus * i5 * delta));
}

double lattice_critical_stretch(Influence kind, double delta, double spacing, bool partial_volumes, double shear_modulus,
                                double fracture_energy) {
  const double reach = partial_volumes ? delta + 0.5 * spacing : delta;
  const long n = static_cast<long>(std::ceil(reach / spacing));
  const double v = spacing * spacing * spacing;
  // The same membership test as find_families (relative tolerance 1e-9·Δx).
  const double limit = reach + 1e-9 * spacing;
  double m = 0, g = 0;  // weighted volume; Σ ξ_y ω β r² over ξ_y > 0
  for (long a = -n; a <= n; ++a)
    for (long b = -n; b <= n; ++b)
      for (long c = -n; c <= n; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const double r = spacing * std::sqrt(double(a * a + b * b + c * c));
        if (r > limit) continue;
        const double wb = influence(kind, r, delta) * (partial_volumes ? detail::partial_volume(r, delta, spacing) : 1.0);
        m += wb * r * r * v;
        if (b > 0) g += spacing * double(b) * wb * r * r;
      }
  // G/s² = Σ (ξ_y/V) ½ (2·15μ ω β V²/m) r² = (15 μ V/m) Σ ξ_y ω β r².
  const double g_per_s2 = 15.0 * shear_modulus * v / m * g;
  return std::sqrt(fracture_energy / g_per_s2);
}

void bond_pair_stiffness(const Model& model, std::size_t i, std::size_t k, Eigen::Matrix<double, 6, 6>& ke) {
  const Families& f = *model.families;
  const std::size_t j = f.neighbour[k];
  const Vec3 xi = model.x[j] - model.x[i];
  const Vec3 n = xi.normalized();
  const double kb = bond_pair_modulus(model, i, k);
  const Eigen::Matrix3d nn = kb * (n * n.transpose());
  ke.block<3, 3>(0, 0) = nn;
  ke.block<3, 3>(3, 3) = nn;
  ke.block<3, 3>(0, 3) = -nn;
  ke.block<3, 3>(3, 0) = -nn;
}

}  // namespace peribeam::pd
