// The matrix-free stiffness of pd_stiffness_apply.hpp.
#include "plugins/osb_pd/pd_stiffness_apply.hpp"

#include <limits>
#include <stdexcept>

#include "plugins/osb_pd/pd_bond_terms.hpp"

namespace peribeam::pd {

using namespace detail;

double StiffnessApplyData::bytes() const {
  return 8.0 * static_cast<double>(direction.size() + s.size() + c.size() + r.size() + alpha_v.size() + h.size() + t.size() +
                                   affine_slot.size()) +
         4.0 * static_cast<double>(reverse.size());
}

void prepare_stiffness_apply(const Model& model, StiffnessApplyData& d) {
  const Families& f = *model.families;
  const std::size_t n = f.particle_count(), nb = f.bond_count();
  if (nb >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("pd: more than 2^32 bonds for the matrix-free operator");
  d.direction.assign(3 * nb, 0.0);
  d.s.assign(nb, 0.0);
  d.c.assign(nb, 0.0);
  d.r.assign(nb, 0.0);
  d.reverse.assign(nb, 0);
  d.alpha_v.assign(n, 0.0);
  d.affine_slot.assign(n, -1);
  // One more slot, never written: the reverse of a bond to a particle without a family (a process's
  // ghost beyond the particles it computes; pd_body.hpp) reads its zero.
  d.t.assign(nb + 1, 0.0);
  std::size_t affine = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (is_affine(model, i) && f.offset[i + 1] > f.offset[i]) d.affine_slot[i] = static_cast<std::int64_t>(affine++);
  d.h.assign(36 * affine, 0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (f.offset[i + 1] == f.offset[i]) continue;
    d.alpha_v[i] = model.volume[i] * 15.0 * model.shear_modulus / model.m[i];
    for_bonds(model, i, [&](std::size_t k, std::size_t, const BondTerms& b) {
      const std::size_t kk = f.offset[i] + k;
      for (int a = 0; a < 3; ++a) d.direction[3 * kk + static_cast<std::size_t>(a)] = b.n[a];
      d.s[kk] = b.s;
      d.c[kk] = b.c;
      d.r[kk] = b.r;
      const std::size_t j = f.neighbour[kk];
      d.reverse[kk] = static_cast<std::uint32_t>(f.offset[j + 1] > f.offset[j] ? reverse_bond(f, i, kk) : nb);
    });
    if (d.affine_slot[i] >= 0) {
      const Mat6 hv = model.volume[i] * affine_h(model, i);
      double* out = &d.h[36 * static_cast<std::size_t>(d.affine_slot[i])];
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) out[6 * a + b] = hv(a, b);
    }
  }
}

void apply_stiffness(const Model& model, const StiffnessApplyData& d, std::span<const double> u, std::span<double> f_out) {
  const Families& f = *model.families;
  const auto n = static_cast<long>(f.particle_count());
  const double kb = model.bulk_modulus;
  const bool bond_based = model.bond_based;
  double* t = d.t.data();
  // Pass 1: the force states of every family, t_k = ∂(V_i W_i)/∂e_k (pd_force_flux.cpp's formulas).
#pragma omp parallel for schedule(dynamic, 256)
  for (long il = 0; il < n; ++il) {
    const auto i = static_cast<std::size_t>(il);
    const std::size_t k0 = f.offset[i], k1 = f.offset[i + 1];
    if (k0 == k1) continue;
    const double av = d.alpha_v[i];
    const double ui0 = u[3 * i], ui1 = u[3 * i + 1], ui2 = u[3 * i + 2];
    // The extensions first, kept in t.
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t j = f.neighbour[k];
      const double* nk = &d.direction[3 * k];
      t[k] = nk[0] * (u[3 * j] - ui0) + nk[1] * (u[3 * j + 1] - ui1) + nk[2] * (u[3 * j + 2] - ui2);
    }
    if (d.affine_slot[i] >= 0) {
      // t_k = V_i s_k (α e_k + B_k·H y), y = Σ s B e.
      double y[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t k = k0; k < k1; ++k) {
        const double* nk = &d.direction[3 * k];
        const double w = d.s[k] * t[k] * d.r[k];
        y[0] += w * nk[0] * nk[0];
        y[1] += w * nk[1] * nk[1];
        y[2] += w * nk[2] * nk[2];
        y[3] += w * nk[0] * nk[1];
        y[4] += w * nk[0] * nk[2];
        y[5] += w * nk[1] * nk[2];
      }
      const double* h = &d.h[36 * static_cast<std::size_t>(d.affine_slot[i])];
      double hy[6];
      for (int a = 0; a < 6; ++a) {
        double v = 0;
        for (int b = 0; b < 6; ++b) v += h[6 * a + b] * y[b];
        hy[a] = v;
      }
      for (std::size_t k = k0; k < k1; ++k) {
        const double* nk = &d.direction[3 * k];
        const double bh = nk[0] * nk[0] * hy[0] + nk[1] * nk[1] * hy[1] + nk[2] * nk[2] * hy[2] + nk[0] * nk[1] * hy[3] +
                          nk[0] * nk[2] * hy[4] + nk[1] * nk[2] * hy[5];
        t[k] = d.s[k] * (av * t[k] + d.r[k] * bh);
      }
      continue;
    }
    if (bond_based) {
      for (std::size_t k = k0; k < k1; ++k) t[k] = av * d.s[k] * t[k];
      continue;
    }
    double theta = 0;
    for (std::size_t k = k0; k < k1; ++k) theta += d.c[k] * t[k];
    double p = 0;
    for (std::size_t k = k0; k < k1; ++k) p += d.s[k] * (t[k] - theta * d.r[k] / 3.0) * d.r[k] / 3.0;
    // V_i ((K_b θ − α p) c_k + α s_k (e_k − θ r_k/3)), α p V_i = av·p.
    const double vi = model.volume[i];
    const double a0 = vi * kb * theta - av * p;
    for (std::size_t k = k0; k < k1; ++k) t[k] = a0 * d.c[k] + av * d.s[k] * (t[k] - theta * d.r[k] / 3.0);
  }
  // Pass 2: family i puts t_k n_k on j and −t_k n_k on i, so f_i = −Σ_k (t_k + t_reverse(k)) n_k.
#pragma omp parallel for schedule(dynamic, 256)
  for (long il = 0; il < n; ++il) {
    const auto i = static_cast<std::size_t>(il);
    double f0 = 0, f1 = 0, f2 = 0;
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const double w = t[k] + t[d.reverse[k]];
      const double* nk = &d.direction[3 * k];
      f0 -= w * nk[0];
      f1 -= w * nk[1];
      f2 -= w * nk[2];
    }
    f_out[3 * i] = f0;
    f_out[3 * i + 1] = f1;
    f_out[3 * i + 2] = f2;
  }
}

}  // namespace peribeam::pd
